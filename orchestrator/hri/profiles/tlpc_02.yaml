# TLPC teacher 2 of 5: three orderings that share their start and part late.
model: tlpc
name: tlpc_02
orderings: {HOTEL: 0.4, HOTS: 0.3, HOTLINE: 0.3}
demonstrate: [HOTEL, HOTS, HOTLINE]
# Head start as instructed (issue 26): "participants are instructed to take the first one or few
# parts of their sequence" while the robot pre-trains (papers/001 line 112), so never none: the
# chances of one or more parts are this teacher's before issue 26 ({0: 0.5, 1: 0.5}) without the empty
# head start, renormalised (docs/ablations/profiles/tlpc_before_26 keeps the old profile).
head_start: {1: 1.0}
change_mind: 0.05
switch: {after: 8, orderings: {HOLE: 1.0}}
