# TLPC teacher 5 of 5: short orderings of the same letters in other orders.
model: tlpc
name: tlpc_05
orderings: {BOAT: 0.34, BOTA: 0.33, TAB: 0.33}
demonstrate: [BOAT, BOTA, TAB]
head_start: {0: 0.6, 1: 0.4}
change_mind: 0.03
switch: {after: 8, orderings: {BATON: 1.0}}
