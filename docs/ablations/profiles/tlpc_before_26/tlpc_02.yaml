# TLPC teacher 2 of 5: three orderings that share their start and part late.
model: tlpc
name: tlpc_02
orderings: {HOTEL: 0.4, HOTS: 0.3, HOTLINE: 0.3}
demonstrate: [HOTEL, HOTS, HOTLINE]
head_start: {0: 0.5, 1: 0.5}
change_mind: 0.05
switch: {after: 8, orderings: {HOLE: 1.0}}
