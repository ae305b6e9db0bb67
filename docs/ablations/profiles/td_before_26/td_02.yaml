# Transparent TD learning teacher 2 of 5: the paper's mean wrong-feedback rate (about 10 %,
# Sec. V-C), a sequence with a repetition (the paper's "potentially had repetitions").
model: td_teacher
name: td_02
sequence: [ball_blue, ball_blue, ball_red, ball_purple, ball_green]
reaction_s: {mean: 0.5, sd: 0.15}
rise_s: 0.3
peak: [75, 100]
hold_s: {mean: 2.0, sd: 0.6}
release_s: 0.3
hesitation: {right: -5, wrong: -20}
wrong_feedback: 0.10
