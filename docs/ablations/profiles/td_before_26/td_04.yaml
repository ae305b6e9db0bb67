# Transparent TD learning teacher 4 of 5: the paper's transparent-session mean of wrong feedback
# (about 15 %, Sec. V-C), two repetitions in the sequence.
model: td_teacher
name: td_04
sequence: [ball_green, ball_red, ball_green, ball_red, ball_yellow]
reaction_s: {mean: 0.45, sd: 0.1}
rise_s: 0.2
peak: [80, 100]
hold_s: {mean: 3.0, sd: 0.8}
release_s: 0.25
hesitation: {right: -6, wrong: -22}
wrong_feedback: 0.15
