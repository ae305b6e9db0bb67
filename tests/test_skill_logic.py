"""Skill logic on a scripted world without physics (tests/fake_world.py): the failure reasons,
halting and braking, retries, the protocol check. The physical checks are in test_skills.py."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import tree_text
from fake_world import FakeWorld

from hrc.errors import UsageError
from hrc.orchestrator import MemoryWorld, load_tree_text, run
from hrc.skills.world import RobotWorld


def run_on(world, body: str):
    return run(load_tree_text(tree_text(body)), world=world)


def skills_of(result, type_name: str | None = None) -> list[dict]:
    entries = result.episodes[0].record.get("skills", [])
    return [s for s in entries if type_name is None or s["type"] == type_name]


def reasons(result, type_name: str) -> dict[str, int]:
    return result.episodes[0].outcomes[type_name]["reasons"]


def test_the_fake_world_is_a_robot_world():
    assert isinstance(FakeWorld(), RobotWorld)
    assert not isinstance(MemoryWorld(), RobotWorld)


def test_a_skill_in_a_world_without_a_robot_is_refused_at_setup():
    result = run_on(MemoryWorld(), "pick: {part: block}")
    error = result.episodes[0].error
    assert error.startswith(UsageError.__name__)
    assert "/pick: the skill 'pick' needs a robot world (RobotWorld)" in error


def test_pick_then_place_on_the_fake_world():
    world = FakeWorld()
    result = run_on(world, "sequence:\n  - pick: {part: block}\n  - place: {part: block, place: place_a}")
    assert result.ok, result.episodes[0].outcomes
    assert not world.in_gripper("block")
    assert np.allclose(world.part_pos("block")[:2], world.site_pos("place_a")[:2], atol=0.01)
    pick, place = skills_of(result)
    assert pick["outcome"] == place["outcome"] == "SUCCESS" and pick["plans"] == 3


@pytest.mark.parametrize(
    ("script", "reason"),
    [
        ({"slips": {"block"}}, "grasp_missed"),
        ({"taken": {"block"}}, "object_missing"),
        ({"collide_at_s": 0.3}, "collision"),
    ],
)
def test_pick_fails_with_the_reason_of_what_went_wrong(script, reason):
    world = FakeWorld()
    for key, value in script.items():
        setattr(world, key, value)
    result = run_on(world, "pick: {part: block}")
    assert reasons(result, "pick") == {reason: 1}
    assert skills_of(result, "pick")[0]["reason"] == reason


def test_the_reports_skill_entry_carries_the_failure_message():
    world = FakeWorld()
    world.taken.add("block")
    result = run_on(world, "sequence:\n  - move_to: {target: place_a}\n  - pick: {part: block}")
    move, pick = skills_of(result)
    assert move["outcome"] == "SUCCESS" and move["message"] is None
    assert pick["reason"] == "object_missing"
    assert pick["message"] == "'block' is not in the workspace any more (someone took it away)"


def test_pick_fails_unreachable_for_a_part_out_of_reach():
    result = run_on(FakeWorld(parts={"block": (2.5, 0.0, 0.02)}), "pick: {part: block}")
    assert reasons(result, "pick") == {"unreachable": 1}


def test_pick_fails_gripper_full_and_object_missing():
    world = FakeWorld(parts={"block": (0.45, -0.12, 0.02), "other": (0.45, 0.12, 0.02)})
    result = run_on(world, "sequence:\n  - pick: {part: block}\n  - pick: {part: other}")
    assert reasons(result, "pick") == {"gripper_full": 1}
    result = run_on(FakeWorld(), "pick: {part: nothing}")
    assert reasons(result, "pick") == {"object_missing": 1}


def test_a_collision_brakes_the_arm():
    world = FakeWorld()
    world.collide_at_s = 0.3
    result = run_on(world, "move_to: {target: place_a}")
    assert reasons(result, "move_to") == {"collision": 1}
    assert [entry.startswith("follow") for entry in world.log] == [True, True, True]  # hold, plan, brake
    brake = world.trajectory
    assert np.linalg.norm(brake.sample(0.0)[1]) > 0.01  # from the moving state
    assert np.allclose(brake.sample(brake.duration)[1], 0.0, atol=1e-6)  # to rest


def test_a_halted_skill_brakes_and_reports_halted():
    world = FakeWorld()
    result = run_on(world, "timeout:\n  seconds: 0.5\n  child: {move_to: {target: place_a, speed: 1.0}}")
    (move,) = skills_of(result, "move_to")
    assert move["outcome"] == "HALTED" and move["braked_at_s"] == pytest.approx(0.5, abs=0.021)
    assert move["reason"] is None
    limits = world.robot.limits
    brake = world.trajectory
    samples = [brake.sample(t) for t in np.arange(0.0, brake.duration + 1e-3, 1e-3)]
    assert np.all(np.abs([s[2] for s in samples]) <= limits.acceleration * 1.001)
    assert np.allclose(samples[-1][1], 0.0, atol=1e-6)


def test_retry_picks_again_after_a_slipping_grasp():
    world = FakeWorld()
    world.slips.add("block")  # only the first grasp slips
    result = run_on(world, "retry:\n  attempts: 2\n  child: {pick: {part: block}}")
    assert result.ok
    first, second = skills_of(result, "pick")
    assert (first["outcome"], first["reason"]) == ("FAILURE", "grasp_missed")
    assert second["outcome"] == "SUCCESS" and world.in_gripper("block")


def test_handover_gives_the_part_to_the_person():
    world = FakeWorld()
    result = run_on(world, "sequence:\n  - pick: {part: block}\n  - handover: {part: block}")
    assert result.ok, result.episodes[0].outcomes
    assert world.in_person_hand("block") and not world.in_gripper("block")
    (handover,) = skills_of(result, "handover")
    assert handover["right_part"] is True and handover["waited_s"] > 0.3


def test_handover_fails_rejected_timeout_and_object_missing():
    world = FakeWorld()
    body = "sequence:\n  - pick: {part: block}\n  - handover: {part: block, requested: other, max_wait_s: 5}"
    result = run_on(world, body)
    assert reasons(result, "handover") == {"rejected": 1}
    assert world.in_gripper("block") and "person relaxed" not in world.log  # a refusal: they still wait
    world.person_takes = False
    result = run_on(world, "sequence:\n  - pick: {part: block}\n  - handover: {part: block, max_wait_s: 0.5}")
    assert reasons(result, "handover") == {"timeout": 1}
    assert world.log[-1] == "person relaxed"
    result = run_on(FakeWorld(), "handover: {part: block}")  # nothing held
    assert reasons(result, "handover") == {"object_missing": 1}
    result = run_on(FakeWorld(person=False), "handover: {part: block}")
    assert reasons(result, "handover") == {"object_missing": 1}


def test_gaze_without_a_head_and_beyond_its_range():
    result = run_on(FakeWorld(), "gaze: {target: place_a}")
    assert reasons(result, "gaze") == {"object_missing": 1}
    world = FakeWorld(head_range=((-1.0, 1.0), (-1.5, 1.5)))
    result = run_on(world, "gaze: {target: place_a}")
    assert result.ok and skills_of(result, "gaze")[0]["gaze_error_deg"] < 2.0
    narrow = FakeWorld(head_range=((-0.1, 0.1), (-1.5, 1.5)))  # place_a is at -20 degrees of pan
    result = run_on(narrow, "gaze: {target: place_a, max_time_s: 0.2}")
    assert reasons(result, "gaze") == {"unreachable": 1}


def test_move_to_fails_unreachable_and_object_missing():
    result = run_on(FakeWorld(), "move_to: {joints: [0.0, 1.0]}")
    assert reasons(result, "move_to") == {"unreachable": 1}
    result = run_on(FakeWorld(), "move_to: {target: nowhere}")
    assert reasons(result, "move_to") == {"object_missing": 1}
