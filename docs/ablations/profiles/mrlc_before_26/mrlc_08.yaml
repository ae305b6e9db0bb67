# MRLC Jenga collaborator 8 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_08
intentions:
  stop: {weight: 0.1}
  give_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.3, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.9, "wait": 0.1}
    body: {1: 1.0}
    hand: {3: 1.0}
  give_block:
    say: {"give me a block": 0.9, "a block please": 0.1}
    body: {4: 1.0}
    hand: {3: 0.9, 1: 0.1}
  pick_block:
    say: {"pick one up": 0.9, "one more block": 0.1}
    body: {3: 0.9, 2: 0.1}
    hand: {4: 0.9, 5: 0.1}
  take_from_user:
    say: {"there is your block": 0.9, "here": 0.1}
    body: {0: 1.0}
    hand: {5: 0.9, 3: 0.1}
  put_aside:
    say: {"not this one": 0.9, "that one is bad": 0.1}
    body: {2: 0.9, 1: 0.1}
    hand: {3: 0.9, 2: 0.1}
  put_on_tower:
    say: {"put the block on top": 0.9, "on top": 0.1}
    body: {2: 0.9, 0: 0.1}
    hand: {2: 0.9, 4: 0.1}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.9}
  hand: {accuracy: 0.95}
feedback:
  silent_when_right: 0.4
  silent_when_wrong: 0.1
  positive: ["awesome", "yes please", "right"]
  negative: ["no!", "terrible", "stop, that's wrong"]
