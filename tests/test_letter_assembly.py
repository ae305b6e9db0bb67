"""trees/letter_assembly.yaml (TLPC, paper 001): the person teaches by laying out orderings that
the robot reads from the scene, the robot fetches the part it predicts, and the person accepts it
into their workspace or puts it back on its spot - checked physically."""

from __future__ import annotations

import io
import json

import mujoco
import numpy as np
import pytest

from hrc.errors import TreeError
from hrc.orchestrator import Runner
from hrc.orchestrator.experiments import drive, policy_variant
from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.treefile import load_tree, load_tree_text
from hrc.scenes.world import MujocoWorld
from hrc.skills.letter_nodes import Row, letter_of, row_parts

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

POLICY = "next_part"


def _run(tree, teacher, physics="kinematic", seed=1, state=None, period_s=0.1):
    """One episode; returns its result, the event log and where every part ended."""
    world = MujocoWorld("lettered_blocks", physics=physics, control_period_s=period_s)
    log = io.StringIO()
    runner = Runner(tree, world=world, provide={PARTICIPANT: teacher}, time_limit_s=1200.0, log=log)
    out = {}

    def hook():
        if state is not None:
            run_policies(runner)[POLICY].policy.load(state)

    def go_on(result):
        out["result"] = result
        out["pos"] = {p: world.part_pos(p).copy() for p in world.parts}
        out["start"] = {p: world.start_pos(p).copy() for p in world.parts}
        out["row"] = row_parts(world, Row(world.site_pos("place_primary")))
        out["held"] = [p for p in world.parts if world.in_gripper(p) or world.in_person_hand(p)]
        out["policy"] = run_policies(runner)[POLICY].policy
        return False

    drive(runner, seed, go_on, start=hook)
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    return out, events


def test_letters_of_the_parts():
    assert [letter_of(p) for p in ("block_R", "block_O1", "block_O2", "tray")] == ["R", "O", "O", None]


def test_the_row_is_read_left_to_right_from_where_the_parts_lie():
    world = MujocoWorld("lettered_blocks", physics="kinematic")
    row = Row(world.site_pos("place_primary"))
    scene, data = world.scene, world.data
    # laid down out of order (slot 2 first), the row still reads by position: T, O, B
    for part, slot in (("block_B", 2), ("block_T", 0), ("block_O2", 1)):
        adr = scene.part_qpos[part]
        data.qpos[adr : adr + 3] = row.slot(slot) + np.array([0.0, 0.0, world.rest_height(part)])
    mujoco.mj_forward(scene.model, data)
    assert [letter_of(p) for p in row_parts(world, row)] == ["T", "O", "B"]
    world.close()


def test_teaching_reads_the_demonstrations_from_the_scene_and_the_robot_then_helps():
    tree = load_tree("letter_assembly")
    teacher = open_participant("tlpc_01")
    out, events = _run(tree, teacher)
    result = out["result"]
    assert result.status == "SUCCESS"
    shown = [e["sequence"] for e in events if e["event"] == "demonstration"]
    assert shown == ["ROBOT", "ROMOT", "BOAT"]  # observed from the row, as the person laid it out
    assert [" ".join(d) for d in out["policy"].demos] == ["R O B O T", "R O M O T", "B O A T"]
    pretrain = [e for e in events if e["event"] == "pretrain"]
    assert len(pretrain) == 1 and pretrain[0]["steps"] == 1000
    assert pretrain[0]["loss_last"] < pretrain[0]["loss_first"]
    # the word they built lies in their row, every other part back on its own spot
    word = result.record["completed"][0]["sequence"]
    assert word in ("ROBOT", "ROMOT", "BOAT")
    assert "".join(letter_of(p) or "" for p in out["row"]) == word
    for part, pos in out["pos"].items():
        if part not in out["row"]:
            assert np.linalg.norm(pos - out["start"][part]) < 0.01, part
    assert out["held"] == []


def test_a_taught_robot_is_not_taught_again(tmp_path):
    tree = load_tree("letter_assembly")
    teacher = open_participant("tlpc_01")
    state = {"demos": ["R O B O T"]}
    out, events = _run(policy_variant(tree, POLICY, "state_machine"), teacher, state=state)
    assert not [e for e in events if e["event"] in ("demonstration", "pretrain")]
    assert out["result"].status == "SUCCESS"


def test_a_rejected_part_goes_back_to_its_spot_and_an_accepted_one_into_the_row_with_physics():
    """Dynamic physics: ROMOT, the person lays down R and O; the state machine fetches B first
    (ROBOT was shown first): rejected, back on its spot; then M: accepted, in the third slot."""
    tree = policy_variant(load_tree("letter_assembly"), POLICY, "state_machine")
    teacher = open_participant("tlpc_01")
    teacher.script = [("ROMOT", 2)]
    state = {"demos": ["R O B O T", "R O M O T"]}
    out, events = _run(tree, teacher, physics="dynamic", state=state, period_s=0.02)
    verdicts = out["result"].record["verdicts"]
    assert [(v["sequence"], v["letter"], v["accepted"]) for v in verdicts] == [
        ("RO", "B", False), ("RO", "M", True), ("ROM", "O", True), ("ROMO", "T", True),
    ]  # fmt: skip
    handed = [e["part"] for e in events if e["event"] == "skill" and e["type"] == "handover"]
    assert handed[:2] == ["block_B", "block_M"]  # both were handed over into the person's hand
    assert all(e["outcome"] == "SUCCESS" for e in events if e["event"] == "skill")
    # B rests on its spot in the secondary workspace again
    assert np.linalg.norm(out["pos"]["block_B"] - out["start"]["block_B"]) < 0.01
    # the row reads ROMOT, M in the third slot, every part resting on the table
    row = Row(np.array([0.74, 0.0, 0.0]))
    assert "".join(letter_of(p) or "" for p in out["row"]) == "ROMOT"
    m = out["pos"][out["row"][2]]
    assert out["row"][2] == "block_M"
    assert np.linalg.norm(m[:2] - row.slot(2)[:2]) < 0.01
    for part in out["row"]:
        assert abs(out["pos"][part][2] - 0.0225) < 0.003, part
    assert out["held"] == []


def test_demonstrate_needs_a_policy_that_learns_from_demonstrations():
    text = """
version: 1
name: t
scene: lettered_blocks
policies:
  p: {kind: uniform}
root:
  sequence:
    - demonstrate: {policy: p, sequence: [R, O]}
    - choose: {policy: p, children: [{always_success: {name: R}}, {always_success: {name: O}}]}
"""
    with pytest.raises(TreeError) as err:
        load_tree_text(text, "t.yaml")
    assert "does not learn from demonstrations" in str(err.value)
    assert "t.yaml:9:" in str(err.value)


def test_demonstrate_needs_a_choose_of_the_same_policy():
    text = """
version: 1
name: t
scene: lettered_blocks
policies:
  p: {kind: state_machine}
root:
  sequence:
    - demonstrate: {policy: p, sequence: [R, O]}
"""
    with pytest.raises(TreeError) as err:
        load_tree_text(text, "t.yaml")
    assert "no 'choose' node asks policy 'p'" in str(err.value)
