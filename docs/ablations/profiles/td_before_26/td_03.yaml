# Transparent TD learning teacher 3 of 5: about 10 % wrong feedback, a slow reaction and a
# short hold (the stick back to neutral soon after the peak).
model: td_teacher
name: td_03
sequence: [ball_yellow, ball_green, ball_purple, ball_red, ball_blue]
reaction_s: {mean: 0.7, sd: 0.2}
rise_s: 0.35
peak: [70, 100]
hold_s: {mean: 1.5, sd: 0.5}
release_s: 0.4
hesitation: {right: -12, wrong: -30}
wrong_feedback: 0.10
