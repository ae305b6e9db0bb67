# TLPC teacher 3 of 5: three different orderings, one used far more than the others.
model: tlpc
name: tlpc_03
orderings: {CHAIR: 0.7, BURNS: 0.2, MOTEL: 0.1}
demonstrate: [CHAIR, BURNS, MOTEL]
head_start: {0: 0.2, 1: 0.6, 2: 0.2}
change_mind: 0.0
switch: {after: 8, orderings: {CLOTH: 1.0}}
