# MRLC Jenga collaborator 5 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_05
intentions:
  stop: {weight: 0.1}
  give_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 0.5, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.4, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.75, "wait": 0.25}
    body: {1: 1.0}
    hand: {3: 1.0}
  give_block:
    say: {"hand me the block": 0.75, "a block please": 0.25}
    body: {2: 1.0}
    hand: {1: 0.75, 3: 0.25}
  pick_block:
    say: {"take a block": 0.75, "one more block": 0.25}
    body: {2: 0.75, 3: 0.25}
    hand: {4: 1.0}
  take_from_user:
    say: {"take the block": 0.75, "here": 0.25}
    body: {4: 1.0}
    hand: {3: 0.75, 5: 0.25}
  put_aside:
    say: {"put the block aside": 0.75, "that one is bad": 0.25}
    body: {1: 0.75, 2: 0.25}
    hand: {2: 0.75, 3: 0.25}
  put_on_tower:
    say: {"put the block on the tower": 0.75, "on top": 0.25}
    body: {2: 0.75, 3: 0.25}
    hand: {2: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.9}
  hand: {accuracy: 0.9}
feedback:
  silent_when_right: 0.6
  silent_when_wrong: 0.15
  positive: ["ok", "fine", "good"]
  negative: ["hmm, no", "not what I asked", "wrong one"]
