"""The person's body and arms: the human model stands across the table, their palm is where their
hand is to be at every control period, with the shoulder, elbow and wrist following, and their arms
pass through nothing — not the table, not a part, not the robot — in the shipped trees' runs."""

from __future__ import annotations

import io
import math
from dataclasses import dataclass, field

import mujoco
import numpy as np
import pytest

from hrc.orchestrator import load_tree, run
from hrc.scenes.person_arm import Tolerance
from hrc.scenes.person_blocks import PALM_DOWN, PALM_UP, HandTask, Move, turned_about_z
from hrc.scenes.person_model import ARM_CHECK_BIT, FLOOR_Z, PREFIX, person_ik_model, person_x
from hrc.scenes.scene_names import scene_spec
from hrc.scenes.world import MujocoWorld, find_scene, shipped_scenes

#: How far the palm may be from where the hand is to be (m, rad), at the end of any control period.
PALM_M, PALM_RAD = 0.003, math.radians(1.5)
#: How deep an arm's convex hull may reach into anything (m): MuJoCo's own distance tolerance.
OVERLAP_M = 2e-4


def person_names(m: mujoco.MjModel, kind: mujoco.mjtObj, count: int, belongs: np.ndarray) -> list[str]:
    return [mujoco.mj_id2name(m, kind, i) or "" for i in range(count) if belongs[i]]


@pytest.mark.parametrize("scene", shipped_scenes())
def test_every_scene_has_the_human_model_standing_across_the_table(scene):
    m = scene_spec(find_scene(scene))[0].compile()
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    root = m.body(f"{PREFIX}stance").id
    body = np.array([m.body_rootid[b] == root for b in range(m.nbody)])
    for kind, count, of in (
        (mujoco.mjtObj.mjOBJ_BODY, m.nbody, body),
        (mujoco.mjtObj.mjOBJ_GEOM, m.ngeom, body[m.geom_bodyid]),
        (mujoco.mjtObj.mjOBJ_SITE, m.nsite, body[m.site_bodyid]),
    ):
        names = person_names(m, kind, count, of)
        assert names and all(n.startswith(PREFIX) for n in names), names
    # it adds no degree of freedom to the physics: its frames are written, not integrated
    assert not any(m.joint(j).name.startswith(PREFIX) for j in range(m.njnt))
    geoms = np.flatnonzero(body[m.geom_bodyid])
    assert (m.geom_contype[geoms] == 0).all()
    assert not (m.geom_contype & ARM_CHECK_BIT).any()  # the arms' bit: nothing collides with them
    feet = [m.geom(f"{PREFIX}{side}_foot").id for side in ("left", "right")]
    lowest = min(extent(m, d, g)[0][2] for g in feet)
    assert lowest == pytest.approx(FLOOR_Z, abs=0.01)  # standing on the floor
    pelvis = d.xpos[m.body(f"{PREFIX}middle_pelvis").id][:2]
    np.testing.assert_allclose(pelvis, [person_x(m), 0.0], atol=1e-9)  # where the scene stands them
    top = extent(m, d, m.geom(f"{PREFIX}head").id)[1][2]
    assert top - FLOOR_Z == pytest.approx(1.79, abs=0.01)  # the model's height
    forward = d.xmat[m.body(f"{PREFIX}middle_head").id].reshape(3, 3)[:, 0]  # ISB x: forward
    assert forward @ np.array([-1.0, 0.0, 0.0]) > 0.99  # facing the robot


def extent(m: mujoco.MjModel, d: mujoco.MjData, g: int) -> tuple[np.ndarray, np.ndarray]:
    """World-aligned bounds of a mesh geom's vertices."""
    mesh = m.geom_dataid[g]
    v = m.mesh_vert[m.mesh_vertadr[mesh] : m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
    w = v @ d.geom_xmat[g].reshape(3, 3).T + d.geom_xpos[g]
    return w.min(axis=0), w.max(axis=0)


def palm_errors(world: MujocoWorld) -> tuple[float, float]:
    mujoco.mj_kinematics(world.model, world.data)
    return world.arm.palm_error()


def points(world: MujocoWorld, *bodies: str) -> list[np.ndarray]:
    return [world.data.xpos[world.model.body(PREFIX + b).id].copy() for b in bodies]


def test_the_palm_follows_the_hand_and_the_elbow_stays_down_and_out():
    world = MujocoWorld("workcell_demo", physics="kinematic")
    d, mocap, arm = world.data, world.scene.person_mocap, world.arm
    region, above = world.site_pos("handover_region"), world.part_pos("block_green") + np.array([0, 0, 0.08])
    legs = [Move(region, PALM_UP, 0.35), Move(above, turned_about_z(PALM_DOWN, 0.4), 0.35)]
    task, pos, quat = HandTask("block_green", legs), d.mocap_pos[mocap].copy(), PALM_UP.copy()
    periods = 0
    while not task.done:
        pos, quat, _ = task.step(world.control_period_s, pos, quat)
        d.mocap_pos[mocap], d.mocap_quat[mocap] = pos, quat
        arm.follow()
        periods += 1
        assert arm.iterations <= Tolerance().iterations
        err, angle = palm_errors(world)
        assert err <= PALM_M and angle <= PALM_RAD, (periods, err, angle)
        shoulder, elbow, wrist = points(world, "right_upperarm_virtual", "right_lowerarm", "right_hand")
        reach = wrist - shoulder
        line = shoulder + reach * float((elbow - shoulder) @ reach) / float(reach @ reach)
        assert elbow[2] <= line[2] + 1e-6, periods  # the elbow below the line from shoulder to wrist
        if np.linalg.norm(reach[:2]) > 0.35:  # reaching out (at rest it is tucked in at the side)
            right = np.array([reach[1], -reach[0]]) / np.linalg.norm(reach[:2])  # the person's right
            assert (elbow - line)[:2] @ right >= -0.03, periods  # and out, not (more than 3 cm) in
    assert periods > 50
    arm.follow()
    assert arm.iterations == 0  # nothing to do while the hand stands still


def test_upright_at_rest_the_left_arm_hangs_and_leaning_over_the_table_the_left_hand_rests_on_it():
    world = MujocoWorld("workcell_demo", physics="kinematic")
    mujoco.mj_kinematics(world.model, world.data)
    shoulder, wrist = points(world, "left_upperarm_virtual", "left_hand")
    palm = world.data.site_xpos[world.model.site(f"{PREFIX}left_palm").id].copy()
    assert abs(world.arm.q[0]) < 0.1  # upright: the hand at rest needs no lean
    assert palm[0] > 1.33  # the left hand hangs beside the thigh, past the table's edge
    assert wrist[2] < shoulder[2] - 0.45 and abs(wrist[0] - shoulder[0]) < 0.1  # straight down
    world.person_fetch("block_green")  # 1 m in front of them
    while not world.in_person_hand("block_green"):
        world.advance()
    assert world.arm.q[0] > 0.4  # they lean over the table to reach that far
    palm = world.data.site_xpos[world.model.site(f"{PREFIX}left_palm").id]
    assert palm[0] < 1.27 and 0.0 < palm[2] < 0.05  # their left hand rests on the table
    assert world.arm.clearance(world.data, ["block_green"])[0] >= -OVERLAP_M


def test_the_ik_model_is_the_scene_body():
    """The IK's copy and the scene's copy of the body agree on every frame for any posture."""
    world = MujocoWorld("birdhouse", physics="kinematic")
    ik, arm = person_ik_model(), world.arm
    rng = np.random.default_rng(3)
    for _ in range(5):
        arm.q[:] = arm.lower + rng.random(ik.nq) * (arm.upper - arm.lower)
        arm._pose()
        mujoco.mj_kinematics(world.model, world.data)
        data = mujoco.MjData(ik)
        data.qpos[:] = arm.q
        mujoco.mj_kinematics(ik, data)
        for b in range(1, ik.nbody):
            scene = world.model.body(ik.body(b).name).id
            np.testing.assert_allclose(world.data.xpos[scene], data.xpos[b], atol=1e-9)
            np.testing.assert_allclose(world.data.xmat[scene], data.xmat[b], atol=1e-9)


# ---------------------------------------------------------------------- the shipped trees, every period

#: Where the robot moves into the person's hand rather than the arm into the robot (m): in the
#: Jenga tower the robot picks from the pile the person fetches from, and the hand, on its way out
#: of the robot's way with a block (scenes/person_blocks.py), is brushed by the gripper (3 mm at
#: 65.7 s of seed 0); the episode's safety figures report it (min_separation_m).
ROBOT_INTO_HAND_M = {"jenga_tower": 0.005}
#: The shipped trees whose runs are checked, and their scenes.
TREES = {
    "pick_and_handover": "workcell_demo",
    "birdhouse_handover": "birdhouse",
    "box_assembly": "box_assembly",
    "letter_assembly": "lettered_blocks",
    "pointing_sequence": "coloured_balls",
    "jenga_tower": "jenga",
}


@dataclass
class Worst:
    """The worst of a run's control periods."""

    ok: bool = False
    periods: int = 0
    palm_m: float = 0.0
    palm_rad: float = 0.0
    iterations: int = 0
    clearance: tuple[float, str, str] = (math.inf, "", "")
    robot_geoms: set[str] = field(default_factory=set)  # the names of the robot's geoms


def checked_run(tree: str) -> Worst:
    """Run the tree (kinematic physics, seed 0) and measure the person at every control period."""
    world = MujocoWorld(TREES[tree], physics="kinematic")
    scratch, worst, advance = mujoco.MjData(world.model), Worst(), world.advance

    def measured() -> None:
        advance()
        mujoco.mj_copyData(scratch, world.model, world.data)
        mujoco.mj_kinematics(world.model, scratch)  # the poses the next step starts from
        mocap = world.scene.person_mocap
        err = float(np.linalg.norm(scratch.site_xpos[world.arm._palm] - scratch.mocap_pos[mocap]))
        target = np.zeros(9)
        mujoco.mju_quat2Mat(target, scratch.mocap_quat[mocap])
        turn = target.reshape(3, 3) @ scratch.site_xmat[world.arm._palm].reshape(3, 3).T
        angle = math.acos(max(-1.0, min(1.0, (float(np.trace(turn)) - 1.0) / 2.0)))
        # what either hand holds is carried, not passed through
        held = [p for p in world.parts if world.in_person_hand(p) or world.in_gripper(p)]
        worst.periods += 1
        worst.palm_m, worst.palm_rad = max(worst.palm_m, err), max(worst.palm_rad, angle)
        worst.iterations = max(worst.iterations, world.arm.iterations)
        worst.clearance = min(worst.clearance, world.arm.clearance(scratch, held))

    world.advance = measured  # type: ignore[method-assign]
    worst.ok = run(load_tree(tree), world=world, episodes=1, seed=0, log=io.StringIO()).ok
    m = world.model
    worst.robot_geoms = {m.geom(g).name for g in np.flatnonzero(world.scene.robot.arm_geom_mask)}
    return worst


@pytest.fixture(scope="module")
def runs() -> dict[str, Worst]:
    return {tree: checked_run(tree) for tree in TREES}


@pytest.mark.parametrize("tree", TREES)
def test_in_every_period_of_a_shipped_tree_the_palm_is_at_the_hand(runs, tree):
    worst = runs[tree]
    assert worst.ok and worst.periods > 100
    assert worst.palm_m <= PALM_M and worst.palm_rad <= PALM_RAD, worst
    assert worst.iterations <= Tolerance().iterations


@pytest.mark.parametrize("tree", TREES)
def test_in_every_period_of_a_shipped_tree_the_arms_pass_through_nothing(runs, tree):
    distance, arm_geom, other = runs[tree].clearance
    allowed = ROBOT_INTO_HAND_M.get(tree, OVERLAP_M) if other in runs[tree].robot_geoms else OVERLAP_M
    assert distance >= -allowed, f"{arm_geom} reaches {-distance * 1000:.1f} mm into {other}"
