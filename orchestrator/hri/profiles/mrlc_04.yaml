# MRLC Jenga collaborator 4 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_04
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 1, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1.5, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.2, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.9, "wait": 0.1}
    body: {1: 1.0}
    hand: {3: 1.0}
  give_block:
    say: {"hand me the block": 0.9, "a block please": 0.1}
    body: {2: 1.0}
    hand: {1: 0.9, 3: 0.1}
  pick_block:
    say: {"pick one up": 0.9, "one more block": 0.1}
    body: {0: 0.9, 2: 0.1}
    hand: {5: 1.0}
  take_from_user:
    say: {"take the block": 0.9, "here": 0.1}
    body: {4: 1.0}
    hand: {3: 0.9, 5: 0.1}
  put_aside:
    say: {"put the block aside": 0.9, "that one is bad": 0.1}
    body: {0: 0.9, 1: 0.1}
    hand: {2: 0.9, 3: 0.1}
  put_on_tower:
    say: {"build it up": 0.9, "on top": 0.1}
    body: {3: 0.9, 2: 0.1}
    hand: {4: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.95}
  hand: {accuracy: 0.96}
# Feedback as the paper's people gave it (issue 26): every sentence below is one the shipped VADER
# reads as it is meant under Eq. 2 (papers/004 line 106: positive "higher than 0.5"; line 213,
# Fig. 7: "That is it" is read as positive, so a neutral 0.5 is approval). Silence is tacit
# approval (line 106). tests/test_perception.py measures it per profile.
feedback:
  silent_when_right: 0.4
  silent_when_wrong: 0.05
  positive: ["thank you", "well done", "exactly"]
  negative: ["that is wrong", "no, wrong thing", "bad move"]
