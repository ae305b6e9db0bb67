"""What the person does with what they are handed: in the birdhouse scene they build the birdhouse
board by board where it goes (scenes/person_build.py), a board asked for before what it rests on
waits by their side; elsewhere a part they put down goes on the table by their side; the Jenga
blocks they stack stand on the tower. Checked in contact physics: where the parts come to rest."""

from __future__ import annotations

import io
import json

import mujoco
import numpy as np
import pytest

from hrc.orchestrator import load_tree, run
from hrc.scenes.lookups import pose_matrix
from hrc.scenes.world import MujocoWorld
from hrc.skills.tower import TowerLayout, in_slot, part_yaw, yaw_error

BOARDS = [
    *("base", "front_panel", "back_panel", "left_panel", "right_panel"),
    *("roof_left", "roof_right", "perch"),
]


def hand_over(world: MujocoWorld, part: str) -> None:
    """The part lies on the person's palm where the hand is, welded to it, as after a handover,
    and the person does with it what they do with a part they take."""
    m, d = world.model, world.data
    mocap = world.scene.person_mocap
    T_hand = pose_matrix(d.mocap_pos[mocap], world.hand.mocap_matrix())
    pos = d.mocap_pos[mocap] + np.array([0.0, 0.0, 0.015 + world.rest_height(part)])
    adr, dof = world.scene.part_qpos[part], world.scene.part_dofs[part]
    d.qpos[adr : adr + 3] = pos
    d.qvel[dof : dof + 6] = 0.0
    mujoco.mj_forward(m, d)
    world.hand.grasp(part, T_hand)
    if not world.tasks.keep("take", part, []):  # they hold it at rest, as after a handover
        world.person.holding, world.person.rest_since = part, world.time_s


def settle(world: MujocoWorld, limit_s: float = 30.0) -> None:
    """Advance until the person's hand is done (and a little more, for what it put down to settle)."""
    for _ in range(int(limit_s / world.control_period_s)):
        if not world.person_busy():
            break
        world.advance()
    for _ in range(25):
        world.advance()
    assert not world.person_busy()


def rests_in_its_slot(world: MujocoWorld, part: str) -> tuple[bool, str]:
    """The part lies where the birdhouse has it: within 5 mm, turned as it goes (3°), level,
    still, nobody holding it."""
    pos, yaw = world.tasks.plan.slot(part)
    at = world.part_pos(part)
    z_axis = world.lookups.part_matrix(part)[:3, 2]
    dof = world.scene.part_dofs[part]
    speed = float(np.linalg.norm(world.data.qvel[dof : dof + 3]))
    facts = {
        "off_mm": round(float(np.linalg.norm(at - pos)) * 1000, 1),
        "level": round(abs(float(z_axis[2])), 4),
        "speed": round(speed, 4),
        "turned_deg": round(float(np.degrees(yaw_error(part_yaw(world, part), yaw))), 1),
        "held": world.in_person_hand(part) or world.in_gripper(part),
    }
    ok = facts["off_mm"] <= 5.0 and facts["turned_deg"] <= 3.0 and facts["level"] >= 0.998
    ok = ok and speed <= 0.01 and not facts["held"]
    return ok, f"{part}: {facts}"


def test_the_birdhouse_plan_says_what_rests_on_what():
    plan = MujocoWorld("birdhouse", physics="kinematic").tasks.plan
    assert sorted(plan.slots) == sorted(BOARDS)
    assert plan.supports == {
        "base": [],
        "front_panel": ["base"],
        "back_panel": ["base"],
        "left_panel": ["front_panel", "back_panel"],
        "right_panel": ["front_panel", "back_panel"],
        "roof_left": ["left_panel"],
        "roof_right": ["right_panel"],
        "perch": [],
    }


@pytest.fixture(scope="module")
def built():
    """The birdhouse tree in contact physics (seed 0), and the person's events."""
    world, log = MujocoWorld("birdhouse", physics="dynamic"), io.StringIO()
    result = run(load_tree("birdhouse_handover"), world=world, episodes=1, seed=0, log=log)
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    return result, world, [e for e in events if e.get("event") == "person"]


def test_the_birdhouse_is_built_up_board_by_board_where_the_person_builds_it(built):
    result, world, events = built
    assert result.ok
    taken = [e["part"] for e in events if e["action"] == "take"]
    assert sorted(taken) == sorted(BOARDS)
    # each board goes to its slot as soon as the person has it, in the order they were handed
    assert [e["part"] for e in events if e["action"] == "build"] == taken
    # at the episode's end every board handed over rests in its slot, but the last, in the hand
    in_hand = [p for p in BOARDS if world.in_person_hand(p)]
    assert in_hand in ([], [taken[-1]])
    for part in taken:
        if part not in in_hand:
            ok, facts = rests_in_its_slot(world, part)
            assert ok, facts
    settle(world)
    for part in BOARDS:  # and once the person has set down the last one, the whole birdhouse
        ok, facts = rests_in_its_slot(world, part)
        assert ok, facts
        assert world.lookups.part_box(part)[0][2] >= -0.001  # on the table, not through it


def test_a_board_handed_over_before_what_it_rests_on_waits_by_the_person_then_goes_on():
    world = MujocoWorld("birdhouse", physics="kinematic")
    hand_over(world, "left_panel")  # it rests on the front and back panels, not there yet
    settle(world)
    assert world.tasks.waiting == ["left_panel"]
    side = world.part_pos("left_panel")
    assert side[0] > 0.9 and side[1] > 0.25  # on the table by the person's right
    for part in ["base", "front_panel", "back_panel"]:
        hand_over(world, part)
        settle(world)
    # with the back panel built, the person moved the left panel from their side onto it
    assert world.tasks.waiting == []
    for part in ["base", "front_panel", "back_panel", "left_panel"]:
        assert world.tasks.plan.in_slot(part), part


@pytest.mark.parametrize("physics", ["dynamic", "kinematic"])
def test_a_part_put_down_goes_on_the_table_by_the_persons_side(physics):
    world = MujocoWorld("workcell_demo", physics=physics)
    hand_over(world, "block_red")  # no build plan here: they hold it at rest ...
    assert world.in_person_hand("block_red") and not world.person_busy()
    for _ in range(100):  # ... for their hold time, then set it down
        world.advance()
        if world.person_busy():
            break
    settle(world)
    at = world.part_pos("block_red")
    assert not world.in_person_hand("block_red")
    assert at[0] > 1.0 and at[1] > 0.3  # by their right, on the table
    assert at[2] == pytest.approx(world.rest_height("block_red"), abs=0.003)
    assert abs(world.lookups.part_matrix("block_red")[2, 2]) > 0.998  # lying flat


def test_the_blocks_the_person_stacks_stand_on_the_tower():
    world = MujocoWorld("jenga", physics="dynamic")
    tower = TowerLayout(world.site_pos("place_tower"))
    for slot, block in enumerate(["jenga_1", "jenga_2", "jenga_3", "jenga_4"]):
        world.person_put(block, *tower.slot(slot))
        settle(world)
        assert in_slot(world, tower, block, slot, 0.003, np.radians(2.0)), block
    hand_over(world, "jenga_5")  # one they were handed goes up from their hand
    world.person_put("jenga_5", *tower.slot(4))
    settle(world)
    for slot, block in enumerate(["jenga_1", "jenga_2", "jenga_3", "jenga_4", "jenga_5"]):
        assert in_slot(world, tower, block, slot, 0.003, np.radians(2.0)), block
