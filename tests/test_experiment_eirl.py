"""``hrc experiment eirl --quick``: the eIRL paper's evaluation end to end, through the CLI — a
learning phase, a test phase judged against the profile files, and Fig. 6a's handling times."""

from __future__ import annotations

import json

import pytest
from golden import same_as_saved

from hrc.orchestrator.cli import main
from hrc.orchestrator.experiments.eirl import STEPS, StatedPreference, one_vector_ceiling
from hrc.orchestrator.hri.participant import profiles_dir

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
NAMES = ["alex", "blair", "casey", "devon", "emery"]


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("eirl")
    code = main(["experiment", "eirl", "--quick", "--out", str(out), "--seed", "0"])
    return code, out, json.loads((out / "figures.json").read_text())


def test_quick_run_writes_the_issues_keys_and_the_plots(quick_run):
    code, out, figures = quick_run
    assert code == 0 and figures["mode"] == "quick" and figures["seeds"] == [0, 1]
    assert [p["name"] for p in figures["participants"]] == NAMES
    assert all(len(p["sha256"]) == 64 for p in figures["participants"])
    for name in NAMES:
        p = figures["per_participant"][name]
        for key in (
            "test_queries_per_situation",
            "match_rate",
            "handling_time_assisted_s",
            "handling_time_exploration_s",
        ):
            assert isinstance(p[key]["mean"], float), (name, key)
        assert len(p["match_rate"]["seeds"]) == 2  # per seed, mean and sd beside
        assert set(p["handling_by_step"]) == set(STEPS)
        for step, actions in zip(STEPS, (4, 3, 2), strict=True):  # Fig. 5's handling actions
            row = p["handling_by_step"][step]
            assert row["actions"] == actions and row["assisted_s"]["mean"] > 0 < row["exploration_s"]["mean"]
    for name in figures["figures"]:
        data = (out / name).read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_MAGIC), name


def test_every_hyperparameter_and_teacher_parameter_is_recorded(quick_run):
    _, _, figures = quick_run
    h = figures["hyperparameters"]
    assert h["learner"] == {
        "kind": "eirl",
        "params": {"r_max": 1.0, "alpha": 1.0, "gamma": 0.0, "ties": "random"},
    }
    assert h["baseline"]["kind"] == "eirl_explore" and h["baseline"]["params"]["explore_order"] == "random"
    assert h["protocol"]["executions"] == 3 and h["protocol"]["extra_chance"] == 0.3
    assert h["teachers"]["devon"]["change_after_runs"] == 3
    assert all(h["teachers"][n]["mistake_rate"] > 0 and h["teachers"][n]["dislike_rate"] > 0 for n in NAMES)


def test_the_test_phase_re_meets_the_taught_situations_and_is_judged_on_the_file(quick_run):
    _, _, figures = quick_run
    for name in NAMES:
        stated = StatedPreference(profiles_dir() / f"{name}.yaml")
        for run in figures["runs"][name]:
            taught = [e for e in run["test"]["deviations"] if e["taught"]]
            assert taught, (name, run["seed"])  # every seed re-met something it was taught
            for e in run["test"]["deviations"]:
                assert e["runs_over"] >= 3  # after the 3 learning runs
                assert e["stated"] == stated.wanted(e["step"], e["deviation"], e["options"], e["runs_over"])
                assert e["match"] == (e["robot_chose"] and e["first_action"] == e["stated"])


def test_the_one_vector_ceiling_is_worked_by_hand():
    # pair p: a slip (retry wanted, all proposed) and a part gone (tray wanted, retry not proposed).
    # Holding retry: 1 + a tie of zeros over {tray, giveup} = 1.5; holding tray: 0 + 1 = 1; so 1.5
    # of 2. Pair q: the one action wanted: 1. Ceiling (1.5 + 1) / 3.
    cases = [
        ("p", ["retry", "tray", "giveup"], "retry"),
        ("p", ["tray", "giveup"], "tray"),
        ("q", ["giveup"], "giveup"),
    ]
    assert one_vector_ceiling(cases) == pytest.approx(2.5 / 3)
    assert one_vector_ceiling([("p", ["a", "b"], "b"), ("p", ["a", "b"], "b")]) == 1.0
    assert one_vector_ceiling([]) == 0.0


def test_the_one_vector_ceiling_is_recorded_per_seed(quick_run):
    _, _, figures = quick_run
    for name in NAMES:
        p = figures["per_participant"][name]
        assert len(p["match_ceiling_one_vector"]["seeds"]) == len(p["match_rate"]["seeds"])
        assert all(0.0 <= c <= 1.0 for c in p["match_ceiling_one_vector"]["seeds"])
        # the learned best action is judged where the robot did not ask: never below the strict rate
        for strict, learned in zip(p["match_rate"]["seeds"], p["learned_match_rate"]["seeds"], strict=True):
            assert learned >= strict


def test_mistakes_dislikes_and_failures_are_visible_not_hidden(quick_run):
    _, _, figures = quick_run
    learning = [e for n in NAMES for r in figures["runs"][n] for e in r["learning"]["deviations"]]
    assert any(not e["liked"] for e in learning)  # the dislike path runs in the experiment
    for e in learning:
        assert e["after_failure"] == (bool(e["failed_actions"]) and e["liked"])
    counted = sum(sum(figures["per_participant"][n]["taught_after_failed_handling"]["seeds"]) for n in NAMES)
    assert counted == sum(e["after_failure"] for e in learning)


def test_assisted_handling_beats_exploring_at_the_heater_step_pooled(quick_run):
    """The direction of Fig. 6a where it is widest (4 actions), pooled over the five users."""
    _, _, figures = quick_run
    rows = [figures["per_participant"][n]["handling_by_step"]["heater"] for n in NAMES]
    assisted = sum(r["assisted_s"]["mean"] for r in rows)
    exploring = sum(r["exploration_s"]["mean"] for r in rows)
    assert assisted < exploring


def test_each_users_vectors_are_saved_in_their_profile(quick_run):
    from hrc.policies.eirl import DeviationQ
    from hrc.policies.store import load_state

    _, out, _ = quick_run
    for user in NAMES:
        handler = DeviationQ()
        load_state(out / "profiles" / user / "seed0" / "deviations.npz", handler)
        assert handler.vectors and all(k.count("|") == 1 for k in handler.vectors), user


def test_the_stated_preference_is_read_from_the_file_with_its_change(tmp_path):
    mine = tmp_path / "pat.yaml"
    mine.write_text(
        "model: eirl\nname: pat\nhandling: {heater: [pick_place ring, giveup], ring: [retry]}\n"
        "by_deviation: {heater: {unreachable: [giveup]}}\n"
        "change: {after_runs: 4, handling: {heater: [retry, giveup]}}\n"
    )
    stated = StatedPreference(mine)
    options = ["retry", "pick_place tray", "pick_place ring", "giveup"]
    assert stated.wanted("heater", "grasp_missed", options, 0) == "pick_place ring"
    assert stated.wanted("heater", "unreachable", options, 3) == "giveup"
    assert stated.wanted("heater", "grasp_missed", options, 4) == "retry"  # changed after 4 runs
    assert stated.wanted("tray", "x", ["retry", "giveup"], 9) == "retry"  # nothing stated: the first


def test_any_profile_file_runs_with_its_own_name(tmp_path):
    mine = tmp_path / "pat.yaml"
    mine.write_text((profiles_dir() / "blair.yaml").read_text().replace("name: blair", "name: pat"))
    out = tmp_path / "out"
    code = main(
        ["experiment", "eirl", "--quick", "--seeds", "1", "--out", str(out), "--participants", str(mine)]
    )
    figures = json.loads((out / "figures.json").read_text())
    assert code == 0 and list(figures["per_participant"]) == ["pat"] and figures["seeds"] == [0]
    assert figures["participants"][0]["file"] == str(mine)


def test_the_figures_are_the_ones_saved_before_the_runner_changed(quick_run):
    """The same seeds give the same figures as the code before the experiment runner (issue 25)."""
    assert same_as_saved("eirl", quick_run[2]) == []
