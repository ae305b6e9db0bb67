"""``hrc experiment transparency``: the paper-003 protocol end to end through the CLI (on a budget
small enough for CI), every epoch judged by the teacher's sequence from the profile file."""

from __future__ import annotations

import pytest
from cli_run import tiny_experiment
from golden import never_flipping_teacher, same_as_saved

from hrc.orchestrator.cli import main
from hrc.orchestrator.experiments import transparency
from hrc.orchestrator.hri.participant import profiles_dir
from hrc.orchestrator.treefile import load_tree

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
TINY = {"epochs": 6, "period_s": 0.05, "horizon_s": 16.0}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out, folder = tmp_path_factory.mktemp("transparency"), tmp_path_factory.mktemp("people")
    person = never_flipping_teacher(folder)  # the shipped teacher, making no sign errors
    return tiny_experiment(transparency, TINY, out, [person], "--seeds", "1")


def test_every_figure_is_keyed_by_condition_with_the_participants_beside_it(tiny_run):
    code, out, figures = tiny_run
    assert code == 0 and figures["seeds"] == [0]
    for name in ("epochs_to_highest_accuracy", "test_accuracy", "wrong_reward_rate", "failed_sessions"):
        cell = figures[name]
        assert set(cell) == {*transparency.CONDITIONS, "per_participant"}
        assert cell["per_participant"]["td_01"]["mechanical"]["n"] == 1
    assert figures["epochs_to_highest_accuracy"]["transparent"]["n"] == 1
    failed = figures["failed_sessions"]["mechanical"]
    assert failed["mean"] == failed["share"] == failed["failed"] / failed["n"]
    assert figures["hyperparameters"]["protocol"]["epochs"] == 6
    learner = figures["hyperparameters"]["learner"]
    assert learner["kind"] == "td_expressive" and learner["alpha"] == 0.8 and learner["gamma"] == 0.9
    assert figures["participants"][0]["name"] == "td_01"
    for name in figures["figures"]:
        assert (out / name).read_bytes().startswith(PNG_MAGIC)
    assert len(figures["sessions"]) == len(transparency.CONDITIONS)


def test_a_teacher_who_never_errs_teaches_more_than_the_first_epoch_knew(tiny_run):
    _, _, figures = tiny_run
    for condition, points in figures["greedy_accuracy_by_epoch"].items():
        assert len(points) == 6
        assert points[-1]["mean"] > points[0]["mean"], condition


def test_sessions_are_judged_by_the_profiles_sequence(tiny_run):
    _, _, figures = tiny_run
    sequence = ["ball_red", "ball_blue", "ball_green", "ball_yellow", "ball_purple"]
    for s in figures["sessions"]:
        assert s["sequence"] == sequence
        right = [a["right"] for a in s["test"]]
        assert right == [f"ball_{a['ball']}" == want for a, want in zip(s["test"], sequence, strict=True)]
        assert s["test_accuracy"] == sum(right) / 5 and s["failed"] == (sum(right) < 5)
        assert s["epochs_to_highest_accuracy"] == s["greedy_accuracy"].index(max(s["greedy_accuracy"])) + 1


def test_the_anticipatory_gaze_comes_first_only_in_certain_transparent_actions(tiny_run):
    _, _, figures = tiny_run
    gaze = figures["anticipatory_gaze"]
    assert gaze["mechanical"]["mechanical"]["share"] == 0.0
    assert gaze["mechanical_quick_gesture"]["mechanical"]["share"] == 0.0
    for condition in (c for c in transparency.CONDITIONS if not c.startswith("mechanical")):
        assert gaze[condition]["uncertain"]["share"] == 0.0
        if "certain" in gaze[condition]:
            assert gaze[condition]["certain"]["share"] == 1.0


def test_the_feedback_over_time_has_fig5s_panels(tiny_run):
    _, _, figures = tiny_run
    over = figures["feedback_over_time"]
    assert set(over["mechanical"]) == {"mechanical"}
    assert over["mechanical"]["mechanical"]["gaze_s"] is None  # it never looks at a ball
    entry = over["transparent"]["uncertain"]
    assert entry["hesitate_s"] == pytest.approx(0.0, abs=0.06) and entry["gaze_s"] > entry["hesitate_s"]
    assert len(entry["right"]["mean"]) == 160 and entry["right"]["actions"] + entry["wrong"]["actions"] > 0


def test_the_measures_by_hand():
    assert (
        transparency.greedy_accuracy(["red", "blue", "red"], ["ball_red", "ball_green", "ball_red"]) == 2 / 3
    )
    assert transparency.epochs_to_highest([0.2, 0.6, 1.0, 0.8, 1.0]) == 3
    assert transparency.epochs_to_highest([0.4, 0.4]) == 1
    assert transparency._order(0)[0] == "mechanical" and transparency._order(1)[-1] == "mechanical"


def test_the_quick_gesture_ablations_point_as_fast_as_the_skill_allows_the_others_as_long_as_they_hold():
    tree = load_tree(transparency.TREE)
    assert tree.blackboard["point_gesture_s"] == tree.blackboard["point_hold_s"] == 2.5  # papers/003 l. 202
    for condition in transparency.CONDITIONS:
        board = {**tree.blackboard, **transparency.blackboard_for(condition, {})}
        quick = condition.endswith("_quick_gesture")
        assert board["point_gesture_s"] == (0.0 if quick else 2.5), condition
        assert board["point_hold_s"] == (2.0 if quick else 2.5), condition
        assert board["condition"] == ("mechanical" if condition.startswith("mechanical") else "transparent")


def test_a_teacher_wanting_a_ball_the_scene_lacks_is_refused_at_its_line(tmp_path, capsys):
    person = tmp_path / "bad.yaml"
    text = (profiles_dir() / "td_01.yaml").read_text().replace("ball_green", "ball_orange")
    person.write_text(text)
    line = next(k for k, ln in enumerate(text.splitlines(), 1) if ln.startswith("sequence:"))
    argv = ["experiment", "transparency", "--quick", "--seeds", "1", "--out", str(tmp_path / "out")]
    code = main([*argv, "--participants", str(person)])
    err = capsys.readouterr().err
    assert code == 2 and f"bad.yaml:{line}:" in err and "ball_orange" in err and "Traceback" not in err


def test_the_experiments_balls_are_the_trees():
    tree = load_tree(transparency.TREE)
    cues = next(n for n in tree.root.walk() if n.type == "robot_cues")
    assert tuple(cues.params["targets"]) == transparency.BALLS


def test_fig6s_windows_are_measured_beside_the_papers(tiny_run):
    """Issue 26: the mean feedback per sub-action, per teacher, with the paper's mean, sd and SE."""
    windows = tiny_run[2]["fig6_windows"]
    assert set(windows) == {c for c in transparency.CONDITIONS if not c.startswith("mechanical")}
    cell = windows["transparent"]["uncertain.gaze.wrong"]
    assert cell["paper"] == {"mean": -21.24, "sd": 40.29, "se": pytest.approx(40.29 / 23**0.5)}
    assert len(windows["transparent"]) == len(transparency.PAPER_FIG6)
    for c in windows.values():
        for v in c.values():
            assert v["n"] in (0, 1) and (v["mean"] is None or -100 <= v["mean"] <= 100)
    whole = tiny_run[2]["epochs_to_highest_accuracy_whole"]
    for condition in transparency.CONDITIONS:
        sessions = [
            s for s in tiny_run[2]["sessions"] if s["condition"] == condition and not s["never_whole"]
        ]
        assert whole[condition]["n"] == len(sessions)


def test_the_sub_action_windows_by_hand():
    action = {
        "hesitate_s": 0.0,
        "gaze_s": 6.0,
        "point_s": 9.0,
        "readings": [-10.0] * 600 + [50.0] * 300 + [0.0] * 300,
    }
    assert transparency.window_mean(action, "hesitation") == -10.0
    assert (
        transparency.window_mean(action, "gaze") == 50.0
        and transparency.window_mean(action, "pointing") == 0.0
    )
    assert transparency.window_mean(action, "gaze_to_pointing") == 25.0  # 8.5-9 s at 50, 9-9.5 s at 0
    assert transparency.window_mean({**action, "gaze_s": None}, "gaze") is None


def test_the_figures_are_the_ones_saved_before_the_runner_changed(tiny_run):
    """The same seeds give the same figures as the code before the experiment runner (issue 25)."""
    assert same_as_saved("transparency", tiny_run[2]) == []


def test_the_doctests_hold():
    import doctest

    failed, tried = doctest.testmod(transparency)
    assert tried > 0 and failed == 0
