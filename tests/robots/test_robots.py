"""Every shipped robot, built from its example-robot-data URDF: its models agree, its spec agrees
with its data sheet figures in the model, a braking stop keeps its jerk limits, and in its own
scene it picks and hands over (or points) in dynamic physics.

Headless and deterministic (seeded configurations); physics only, no rendering.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from hrc.orchestrator import load_tree_text, run
from hrc.scenes.robot import load_robot_spec, shipped_robots
from hrc.scenes.world import MujocoWorld
from hrc.skills.motion import ArmModel, DynamicsChecker, plan_brake, planner_for

#: The papers' robots, each with the scene it runs by default.
ROBOTS = {"panda": "workcell_demo", "ur10": "box_assembly", "xarm7": "jenga", "icub": "coloured_balls"}


def test_the_shipped_robots_are_the_papers():
    assert set(ROBOTS) <= set(shipped_robots())
    for name in ROBOTS:
        spec = load_robot_spec(name)
        assert spec.urdf_path is not None and spec.urdf_path.is_file(), name
        assert "example-robot-data" in str(spec.urdf_path), name
        assert spec.mjcf_path.is_file(), name


@pytest.mark.parametrize("name", ROBOTS)
def test_pinocchio_and_mujoco_put_the_tool_at_the_same_place(name):
    """pinocchio reads the URDF (plus what the additions attach); MuJoCo, the built MJCF: their
    tool frames agree at 30 random configurations, and with the planner's arm-only model."""
    spec = load_robot_spec(name)
    checker, arm = DynamicsChecker(spec), ArmModel(spec)
    full = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    data = mujoco.MjData(full)
    for joint, value in spec.rest:
        data.qpos[full.joint(joint).qposadr[0]] = value
    for joint in spec.gripper_joints:
        data.qpos[full.joint(joint).qposadr[0]] = spec.gripper_open
    adr = [full.joint(j).qposadr[0] for j in spec.arm_joints]
    site = full.site(spec.tool_site).id
    rng = np.random.default_rng(7)
    worst = 0.0
    for _ in range(30):
        q = rng.uniform(arm.lower, arm.upper)
        data.qpos[adr] = q
        mujoco.mj_kinematics(full, data)
        pos, rot = checker.tool_pose(q)
        arm_pos, arm_rot = arm.fk(q)
        worst = max(
            worst,
            np.abs(pos - data.site_xpos[site]).max(),
            np.abs(rot - data.site_xmat[site].reshape(3, 3)).max(),
            np.abs(arm_pos - pos).max(),
            np.abs(arm_rot - rot).max(),
        )
    assert worst < 1e-9, f"{name}: pinocchio and MuJoCo differ by {worst:.2e}"


@pytest.mark.parametrize("name", ROBOTS)
def test_pinocchio_gravity_torques_are_mujocos(name):
    """At rest the torques are gravity's. MuJoCo gives every moving link at least 1 g (the iCub's
    massless wrist links), pinocchio keeps the URDF's 0 g: the torques may differ by g x 1 g x
    the lever arm, under 1 mNm a link; elsewhere they agree to 1e-9 Nm."""
    spec = load_robot_spec(name)
    checker, arm = DynamicsChecker(spec), ArmModel(spec)
    full = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    full.body_gravcomp[:] = 0.0  # the torques the motors carry
    data = mujoco.MjData(full)
    dof = [full.joint(j).dofadr[0] for j in spec.arm_joints]
    adr = [full.joint(j).qposadr[0] for j in spec.arm_joints]
    light = int(np.sum(full.body_mass <= 1.0001e-3))  # links MuJoCo gave its 1 g
    tolerance = 1e-9 + 1e-3 * 9.81 * 1.0 * light
    rng = np.random.default_rng(11)
    for q in (spec.home, *rng.uniform(arm.lower, arm.upper, size=(3, spec.dof))):
        data.qpos[:] = 0.0
        for joint, value in spec.rest:
            data.qpos[full.joint(joint).qposadr[0]] = value
        for joint in spec.gripper_joints:
            data.qpos[full.joint(joint).qposadr[0]] = spec.gripper_open
        data.qpos[adr] = q
        mujoco.mj_forward(full, data)
        tau = checker.torques(q[None], np.zeros((1, spec.dof)), np.zeros((1, spec.dof)))[0]
        np.testing.assert_allclose(tau, data.qfrc_bias[dof], atol=tolerance, err_msg=name)


@pytest.mark.parametrize("name", ROBOTS)
def test_the_models_actuators_hold_the_data_sheets_torques_and_the_home_is_inside_the_ranges(name):
    spec = load_robot_spec(name)
    full = mujoco.MjModel.from_xml_path(str(spec.mjcf_path))
    arm = ArmModel(spec)
    for joint, actuator, torque in zip(spec.arm_joints, spec.arm_actuators, spec.limits.torque, strict=True):
        a = full.actuator(actuator)
        assert a.trnid[0] == full.joint(joint).id, (name, actuator)
        np.testing.assert_allclose(a.forcerange, [-torque, torque], err_msg=f"{name} {actuator}")
        assert a.gainprm[0] > 0 and -a.biasprm[2] > 0, (name, actuator)  # a PD position actuator
    assert np.all(spec.home >= arm.lower) and np.all(spec.home <= arm.upper), name
    key = full.key("home")
    np.testing.assert_allclose(key.qpos[[full.joint(j).qposadr[0] for j in spec.arm_joints]], spec.home)
    # at home the tool is above the table, in front of the robot
    pos, _ = arm.fk(spec.home)
    assert pos[2] > 0.1 and pos[0] > 0.05, (name, pos)


@pytest.mark.parametrize("name", ROBOTS)
def test_a_braking_stop_keeps_the_jerk_and_acceleration_limits(name):
    """From a motion at full speed, stopped half-way: the stop's sampled jerk and acceleration
    stay within the spec's limits, and the arm comes to rest inside its joint ranges."""
    spec = load_robot_spec(name)
    planner = planner_for(spec)
    arm = planner.arm
    rng = np.random.default_rng(5)
    goal = np.clip(spec.home + rng.uniform(-0.6, 0.6, spec.dof), arm.lower + 0.3, arm.upper - 0.3)
    motion = planner.to_joints(spec.home, goal, 1.0).trajectory
    t = 0.5 * motion.duration
    q, qd, qdd = motion.sample(t)
    assert np.linalg.norm(qd) > 0.1  # moving when stopped
    stop = plan_brake(q, qd, qdd, spec.limits)
    dt = 0.002
    times = np.arange(0.0, stop.duration + dt, dt)
    _, vel, acc = stop.sample_many(times)
    jerk = np.diff(acc, axis=0) / dt
    assert np.all(np.abs(acc) <= spec.limits.acceleration * (1 + 1e-6) + 1e-9), name
    assert np.all(np.abs(jerk) <= spec.limits.jerk * (1 + 1e-3) + 1e-6), name
    np.testing.assert_allclose(vel[-1], 0.0, atol=1e-6)
    q_end, _, _ = stop.sample(stop.duration)
    assert np.all(q_end >= arm.lower) and np.all(q_end <= arm.upper), name


def _run(world: MujocoWorld, scene: str, steps: str):
    tree = load_tree_text(f"version: 1\nscene: {scene}\nroot:\n  sequence:\n{steps}")
    result = run(tree, world=world)
    episode = result.episodes[0]
    assert result.ok, (episode.outcomes, episode.error)
    assert world.min_limit_margin >= 0.0  # no joint ever left its range
    return episode


@pytest.mark.parametrize(("name", "part"), [("panda", "block_red"), ("ur10", "tray"), ("xarm7", "jenga_12")])
def test_each_gripper_robot_picks_and_hands_a_part_over_in_its_own_scene_with_physics(name, part):
    scene = ROBOTS[name]
    world = MujocoWorld(scene, physics="dynamic")
    assert world.robot.name == name
    start = world.part_pos(part)
    episode = _run(world, scene, f"    - pick: {{part: {part}}}\n    - handover: {{part: {part}}}\n")
    pick = next(s for s in episode.record["skills"] if s["type"] == "pick")
    assert pick["lift_m"] >= 0.1
    assert world.in_person_hand(part) and not world.in_gripper(part)  # in the person's hand now
    assert np.linalg.norm(world.part_pos(part) - world.person_hand_pos()) < 0.1  # carried with it
    assert np.linalg.norm(world.part_pos(part)[:2] - start[:2]) > 0.2  # not left where it lay


def test_the_icub_points_with_its_torso_and_arm_and_gazes_in_its_scene():
    world = MujocoWorld("coloured_balls", physics="dynamic")
    episode = _run(
        world,
        "coloured_balls",
        "    - gaze: {target: ball_red}\n"
        "    - point: {target: ball_red, distance: 0.15, elevation_deg: 20}\n    - go_home: {}\n",
    )
    point = next(s for s in episode.record["skills"] if s["type"] == "point")
    assert point["ray_miss_m"] <= 0.015
