"""The teacher's joystick (paper 003): Eq. 10 and the proposed window worked by hand, and the
simulated teacher's habits (Sec. V-B, V-C) as its profile states them."""

from __future__ import annotations

import io

import numpy as np
import pytest

from hrc.errors import ParticipantError, TreeError
from hrc.orchestrator.hri.joystick import anticipatory_reward, eq10_reward
from hrc.orchestrator.hri.participant import InteractiveParticipant, check_participant, open_participant
from hrc.orchestrator.hri.td_teacher import TdTeacher

PROFILE = """model: td_teacher
name: tester
sequence: [ball_red, ball_blue, ball_green, ball_yellow, ball_purple]
reaction_s: {mean: 0.5, sd: 0.0}
rise_s: 0.2
peak: [90, 90]
hold_s: {mean: 1.0, sd: 0.0}
release_s: 0.5
hesitation: {right: -5, wrong: -20}
wrong_feedback: WRONG
"""


def teacher(tmp_path, wrong=0.0) -> TdTeacher:
    path = tmp_path / "tester.yaml"
    path.write_text(PROFILE.replace("WRONG", str(wrong)))
    person = open_participant(str(path))
    assert isinstance(person, TdTeacher)
    person.reset(0)
    return person


def seen(step=0, gaze=None, pointing=None, hand=None):
    return {"step": step, "gaze": gaze, "pointing": pointing, "hand": hand}


def test_eq10_is_the_mean_of_the_readings_over_the_action():
    # 0, 50, 100, 100 at 100 Hz: (0 + 50 + 100 + 100) / 4 = 62.5
    assert eq10_reward([[0.0, 0.0], [0.01, 50.0], [0.02, 100.0], [0.03, 100.0]]) == 62.5
    assert eq10_reward([]) == 0.0


def test_the_proposed_window_takes_the_peak_from_the_signal_to_half_the_action():
    s = [[0.0, -30.0], [1.0, 0.0], [2.0, 80.0], [3.0, 100.0], [4.0, 0.0], [5.0, -100.0]]
    # signal at 1 s, last reading at 5 s: the window is [1, 3]; its peak is 100
    assert anticipatory_reward(s, 1.0) == 100.0
    assert anticipatory_reward(s, 1.0, sign=True) == 1.0
    # no signal: from the first reading, [0, 2.5]: -30 and 80, the larger magnitude is 80
    assert anticipatory_reward(s, None) == 80.0
    # a wrong action's peak is its most negative reading, not the one nearest +100
    assert anticipatory_reward([[0.0, 10.0], [1.0, -90.0], [2.0, -20.0], [4.0, 0.0]], 0.0) == -90.0
    assert anticipatory_reward([[0.0, 0.0], [1.0, 0.0]], 0.0, sign=True) == 0.0


def test_the_teacher_answers_a_gaze_after_the_reaction_delay_and_lets_go(tmp_path):
    person = teacher(tmp_path)
    person.joystick_begin(0.0)
    ts = np.arange(0, 400) / 100.0
    values = [person.joystick(seen(0, gaze="ball_red"), t) for t in ts]
    assert values[0] == 0.0 and values[49] == 0.0  # before 0.5 s: the delay
    assert values[60] == pytest.approx(45.0)  # half-way up the 0.2 s rise
    assert max(values) == pytest.approx(90.0)
    assert values[int(1.5 * 100)] == pytest.approx(90.0)  # held for 1 s after the rise
    assert values[int(1.95 * 100)] == pytest.approx(90.0 * (1 - 0.25 / 0.5))  # on its way back
    assert values[-1] == 0.0  # back at neutral


def test_a_wrong_ball_gets_the_opposite_sign_and_the_pointing_at_the_same_ball_is_no_new_judgement(tmp_path):
    person = teacher(tmp_path)
    person.joystick_begin(0.0)
    gaze = [person.joystick(seen(1, gaze="ball_red"), t / 100) for t in range(100)]
    assert min(gaze) == pytest.approx(-90.0)  # step 1 wants ball_blue
    point = [person.joystick(seen(1, gaze="ball_red", pointing="ball_red"), t / 100) for t in range(100, 400)]
    assert point[-1] == 0.0  # released as before: one judgement


def test_hesitation_gets_weak_or_strong_negative_feedback(tmp_path):
    person = teacher(tmp_path)
    person.joystick_begin(0.0)
    right = [person.joystick(seen(0, hand="ball_red"), t / 100) for t in range(300)]
    assert right[-1] == pytest.approx(-5.0)  # held for as long as it hesitates
    person.joystick_begin(3.0)
    wrong = [person.joystick(seen(0, hand="ball_green"), 3 + t / 100) for t in range(300)]
    assert wrong[-1] == pytest.approx(-20.0)


def test_the_stick_is_continuous_from_one_action_to_the_next(tmp_path):
    person = teacher(tmp_path)
    person.joystick_begin(0.0)
    for t in range(80):
        person.joystick(seen(0, gaze="ball_red"), t / 100)
    person.joystick_begin(0.8)  # the next action begins while the stick is held
    assert person.joystick(seen(1), 0.8) == pytest.approx(90.0)


def test_the_wrong_feedback_rate_is_the_profiles(tmp_path):
    person = teacher(tmp_path, wrong=0.2)
    flips = 0
    for k in range(500):
        person.joystick_begin(10.0 * k)
        value = 0.0
        for t in range(150):
            value = person.joystick(seen(0, gaze="ball_red"), 10.0 * k + t / 100)
        flips += value < 0
    assert 0.15 < flips / 500 < 0.25


def test_profile_errors_name_the_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(PROFILE.replace("WRONG", "1.5").replace("peak: [90, 90]", "peak: [90, 10]"))
    with pytest.raises(TreeError) as info:
        open_participant(str(path))
    text = str(info.value)
    assert "bad.yaml:6" in text and "peak" in text
    assert "bad.yaml:10" in text and "wrong_feedback" in text


def test_the_interactive_teacher_types_the_stick_once_the_robot_shows_a_ball():
    out = io.StringIO()
    person = InteractiveParticipant(stdin=io.StringIO("far too much\n250\n-60\n"), stdout=out)
    person.joystick_begin(0.0)
    assert person.joystick(seen(0), 0.0) == 0.0  # nothing shown yet: not asked
    assert person.joystick(seen(0, gaze="ball_red"), 0.5) == -60.0
    assert person.joystick(seen(0, gaze="ball_red", pointing="ball_red"), 2.0) == -60.0  # held
    assert out.getvalue().count("Joystick") == 3  # asked again after each bad answer
    assert "ball_red" in out.getvalue()


def test_a_tree_with_a_joystick_needs_a_teacher_who_has_one():
    with pytest.raises(ParticipantError, match="joystick"):
        check_participant(open_participant("tlpc_01"), {"joystick"})
    check_participant(open_participant("td_01"), {"joystick"})


def habits(tmp_path, extra: str) -> TdTeacher:
    path = tmp_path / "habits.yaml"
    path.write_text(PROFILE.replace("WRONG", "0.0") + extra)
    person = open_participant(str(path))
    assert isinstance(person, TdTeacher)
    person.reset(0)
    return person


def test_a_gaze_is_answered_after_its_own_delay_unless_the_pointing_comes_first(tmp_path):
    """gaze_reaction_s 1.5 s (sd 0): a gaze at 0 s is answered from 1.5 s; when the pointing at the
    same ball begins at 0.6 s, they answer it after their 0.5 s reaction, from 1.1 s."""
    person = habits(tmp_path, "gaze_reaction_s: {mean: 1.5, sd: 0.0}\n")
    person.joystick_begin(0.0)
    late = [person.joystick(seen(0, gaze="ball_red"), t / 100) for t in range(300)]
    assert late[150] == 0.0 and late[160] == pytest.approx(45.0) and late[200] == pytest.approx(90.0)
    person = habits(tmp_path, "gaze_reaction_s: {mean: 1.5, sd: 0.0}\n")
    person.joystick_begin(0.0)
    cues = [seen(0, gaze="ball_red", pointing="ball_red" if t >= 60 else None) for t in range(300)]
    early = [person.joystick(c, t / 100) for t, c in enumerate(cues)]
    assert early[110] == 0.0 and early[120] == pytest.approx(45.0) and early[140] == pytest.approx(90.0)


def test_turning_the_stick_from_negative_to_positive_takes_reverse_s_longer(tmp_path):
    """Hesitation over the right ball (-5, held), then the gaze at it at 2 s: the reaction (0.5 s)
    plus reverse_s (0.8 s): the stick leaves -5 at 3.3 s and is at +90 at 3.5 s."""
    person = habits(tmp_path, "reverse_s: 0.8\n")
    person.joystick_begin(0.0)
    cues = [seen(0, hand="ball_red") if t < 200 else seen(0, gaze="ball_red") for t in range(500)]
    values = [person.joystick(c, t / 100) for t, c in enumerate(cues)]
    assert values[199] == pytest.approx(-5.0) and values[330] == pytest.approx(-5.0)
    assert values[340] == pytest.approx(-5.0 + 95.0 / 2) and values[350] == pytest.approx(90.0)


def test_a_carried_move_is_held_into_the_next_action_until_something_new_is_judged(tmp_path):
    person = habits(tmp_path, "carry: 1.0\n")
    person.joystick_begin(0.0)
    for t in range(300):
        person.joystick(seen(0, pointing="ball_red"), t / 100)  # hold_s 1 s would have let go by 2.2 s
    person.joystick_begin(3.0)
    assert person.joystick(seen(1), 5.0) == pytest.approx(90.0)  # still held in the next action
    values = [person.joystick(seen(1, pointing="ball_red"), 5.0 + t / 100) for t in range(100)]
    assert values[0] == pytest.approx(90.0) and values[-1] == pytest.approx(-90.0)  # step 1 wants blue
    assert values[60] == pytest.approx(0.0)  # half-way through the 0.2 s rise from +90 to -90


def test_without_the_new_habits_a_profile_moves_as_before(tmp_path):
    """A profile without gaze_reaction_s, reverse_s and carry draws and answers as before issue 26."""
    old, new = teacher(tmp_path), habits(tmp_path, "")
    for person in (old, new):
        person.joystick_begin(0.0)
    a = [old.joystick(seen(0, gaze="ball_red"), t / 100) for t in range(300)]
    b = [new.joystick(seen(0, gaze="ball_red"), t / 100) for t in range(300)]
    assert a == b and a[49] == 0.0 and a[60] == pytest.approx(45.0)


def test_a_teacher_who_flips_more_than_the_calibration_allows_is_warned_at_the_line(tmp_path):
    (warning,) = teacher(tmp_path, wrong=0.1).calibration()
    assert (
        warning.severity == "warning"
        and warning.location.line == 10
        and "0.1 of the actions" in warning.message
    )
    assert teacher(tmp_path, wrong=0.03).calibration() == []
    for k in range(1, 6):
        assert open_participant(f"td_{k:02d}").calibration() == []


def test_the_timing_habits_errors_name_the_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(
        PROFILE.replace("WRONG", "0.0") + "gaze_reaction_s: {mean: -1, sd: 0.2}\nreverse_s: 99\ncarry: 2\n"
    )
    with pytest.raises(TreeError) as info:
        open_participant(str(path))
    text = str(info.value)
    assert "bad.yaml:11" in text and "mean must be a number from 0 to 30, got -1" in text
    assert "bad.yaml:12" in text and "reverse_s must be a number from 0 to 10, got 99" in text
    assert "bad.yaml:13" in text and "carry must be a number from 0 to 1, got 2" in text
