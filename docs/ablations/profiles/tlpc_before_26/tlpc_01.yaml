# TLPC letter-assembly teacher 1 of 5 (papers/001; how the five differ: docs/participants.md).
# The paper's own example: two similar orderings that part after RO.
model: tlpc
name: tlpc_01
orderings: {ROBOT: 0.5, ROMOT: 0.3, BOAT: 0.2}
demonstrate: [ROBOT, ROMOT, BOAT]
head_start: {0: 0.3, 1: 0.5, 2: 0.2}
change_mind: 0.02
switch: {after: 8, orderings: {BLOOM: 1.0}}
