# Transparent TD learning teacher 1 of 5 (papers/003; how the five differ: docs/participants.md).
# A careful teacher: few wrong signs, a quick reaction.
model: td_teacher
name: td_01
sequence: [ball_red, ball_blue, ball_green, ball_yellow, ball_purple]
reaction_s: {mean: 0.4, sd: 0.1}
rise_s: 0.25
peak: [80, 100]
hold_s: {mean: 2.5, sd: 0.6}
release_s: 0.3
hesitation: {right: -8, wrong: -25}
wrong_feedback: 0.05
