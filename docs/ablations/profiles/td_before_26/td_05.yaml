# Transparent TD learning teacher 5 of 5: one of the paper's error-prone teachers (its spread of
# wrong feedback reaches past 25 %, Fig. 7).
model: td_teacher
name: td_05
sequence: [ball_purple, ball_yellow, ball_blue, ball_green, ball_red]
reaction_s: {mean: 0.55, sd: 0.15}
rise_s: 0.3
peak: [70, 100]
hold_s: {mean: 2.0, sd: 0.6}
release_s: 0.35
hesitation: {right: -10, wrong: -25}
wrong_feedback: 0.25
