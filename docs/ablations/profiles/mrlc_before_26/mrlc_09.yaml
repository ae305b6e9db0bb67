# MRLC Jenga collaborator 9 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_09
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1.5, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 0.5, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.2, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.85, "wait": 0.15}
    body: {1: 0.85, 4: 0.15}
    hand: {4: 0.85, 3: 0.15}
  give_block:
    say: {"take a block": 0.85, "a block please": 0.15}
    body: {4: 0.85, 0: 0.15}
    hand: {5: 0.85, 1: 0.15}
  pick_block:
    say: {"take a block": 0.85, "one more block": 0.15}
    body: {2: 0.85, 0: 0.15}
    hand: {1: 0.85, 4: 0.15}
  take_from_user:
    say: {"here you go": 0.85, "here": 0.15}
    body: {0: 1.0}
    hand: {1: 0.85, 3: 0.15}
  put_aside:
    say: {"put it away": 0.85, "that one is bad": 0.15}
    body: {1: 0.85, 0: 0.15}
    hand: {4: 0.85, 2: 0.15}
  put_on_tower:
    say: {"build it up": 0.85, "on top": 0.15}
    body: {0: 0.85, 3: 0.15}
    hand: {5: 0.85, 2: 0.15}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.88}
  hand: {accuracy: 0.93}
feedback:
  silent_when_right: 0.5
  silent_when_wrong: 0.05
  positive: ["lovely", "good job", "spot on"]
  negative: ["not this", "you got it wrong", "no, sorry"]
