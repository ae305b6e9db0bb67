"""``hrc experiment eirl --quick``: the eIRL paper's evaluation end to end, through the CLI."""

from __future__ import annotations

import json

import pytest

from hrc.orchestrator.cli import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("eirl")
    code = main(["experiment", "eirl", "--quick", "--out", str(out), "--seed", "0"])
    return code, out, json.loads((out / "figures.json").read_text())


def test_quick_run_writes_the_figures_and_plots(quick_run):
    code, out, figures = quick_run
    assert code == 0 and figures["mode"] == "quick"
    for key in ("profile_match_rate", "handling_time_assisted_s", "handling_time_exploration_s"):
        assert isinstance(figures[key], float), key
    for name in figures["figures"]:
        data = (out / name).read_bytes()
        assert len(data) > 1000 and data.startswith(PNG_MAGIC), name


def test_with_no_mistakes_the_learned_profiles_are_the_users_and_no_question_is_repeated(quick_run):
    _, _, figures = quick_run
    assert figures["profiles_judged"] >= len(figures["users"])  # every user taught something
    assert figures["profile_match_rate"] == 1.0
    assert figures["queries_after_first_teaching"] == 0
    for user in figures["users"]:
        assert figures["teaching"][user]["deviations"], user


def test_asked_once_the_robot_does_what_the_user_wants_exploring_takes_turns(quick_run):
    _, _, figures = quick_run
    assert figures["all_liked"]["assisted"]  # one question, then what the user wanted
    rows = {(r["user"], r["step"], r["kind"], r["mode"]): r for r in figures["handling_times"]}
    for row in rows.values():
        if row["mode"] == "assisted":
            assert row["executions"] == 1 and row["questions"] == 1, row
        else:
            assert row["questions"] == 0, row
    # exploring, the robot knows once it has tried every proposed action (4 at the heater step)
    explored = rows[("blair", "heater", "slip", "exploration")]
    assert explored["actions"] == ["retry", "pick_place tray", "pick_place ring", "giveup"]
    assert explored["liked"]  # blair liked one of them: the tray first
    assert explored["handling_time_s"] > rows[("blair", "heater", "slip", "assisted")]["handling_time_s"]
    assert (
        figures["handling_time_by_step"]["heater"]["exploration"]
        > figures["handling_time_by_step"]["heater"]["assisted"]
    )


def test_each_users_vectors_are_saved_in_their_profile(quick_run):
    from hrc.policies.eirl import DeviationQ
    from hrc.policies.store import load_state

    _, out, figures = quick_run
    for user in figures["users"]:
        handler = DeviationQ()
        load_state(out / "profiles" / user / "deviations.npz", handler)
        assert handler.vectors, user
