# TLPC teacher 5 of 5: short orderings of the same letters in other orders.
model: tlpc
name: tlpc_05
orderings: {BOAT: 0.34, BOTA: 0.33, TAB: 0.33}
demonstrate: [BOAT, BOTA, TAB]
# Head start as instructed (issue 26): "participants are instructed to take the first one or few
# parts of their sequence" while the robot pre-trains (papers/001 line 112), so never none: the
# chances of one or more parts are this teacher's before issue 26 ({0: 0.6, 1: 0.4}) without the empty
# head start, renormalised (docs/ablations/profiles/tlpc_before_26 keeps the old profile).
head_start: {1: 1.0}
change_mind: 0.03
switch: {after: 8, orderings: {BATON: 1.0}}
