# TLPC teacher 3 of 5: three different orderings, one used far more than the others.
model: tlpc
name: tlpc_03
orderings: {CHAIR: 0.7, BURNS: 0.2, MOTEL: 0.1}
demonstrate: [CHAIR, BURNS, MOTEL]
# Head start as instructed (issue 26): "participants are instructed to take the first one or few
# parts of their sequence" while the robot pre-trains (papers/001 line 112), so never none: the
# chances of one or more parts are this teacher's before issue 26 ({0: 0.2, 1: 0.6, 2: 0.2}) without the empty
# head start, renormalised (docs/ablations/profiles/tlpc_before_26 keeps the old profile).
head_start: {1: 0.75, 2: 0.25}
change_mind: 0.0
switch: {after: 8, orderings: {CLOTH: 1.0}}
