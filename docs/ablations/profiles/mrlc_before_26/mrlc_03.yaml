# MRLC Jenga collaborator 3 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_03
intentions:
  stop: {weight: 0.1}
  give_block: {weight: 0.5, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1.5, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.3, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.8, "wait": 0.2}
    body: {1: 1.0}
    hand: {3: 1.0}
  give_block:
    say: {"hand me the block": 0.8, "a block please": 0.2}
    body: {2: 1.0}
    hand: {1: 1.0}
  pick_block:
    say: {"put the block on": 0.8, "one more block": 0.2}
    body: {3: 0.8, 0: 0.2}
    hand: {1: 1.0}
  take_from_user:
    say: {"take the block": 0.8, "here": 0.2}
    body: {4: 1.0}
    hand: {3: 0.8, 5: 0.2}
  put_aside:
    say: {"put the block aside": 0.8, "that one is bad": 0.2}
    body: {2: 0.8, 0: 0.2}
    hand: {2: 1.0}
  put_on_tower:
    say: {"put the block on top": 0.8, "on top": 0.2}
    body: {0: 0.8, 3: 0.2}
    hand: {5: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.88}
  hand: {accuracy: 0.9}
feedback:
  silent_when_right: 0.2
  silent_when_wrong: 0
  positive: ["yes", "good", "that's right"]
  negative: ["no, stop that", "bad", "not like that"]
