# MRLC Jenga collaborator 7 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_07
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 0.5, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 2, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.2, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.8, "wait": 0.2}
    body: {1: 1.0}
    hand: {3: 0.8, 4: 0.2}
  give_block:
    say: {"give me a block": 0.8, "a block please": 0.2}
    body: {2: 0.8, 4: 0.2}
    hand: {3: 0.8, 5: 0.2}
  pick_block:
    say: {"put the block on": 0.8, "one more block": 0.2}
    body: {0: 0.8, 3: 0.2}
    hand: {5: 1.0}
  take_from_user:
    say: {"there is your block": 0.8, "here": 0.2}
    body: {0: 1.0}
    hand: {5: 0.8, 1: 0.2}
  put_aside:
    say: {"put the block aside": 0.8, "that one is bad": 0.2}
    body: {0: 0.8, 2: 0.2}
    hand: {3: 0.8, 4: 0.2}
  put_on_tower:
    say: {"on the tower please": 0.8, "on top": 0.2}
    body: {0: 0.8, 2: 0.2}
    hand: {4: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.93}
  hand: {accuracy: 0.88}
# Feedback as the paper's people gave it (issue 26): every sentence below is one the shipped VADER
# reads as it is meant under Eq. 2 (papers/004 line 106: positive "higher than 0.5"; line 213,
# Fig. 7: "That is it" is read as positive, so a neutral 0.5 is approval). Silence is tacit
# approval (line 106). tests/test_perception.py measures it per profile.
feedback:
  silent_when_right: 0.1
  silent_when_wrong: 0
  positive: ["correct", "good robot", "that's what I wanted"]
  negative: ["incorrect, wrong", "no, wrong move", "that's wrong"]
