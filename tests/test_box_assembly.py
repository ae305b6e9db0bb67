"""The eIRL box assembly tree (papers/002, Fig. 5) in MuJoCo: the person places the base, the
robot the other parts; deviations injected physically are handled as the user teaches."""

from __future__ import annotations

import dataclasses
import io
from pathlib import Path

import pytest
from cli_run import hrc

from hrc.orchestrator import load_tree
from hrc.orchestrator.hri.eirl_teacher import TeachingParticipant
from hrc.orchestrator.hri.participant import PARTICIPANT, InteractiveParticipant, open_participant
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.runner import Runner
from hrc.scenes.world import MujocoWorld

TREES = Path(__file__).resolve().parents[1] / "trees"
PLACES = {"base": "place_box", "heater": "place_heater", "tray": "place_tray", "ring": "place_ring"}


def exact(name: str) -> TeachingParticipant:
    """The shipped profile without its human errors (no wrong cards, no stray dislikes, no change
    of mind): these tests check the tree, not the teacher (tests/test_teachers.py does)."""
    profile = open_participant(name).profile
    return TeachingParticipant(
        dataclasses.replace(profile, mistake_rate=0.0, dislike_rate=0.0, change_after_runs=None)
    )


def run(plan: dict, participant="alex", physics="kinematic", episodes=1, profile_dir=None, seed=0):
    world = MujocoWorld("box_assembly", physics=physics)
    person = exact(participant) if isinstance(participant, str) else participant
    runner = Runner(
        load_tree("box_assembly"),
        world=world,
        provide={PARTICIPANT: person},
        profile_dir=profile_dir,
        blackboard={"deviation_plan": plan},
    )
    return runner.run(episodes, seed), world, runner


def test_without_deviations_every_part_ends_on_its_place_with_physics():
    result, world, _ = run({}, physics="dynamic")
    assert result.ok, result.episodes[0].outcomes
    for part, place in PLACES.items():
        assert world.on_place(part, place), part
    assert "deviations" not in result.episodes[0].record
    assert world.min_limit_margin >= 0.0


def test_a_slipping_grasp_is_handled_as_the_user_chooses_with_physics():
    result, world, runner = run({"heater": "slip"}, physics="dynamic")
    assert result.ok
    (entry,) = result.episodes[0].record["deviations"]
    assert entry["deviation"] in ("grasp_missed", "grasp_lost")  # the skill's own reason
    assert entry["step"] == "heater" and entry["state"] == ["base"]
    assert entry["action"] == "retry" and entry["asked"] == 1 and entry["liked"]  # alex retries
    assert world.on_place("heater", "place_heater")
    vector = run_policies(runner)["deviations"].policy.vectors["base|heater"]
    assert vector == {"retry": 1.0, "pick_place tray": 0.0, "pick_place ring": 0.0, "giveup": 0.0}


def test_a_part_out_of_reach_the_user_moves_on_then_gives_up():
    result, world, _ = run({"heater": "out_of_reach"})
    episode = result.episodes[0]
    assert episode.status == "FAILURE" and episode.outcomes["recover"]["reasons"] == {"gave_up": 1}
    first, second = episode.record["deviations"]
    assert first["deviation"] == "unreachable" and first["action"] == "pick_place tray"
    assert second["state"] == ["base", "tray"] and second["action"] == "giveup"
    assert world.on_place("tray", "place_tray") and not world.on_place("heater", "place_heater")


def test_a_deviation_comes_at_its_own_step_and_spares_a_part_assembled_already():
    # blair handles the heater's slip by placing the tray first: the tray's deviation, due at
    # step 3, has not happened yet, so the tray is there to be proposed; at step 3 it is in the
    # box already and is left alone
    result, world, _ = run({"heater": "slip", "tray": "taken"}, participant="blair")
    assert result.ok
    record = result.episodes[0].record
    (entry,) = record["deviations"]
    assert entry["step"] == "heater" and "pick_place tray" in entry["options"]
    assert entry["action"] == "pick_place tray" and entry["liked"]
    assert record["injected"] == [{"heater": "slip"}, {}, {}]
    for part, place in PLACES.items():
        assert world.on_place(part, place), part


def test_the_taught_vectors_are_saved_per_user_and_reloaded(tmp_path):
    run({"tray": "taken"}, participant="blair", profile_dir=tmp_path / "blair")
    assert (tmp_path / "blair" / "deviations.npz").is_file()
    result, _, _ = run({"tray": "taken"}, participant="blair", profile_dir=tmp_path / "blair", seed=1)
    first, then = result.episodes[0].record["deviations"]  # the ring instead; then, still missing: give up
    assert first["asked"] == 0 and first["action"] == "pick_place ring" and first["liked"]
    assert then["state"] == ["base", "heater", "ring"] and then["asked"] == 0 and then["action"] == "giveup"


def test_interactively_the_cards_are_shown_and_the_person_likes_or_dislikes():
    answers = io.StringIO("2\n1\n")  # the second card (pick_place tray), then like
    shown = io.StringIO()
    result, world, _ = run({"heater": "slip"}, participant=InteractiveParticipant(answers, shown))
    text = shown.getvalue()
    assert "Deviation at step 'heater': grasp_missed" in text
    assert "1. [ retry ]  Execute" in text and "2. [ pick_place tray ]  Execute" in text
    assert "Did you like it?" in text
    (entry,) = result.episodes[0].record["deviations"]
    assert entry["action"] == "pick_place tray" and entry["liked"]
    assert world.on_place("tray", "place_tray") and world.on_place("heater", "place_heater")


@pytest.mark.parametrize("kind, reason", [("taken", "object_missing"), ("out_of_reach", "unreachable")])
def test_random_deviations_are_seeded_and_come_from_the_skills(kind, reason):
    world = MujocoWorld("box_assembly", physics="kinematic")
    tree = load_tree("box_assembly")
    blackboard = {"deviation_chance": 1.0, "deviation_kinds": [kind]}
    results = [
        Runner(tree, world=world, provide={PARTICIPANT: exact("casey")}, blackboard=blackboard).run(1, 4)
        for _ in range(2)
    ]
    first, again = (r.episodes[0].record for r in results)
    # each step's deviation comes as the step begins; casey gives up at the first, so only it came
    assert first["injected"] == again["injected"] == [{"heater": kind}]
    assert first["deviations"][0]["deviation"] == reason and first["deviations"][0]["action"] == "giveup"


@pytest.mark.parametrize(
    "blackboard, message",
    [
        ({"deviation_plan": {"heater": "explode"}}, "unknown deviation kind 'explode'"),
        ({"deviation_plan": {"heatr": "slip"}}, "'plan' names ['heatr'], not parts of the scene"),
        ({"deviation_chance": 1.5}, "'chance' must be between 0 and 1, got 1.5"),
    ],
)
def test_bad_deviation_settings_are_clear_errors(blackboard, message):
    world = MujocoWorld("box_assembly", physics="kinematic")
    runner = Runner(
        load_tree("box_assembly"),
        world=world,
        provide={PARTICIPANT: open_participant("alex")},
        blackboard=blackboard,
    )
    episode = runner.run(1, 0).episodes[0]
    assert episode.stop_reason == "error" and message in episode.error


def _variant(tmp_path, old: str, new: str):
    text = (TREES / "box_assembly.yaml").read_text()
    assert old in text
    path = tmp_path / "box.yaml"
    path.write_text(text.replace(old, new))
    return path


def test_a_leave_on_place_the_scene_lacks_is_a_located_validation_error(tmp_path, capsys):
    path = _variant(tmp_path, "leave_on: [place_tray]", "leave_on: [place_tary]")
    code, _, err = hrc(capsys, "validate", str(path))
    assert code == 2 and f"{path}:67:22: error: no place 'place_tary' in scene 'box_assembly'" in err
    assert "place_tray" in err  # the did-you-mean


def test_a_leave_on_place_known_only_at_run_time_is_checked_too(tmp_path):
    path = _variant(
        tmp_path,
        "  deviation_plan: {}",
        "  deviation_plan: {}\n  spare: [place_tray]",
    )
    path.write_text(path.read_text().replace("leave_on: [place_tray]", 'leave_on: "{spare}"'))
    runner = Runner(
        load_tree(path),
        world=MujocoWorld("box_assembly", physics="kinematic"),
        provide={PARTICIPANT: exact("alex")},
        blackboard={"spare": ["nowhere"]},
    )
    episode = runner.run(1, 0).episodes[0]
    assert episode.stop_reason == "error" and "'leave_on' names ['nowhere'], not places" in episode.error
