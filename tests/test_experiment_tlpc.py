"""``hrc experiment tlpc``: the TLPC protocol end to end through the CLI (on a budget small
enough for CI), every fetch judged by the letter the person wants next."""

from __future__ import annotations

import pytest
from cli_run import tiny_experiment
from golden import same_as_saved

from hrc.orchestrator.experiments import tlpc
from hrc.orchestrator.hri.participant import profiles_dir

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
TINY = {"after_switch": 1, "tests": 2, "partial_starts": 2, "period_s": 0.1, "pretrain_steps": 300}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out, folder = tmp_path_factory.mktemp("tlpc"), tmp_path_factory.mktemp("people")
    person = folder / "tlpc_01.yaml"  # the shipped teacher, switching after 2 collaborations
    person.write_text((profiles_dir() / "tlpc_01.yaml").read_text().replace("after: 8", "after: 2"))
    return tiny_experiment(tlpc, TINY, out, [person], "--seeds", "1")


def test_every_figure_is_keyed_by_learner_with_the_participants_beside_it(tiny_run):
    code, out, figures = tiny_run
    assert code == 0 and figures["seeds"] == [0]
    for name in (
        "first_fetch_accept_rate",
        "jump_in_accept_rate",
        "rejections_per_sequence",
        "assembly_time_s",
    ):
        cell = figures[name]
        assert set(cell) == {*tlpc.LEARNERS, "per_participant"}
        assert cell["per_participant"]["tlpc_01"]["dqfd"]["n"] == 1
    assert figures["hyperparameters"]["protocol"]["pretrain_steps"] == 300
    learners = figures["hyperparameters"]["learners"]
    assert learners["dqfd"]["kind"] == "dqfd" and learners["dqfd"]["max_length"] == 8
    assert learners["dqfd"]["margin"] == 0.8 and learners["state_machine"]["kind"] == "state_machine"
    for name in figures["figures"]:
        assert (out / name).read_bytes().startswith(PNG_MAGIC)
    sessions = figures["sessions"]
    assert {s["learner"] for s in sessions} == {
        "dqfd",
        "no_demonstrations",
        "state_machine",
        "dqfd_before_26",
    }
    assert learners["dqfd"]["online_demo_fraction"] == 0.0 and learners["dqfd"]["own_n_step"] is True
    assert learners["dqfd_before_26"]["online_demo_fraction"] == 0.5
    assert learners["dqfd_before_26"]["own_n_step"] is False
    for s in sessions:
        assert len(s["collaborations"]) == 3 and s["switch_after"] == 2
        assert all(c["complete"] for c in s["collaborations"])
        assert s["collaborations"][2]["word"] == "BLOOM"  # the new habit after the switch
        for phase in ("after_pretraining", "after_learning"):
            assert s["tests"][phase]["from_start"]["collaborations"] == 2
            assert s["tests"][phase]["jump_in"]["collaborations"] == 2


def test_the_demonstrations_pay_off_in_the_first_fetches(tiny_run):
    _, _, figures = tiny_run
    rate = figures["first_fetch_accept_rate"]
    assert rate["dqfd"]["mean"] > rate["no_demonstrations"]["mean"] + 0.3
    rejections = figures["rejections_per_sequence"]
    assert rejections["dqfd"]["mean"] < rejections["no_demonstrations"]["mean"]


def test_the_habit_predictor_by_hand():
    runs = [{"word": w, "head_start": ""} for w in ("ROBOT", "ROMOT", "BOAT")]
    weights = {"ROBOT": 0.5, "ROMOT": 0.3, "BOAT": 0.2}
    # from the start it fetches R (0.8 > 0.2) and, at RO, B (0.5 > 0.3): BOAT's B and ROMOT's M
    # are missed, 12 of 14 states right
    assert tlpc.ceiling(runs, weights) == pytest.approx(12 / 14)
    # jumping in after the first part: only ROMOT's M is missed, 10 of 11
    runs = [{"word": w, "head_start": w[0]} for w in ("ROBOT", "ROMOT", "BOAT")]
    assert tlpc.ceiling(runs, weights) == pytest.approx(10 / 11)
    assert tlpc.ceiling([{"word": None, "head_start": ""}], weights) is None


def test_every_test_from_the_start_begins_with_the_persons_head_start_and_has_its_bounds(tiny_run):
    """Issue 26: no collaboration, learning or test, begins from an empty row; the bounds of what
    the demonstrations and the habits can teach are beside DQfD's figure."""
    figures = tiny_run[2]
    for s in figures["sessions"]:
        assert all(len(c["head_start"]) >= 1 for c in s["collaborations"])
        for phase in s["tests"].values():
            assert all(len(r["head_start"]) >= 1 for r in phase["runs"])
    bound = figures["first_fetch_bound_demonstrations"]["dqfd"]
    assert bound["n"] == 1 and 0.5 <= bound["mean"] <= 1.0
    assert figures["first_fetch_bound_habits"] == figures["first_fetch_ceiling"]
    adaptation = figures["adaptation_collaborations"]["dqfd"]
    assert adaptation["sessions"] == 1 and adaptation["adapted_within_5"] in (0, 1)


def test_the_figures_are_the_ones_saved_before_the_runner_changed(tiny_run):
    """The same seeds give the same figures as the code before the experiment runner (issue 25)."""
    assert same_as_saved("tlpc", tiny_run[2]) == []


def test_the_doctests_hold():
    """The demonstrations' majority predictor (ties to the first shown) and the habit predictor by hand."""
    import doctest

    failed, tried = doctest.testmod(tlpc)
    assert tried > 0 and failed == 0
