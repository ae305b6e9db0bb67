# TLPC teacher 4 of 5: long orderings, and often of two minds.
model: tlpc
name: tlpc_04
orderings: {SALMON: 0.4, SALUTE: 0.3, MOUTH: 0.3}
demonstrate: [SALMON, SALUTE, MOUTH]
head_start: {0: 0.4, 1: 0.3, 3: 0.3}
change_mind: 0.1
switch: {after: 8, orderings: {SAINT: 1.0}}
