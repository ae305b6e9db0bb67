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


def teacher(text: str, name: str = "m.yaml") -> TeachingParticipant:
    return TeachingParticipant(read_teacher(load_yaml_text(text, name), name))


EXACT = "model: eirl\nname: m\nhandling: {heater: [retry, pick_place tray, giveup]}\n"
NO_RETRY = ["pick_place tray", "pick_place ring", "giveup"]


def test_the_first_preferred_action_that_is_proposed_is_wanted_chosen_and_liked():
    alex = teacher(EXACT)
    alex.reset(0)
    assert alex.choose(situation("grasp_missed"), HEATER) == "retry"
    assert alex.choose(situation("object_missing", NO_RETRY), NO_RETRY) == "pick_place tray"
    only = ["pick_place ring", "giveup"]
    assert alex.choose(situation("unreachable", only), only) == "giveup"
    assert alex.judge(situation("grasp_missed"), "retry") is True
    assert alex.judge(situation("grasp_missed"), "pick_place tray") is False
    shipped = open_participant("alex")
    assert shipped.response_time_s("choose") == 4.0 and shipped.response_time_s("judge") == 1.5


def test_the_five_shipped_users_differ_and_all_make_mistakes():
    wanted = {
        u: open_participant(u).wanted(situation("object_missing", NO_RETRY), NO_RETRY)
        for u in ("alex", "blair", "casey", "devon", "emery")
    }
    assert wanted == {
        "alex": "pick_place tray",
        "blair": "pick_place tray",
        "casey": "giveup",
        "devon": "pick_place ring",
        "emery": "pick_place ring",
    }
    for u in ("alex", "blair", "casey", "devon", "emery"):
        profile = open_participant(u).profile
        assert 0.0 < profile.mistake_rate <= 0.05 and 0.0 < profile.dislike_rate <= 0.1, u


def test_wrong_cards_happen_at_the_mistake_rate_and_are_seeded():
    user = teacher(EXACT.replace("name: m", "name: m\nmistake_rate: 0.25"))
    user.reset(3)
    picks = [user.choose(situation("grasp_missed"), HEATER) for _ in range(2000)]
    wrong = [p for p in picks if p != "retry"]
    assert 0.22 < len(wrong) / len(picks) < 0.28
    assert {p: wrong.count(p) / len(wrong) > 0.25 for p in set(wrong)} == dict.fromkeys(HEATER[1:], True)
    user.reset(3)
    assert [user.choose(situation("grasp_missed"), HEATER) for _ in range(2000)] == picks
    assert all(user.judge(situation("grasp_missed"), "retry") for _ in range(200))  # likes are sure


def test_a_wanted_handling_is_disliked_at_the_dislike_rate_a_wrong_one_always():
    user = teacher(EXACT.replace("name: m", "name: m\ndislike_rate: 0.2"))
    user.reset(5)
    dislikes = sum(not user.judge(situation("grasp_missed"), "retry") for _ in range(2000)) / 2000
    assert 0.17 < dislikes < 0.23
    assert not any(user.judge(situation("grasp_missed"), "giveup") for _ in range(200))
    user.reset(5)
    again = sum(not user.judge(situation("grasp_missed"), "retry") for _ in range(2000)) / 2000
    assert again == dislikes  # seeded


def test_the_preference_changes_after_n_runs():
    user = teacher(EXACT + "change: {after_runs: 2, handling: {heater: [giveup]}}\n")
    wanted = []
    for seed in range(4):  # a run begins with each reset
        user.reset(seed)
        wanted.append(user.choose(situation("grasp_missed"), HEATER))
    assert wanted == ["retry", "retry", "giveup", "giveup"]
    assert user.profile.ranking("tray", "x", runs=5) == []  # steps not in the change keep theirs


@pytest.mark.parametrize(
    "line, expected",
    [
        ("mistake_rate: 2", "3:15: error: 'mistake_rate' must be a probability between 0 and 1, got 2"),
        ("dislike_rate: -0.1", "3:15: error: 'dislike_rate' must be a probability between 0 and 1, got -0.1"),
        (
            "dislike_rate: often",
            "3:15: error: 'dislike_rate' must be a probability between 0 and 1, got 'often'",
        ),
        ("change: {after_runs: 0, handling: {heater: [giveup]}}", "3:22: error: 'change.after_runs' must be"),
        ("change: {after_runs: 2}", "3:9: error: 'change.handling' must map steps to lists of actions"),
        ("change: {after: 2, handling: {heater: [giveup]}}", "3:10: error: unknown key 'after' in 'change'"),
        ("mistake: 0.1", "3:1: error: unknown key 'mistake' in an eirl profile"),
        # the robot waits this long, tick by tick: 1e308 s never ended
        ("choice_time_s: 1e308", "3:16: error: 'choice_time_s' must be a number of seconds from 0 to 600"),
        ("judge_time_s: -1", "3:15: error: 'judge_time_s' must be a number of seconds from 0 to 600"),
    ],
)
def test_a_bad_value_names_the_file_line_and_value(line, expected):
    text = f"model: eirl\nname: bad\n{line}\nhandling: {{heater: [retry]}}\n"
    with pytest.raises(TreeError) as info:
        read_teacher(load_yaml_text(text, "bad.yaml"), "bad.yaml")
    found = [str(d) for d in info.value.diagnostics]
    assert any(d.startswith("bad.yaml:" + expected) for d in found), found


def test_a_bad_handling_list_names_its_line():
    text = "model: eirl\nname: bad\nhandling:\n  heater: retry\n"
    with pytest.raises(TreeError) as info:
        read_teacher(load_yaml_text(text, "bad.yaml"), "bad.yaml")
    (found,) = [str(d) for d in info.value.diagnostics]
    assert found.startswith("bad.yaml:4:11: error: handling.heater must be a list of handling actions")


def test_a_participant_that_cannot_answer_what_the_tree_asks_is_a_usage_error(capsys):
    from hrc.orchestrator.cli import main

    assert main(["run", "box_assembly", "--participant", "cautious", "--physics", "kinematic"]) == 2
    err = capsys.readouterr().err
    assert "participant 'cautious' (EraoParticipant) cannot choose or judge" in err and "'recover'" in err
    assert main(["run", "birdhouse_handover", "--participant", "alex", "--physics", "kinematic"]) == 2
    assert "cannot react" in capsys.readouterr().err
