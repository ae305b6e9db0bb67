# MRLC Jenga collaborator 6 of 10 (papers/004; how the ten differ: docs/participants.md).
model: mrlc
name: mrlc_06
intentions:
  stop: {weight: 0.05}
  give_block: {weight: 2, when: {robot_holding: false, person_holding: false}}
  pick_block: {weight: 0.5, when: {robot_holding: false, person_holding: false}}
  take_from_user: {weight: 1, when: {robot_holding: false, person_holding: false}}  # they pick a block up first
  put_aside: {weight: 0.1, when: {robot_holding: true}}
  put_on_tower: {weight: 1, when: {robot_holding: true}}
habits:
  stop:
    say: {"stop": 0.85, "wait": 0.15}
    body: {1: 1.0}
    hand: {3: 0.85, 4: 0.15}
  give_block:
    say: {"hand me the block": 0.85, "a block please": 0.15}
    body: {2: 1.0}
    hand: {1: 0.85, 5: 0.15}
  pick_block:
    say: {"get a block": 0.85, "one more block": 0.15}
    body: {3: 0.85, 0: 0.15}
    hand: {1: 1.0}
  take_from_user:
    say: {"there is your block": 0.85, "here": 0.15}
    body: {4: 0.85, 0: 0.15}
    hand: {5: 0.85, 1: 0.15}
  put_aside:
    say: {"put the block aside": 0.85, "that one is bad": 0.15}
    body: {2: 0.85, 0: 0.15}
    hand: {2: 0.85, 4: 0.15}
  put_on_tower:
    say: {"there is your block": 0.85, "on top": 0.15}
    body: {3: 0.85, 0: 0.15}
    hand: {5: 1.0}
recognition:        # the sub-classifiers' accuracy for this person (docs/participants.md)
  body: {accuracy: 0.86}
  hand: {accuracy: 0.92}
# Feedback as the paper's people gave it (issue 26): every sentence below is one the shipped VADER
# reads as it is meant under Eq. 2 (papers/004 line 106: positive "higher than 0.5"; line 213,
# Fig. 7: "That is it" is read as positive, so a neutral 0.5 is approval). Silence is tacit
# approval (line 106). tests/test_perception.py measures it per profile.
feedback:
  silent_when_right: 0.3
  silent_when_wrong: 0.05
  positive: ["great, thanks", "yes, that one", "nice work"]
  negative: ["wrong, I didn't mean that", "that's a mistake", "no thanks"]
