# MRLC Jenga collaborator 10 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_10
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 1.5, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.1, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"hold on": 0.8, "wait": 0.2}
    body: {4: 0.8, 1: 0.2}
    hand: {4: 0.8, 3: 0.2}
  give_block:
    say: {"hand me the block": 0.8, "a block please": 0.2}
    body: {0: 0.8, 2: 0.2}
    hand: {5: 0.8, 1: 0.2}
  pick_block:
    say: {"get a block": 0.8, "one more block": 0.2}
    body: {0: 0.8, 2: 0.2}
    hand: {5: 0.8, 1: 0.2}
  take_from_user:
    say: {"take the block": 0.8, "here": 0.2}
    body: {0: 0.8, 4: 0.2}
    hand: {1: 0.8, 3: 0.2}
  put_aside:
    say: {"put the block aside": 0.8, "that one is bad": 0.2}
    body: {0: 1.0}
    hand: {4: 0.8, 2: 0.2}
  put_on_tower:
    say: {"put the block on the tower": 0.8, "on top": 0.2}
    body: {3: 1.0}
    hand: {4: 0.8, 5: 0.2}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.94}
  hand: {accuracy: 0.9}
feedback:
  silent_when_right: 0.2
  silent_when_wrong: 0
  positive: ["yes, exactly", "perfect, thanks", "that's it"]
  negative: ["wrong, wrong", "that's not right", "no way"]
