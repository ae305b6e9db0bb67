# Transparent TD learning teacher 2 of 5: a sequence with a repetition (the paper's "potentially
# had repetitions").
model: td_teacher
name: td_02
sequence: [ball_blue, ball_blue, ball_red, ball_purple, ball_green]
reaction_s: {mean: 0.5, sd: 0.15}
rise_s: 0.3
peak: [75, 100]
hold_s: {mean: 2.0, sd: 0.6}
release_s: 0.3
# Timing fitted to Fig. 6 and Sec. V-B (papers/003 lines 236-240), the same for all five
# teachers: python docs/calibration/td_teacher_fig6.py OUT (docs/calibration/td_teacher_fig6_fit.json;
# score 12.4 over 12 numbers, 912 before issue 26). They answer an anticipatory gaze late or
# not before the pointing, take longer to turn negative into positive, sometimes hold a move
# into the next action, and hesitation gets -6 (right) and -12 (wrong); before: {right: -5, wrong: -20}.
hesitation: {right: -6, wrong: -12}
gaze_reaction_s: {mean: 3.6, sd: 1.1}
reverse_s: 0.6
carry: 0.1
# Deliberate sign errors (issue 26): the paper traces its teachers' wrong feedback to the reward
# window (papers/003 line 248), not to errors of intent; a tenth of this teacher's rate before
# issue 26 (0.10), keeping the teachers' order. The wrong signs Eq. 10 gives come from the timing.
wrong_feedback: 0.01
