# TLPC teacher 4 of 5: long orderings, and often of two minds.
model: tlpc
name: tlpc_04
orderings: {SALMON: 0.4, SALUTE: 0.3, MOUTH: 0.3}
demonstrate: [SALMON, SALUTE, MOUTH]
# Head start as instructed (issue 26): "participants are instructed to take the first one or few
# parts of their sequence" while the robot pre-trains (papers/001 line 112), so never none: the
# chances of one or more parts are this teacher's before issue 26 ({0: 0.4, 1: 0.3, 3: 0.3}) without the empty
# head start, renormalised (docs/ablations/profiles/tlpc_before_26 keeps the old profile).
head_start: {1: 0.5, 3: 0.5}
change_mind: 0.1
switch: {after: 8, orderings: {SAINT: 1.0}}
