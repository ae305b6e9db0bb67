"""The teaching participant of the eIRL box assembly: preferences, mistakes, profile errors."""

from __future__ import annotations

import pytest

from hrc.orchestrator import TreeError
from hrc.orchestrator.hri.eirl_teacher import TeachingParticipant, read_teacher
from hrc.orchestrator.hri.participant import open_participant
from hrc.source import load_yaml_text

HEATER = ["retry", "pick_place tray", "pick_place ring", "giveup"]


def situation(deviation: str, options=HEATER, step="heater") -> dict:
    return {"step": step, "deviation": deviation, "state": ["base"], "options": list(options)}


def test_the_first_preferred_action_that_is_proposed_is_chosen_and_liked():
    alex = open_participant("alex")
    assert alex.choose(situation("grasp_missed"), HEATER) == "retry"
    assert alex.choose(situation("unreachable"), HEATER) == "pick_place tray"  # by_deviation
    no_tray = ["retry", "pick_place ring", "giveup"]
    assert alex.choose(situation("unreachable", no_tray), no_tray) == "giveup"
    assert alex.judge(situation("unreachable"), "pick_place tray") is True
    assert alex.judge(situation("unreachable"), "retry") is False
    assert alex.response_time_s("choose") == 4.0 and alex.response_time_s("judge") == 1.5


def test_the_five_shipped_users_differ_at_the_heater_step():
    wanted = {
        u: open_participant(u).choose(situation("unreachable"), HEATER)
        for u in ("alex", "blair", "casey", "devon", "emery")
    }
    assert wanted == {
        "alex": "pick_place tray",
        "blair": "pick_place tray",
        "casey": "giveup",
        "devon": "pick_place ring",
        "emery": "pick_place ring",
    }


def test_mistakes_happen_at_the_configured_rate_and_are_seeded():
    doc = load_yaml_text("model: eirl\nname: m\nmistake_rate: 0.25\nhandling: {heater: [retry]}\n", "m.yaml")
    user = TeachingParticipant(read_teacher(doc, "m.yaml"))
    user.reset(3)
    picks = [user.choose(situation("grasp_missed"), HEATER) for _ in range(2000)]
    wrong = sum(p != "retry" for p in picks) / len(picks)
    assert 0.22 < wrong < 0.28
    user.reset(3)
    assert [user.choose(situation("grasp_missed"), HEATER) for _ in range(2000)] == picks
    flips = sum(not user.judge(situation("grasp_missed"), "retry") for _ in range(2000)) / 2000
    assert 0.22 < flips < 0.28


def test_a_bad_profile_names_the_file_line_and_value():
    text = "model: eirl\nname: bad\nmistake_rate: 2\nhandling:\n  heater: retry\n"
    with pytest.raises(TreeError) as info:
        read_teacher(load_yaml_text(text, "bad.yaml"), "bad.yaml")
    found = [str(d) for d in info.value.diagnostics]
    assert found[0].startswith(
        "bad.yaml:3:15: error: 'mistake_rate' must be a number between 0 and 1.0, got 2"
    )
    assert found[1].startswith("bad.yaml:5:11: error: handling.heater must be a list of handling actions")


def test_a_participant_that_cannot_answer_what_the_tree_asks_is_a_usage_error(capsys):
    from hrc.orchestrator.cli import main

    assert main(["run", "box_assembly", "--participant", "cautious", "--physics", "kinematic"]) == 2
    err = capsys.readouterr().err
    assert "participant 'cautious' (EraoParticipant) cannot choose or judge" in err and "'recover'" in err
    assert main(["run", "birdhouse_handover", "--participant", "alex", "--physics", "kinematic"]) == 2
    assert "cannot react" in capsys.readouterr().err
