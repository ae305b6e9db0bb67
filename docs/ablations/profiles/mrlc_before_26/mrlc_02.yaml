# MRLC Jenga collaborator 2 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_02
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 1.5, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 0.5, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.1, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.85, "wait": 0.15}
    body: {1: 1.0}
    hand: {3: 1.0}
  give_block:
    say: {"hand me the block": 0.85, "a block please": 0.15}
    body: {2: 1.0}
    hand: {1: 1.0}
  pick_block:
    say: {"take a block": 0.85, "one more block": 0.15}
    body: {2: 0.85, 3: 0.15}
    hand: {4: 1.0}
  take_from_user:
    say: {"take the block": 0.85, "here": 0.15}
    body: {4: 1.0}
    hand: {3: 1.0}
  put_aside:
    say: {"put the block aside": 0.85, "that one is bad": 0.15}
    body: {0: 0.85, 2: 0.15}
    hand: {2: 1.0}
  put_on_tower:
    say: {"on the tower please": 0.85, "on top": 0.15}
    body: {2: 0.85, 0: 0.15}
    hand: {2: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.9}
  hand: {accuracy: 0.92}
feedback:
  silent_when_right: 0.5
  silent_when_wrong: 0.1
  positive: ["perfect", "great", "nice"]
  negative: ["wrong", "that's not what I meant", "no"]
