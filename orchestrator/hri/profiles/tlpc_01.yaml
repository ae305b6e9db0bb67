# TLPC letter-assembly teacher 1 of 5 (papers/001; how the five differ: docs/participants.md).
# The paper's own example: two similar orderings that part after RO.
model: tlpc
name: tlpc_01
orderings: {ROBOT: 0.5, ROMOT: 0.3, BOAT: 0.2}
demonstrate: [ROBOT, ROMOT, BOAT]
# Head start as instructed (issue 26): "participants are instructed to take the first one or few
# parts of their sequence" while the robot pre-trains (papers/001 line 112), so never none: the
# chances of one or more parts are this teacher's before issue 26 ({0: 0.3, 1: 0.5, 2: 0.2}) without the empty
# head start, renormalised (docs/ablations/profiles/tlpc_before_26 keeps the old profile).
head_start: {1: 0.71, 2: 0.29}
change_mind: 0.02
switch: {after: 8, orderings: {BLOOM: 1.0}}
