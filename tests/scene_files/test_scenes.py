"""The MuJoCo scenes: they load from anywhere, hold the workcell other code relies on (the robot,
the person, the head and the cameras), and start at rest. Their parts and places are tested in
``test_scene_parts.py``.

Names and conventions are in scenes/SCENES.md. Headless and deterministic: physics only, no rendering.
"""

from __future__ import annotations

import numpy as np
import pytest
from scene_helpers import (
    SCENES,
    SCENES_DIR,
    compile_scene,
    contacts,
    extent,
    home_state,
    load,
    parts_of,
    robot_body_ids,
    robot_of,
    robot_root,
    scene_path,
)

from hrc.scenes.scene_names import scene_spec

mujoco = pytest.importorskip("mujoco")


CAMERAS = ["overview", "top", "head_camera"]


def robot_model(name: str):
    """The scene's robot alone, compiled from its own MJCF file."""
    return mujoco.MjModel.from_xml_path(str(robot_of(name).mjcf_path))


# --------------------------------------------------------------------------------------------- loading


@pytest.mark.parametrize("name", SCENES)
def test_scene_loads_by_absolute_path_from_another_directory(name, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    m = compile_scene(name)
    assert m.nbody > 1
    assert m.opt.timestep == pytest.approx(0.002)
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_ELLIPTIC
    assert m.opt.impratio == pytest.approx(10.0)
    assert m.vis.global_.offwidth >= 640 and m.vis.global_.offheight >= 480


@pytest.mark.parametrize("name", SCENES)
def test_scene_includes_the_robot_and_workcell_files(name):
    text = scene_path(name).read_text()
    assert f'<include file="robots/{robot_of(name).name}.xml"/>' in text
    assert '<include file="common/workcell.xml"/>' in text


def test_every_scene_file_is_tested():
    shipped = sorted(p.stem for p in SCENES_DIR.glob("*.xml"))
    assert shipped == sorted(SCENES)


@pytest.mark.parametrize("name", SCENES)
def test_robot_file_still_loads_in_pinocchio(name):
    from hrc.skills.motion.dynamics import pinocchio_model

    spec = robot_of(name)
    model = pinocchio_model(spec)
    names = list(model.names)
    for j in spec.arm_joints:
        assert j in names
    robot = robot_model(name)
    if not spec.file.read_text().count("drop_links"):  # (a robot with links left out has more in pinocchio)
        assert model.nq <= robot.nq  # nothing of the scenes leaked into the robot's model
    assert model.existFrame(spec.tool_site)


# ---------------------------------------------------------------------------------------- the workcell


@pytest.mark.parametrize("name", SCENES)
def test_scene_has_robot_person_head_and_cameras(name):
    m = load(name)
    spec = robot_of(name)
    for j in spec.arm_joints:
        assert m.joint(j).type[0] == mujoco.mjtJoint.mjJNT_HINGE
    for a in spec.arm_actuators:
        m.actuator(a)
    m.site(spec.tool_site)
    # the robot stands where its spec puts it: the world origin, or (the iCub) its model.base
    base = [0.0, 0.0, 0.1] if spec.name == "icub" else [0.0, 0.0, 0.0]
    assert m.body(robot_root(m)).pos.tolist() == base

    hand = m.body("person_hand")
    assert m.body_mocapid[hand.id] >= 0
    palm = m.geom("person_palm")
    assert palm.contype[0] == 0 and palm.conaffinity[0] == 0
    assert palm.bodyid[0] == hand.id
    assert m.site("person_hand_site").bodyid[0] == hand.id
    for g in ["person_torso", "person_head"]:
        assert m.geom(g).contype[0] == 0 and m.geom(g).conaffinity[0] == 0
    np.testing.assert_allclose(m.site("person_rest").pos, hand.pos)
    m.site("handover_region")

    for j in ("head_pan", "head_tilt"):
        assert m.joint(j).type[0] == mujoco.mjtJoint.mjJNT_HINGE
        m.actuator(j)
    m.site("head_gaze")
    m.camera("head_camera")
    if '<include file="common/head.xml"/>' in scene_path(name).read_text():  # the pan-tilt head on a post
        for j, limit in [("head_pan", 2.6), ("head_tilt", 1.2)]:
            joint = m.joint(j)
            np.testing.assert_allclose(joint.range, [-limit, limit])
            act = m.actuator(j)
            assert act.trnid[0] == joint.id
            assert act.gainprm[0] > 0
            np.testing.assert_allclose(act.ctrlrange, [-limit, limit])
        np.testing.assert_allclose(m.joint("head_pan").axis, [0, 0, 1])
        np.testing.assert_allclose(m.joint("head_tilt").axis, [0, 1, 0])
        assert m.site("head_gaze").bodyid[0] == m.body("head_tilt").id
        head_bodies = {m.body("head_pan").id, m.body("head_tilt").id}
        for g in range(m.ngeom):
            if m.geom_bodyid[g] in head_bodies:
                assert m.geom_contype[g] == 0 and m.geom_conaffinity[g] == 0, m.geom(g).name
    for c in CAMERAS:
        m.camera(c)

    table = m.geom("table")
    assert table.contype[0] == 1 and table.conaffinity[0] == 1
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    _, hi = extent(m, d, [table.id], np.array([0.0, 0.0, 1.0]))
    assert hi == pytest.approx(0.0, abs=1e-12)


def test_workcell_coordinates():
    m = load("workcell_demo")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.site("person_rest").xpos, [1.12, 0.2, 0.22])  # forearm forward, palm up
    np.testing.assert_allclose(d.site("handover_region").xpos, [0.62, 0.0, 0.30])
    assert np.linalg.norm(d.site("handover_region").xpos) < 0.8
    np.testing.assert_allclose(m.geom("person_palm").size, [0.04, 0.05, 0.0125])
    # the gaze axis and the head camera look the same way: +x of head_gaze, the camera's -z
    gaze_axis = d.site("head_gaze").xmat.reshape(3, 3)[:, 0]
    cam_axis = -d.cam("head_camera").xmat.reshape(3, 3)[:, 2]
    np.testing.assert_allclose(gaze_axis, [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(cam_axis, gaze_axis, atol=1e-12)
    np.testing.assert_allclose(d.site("head_gaze").xpos, [-0.15, 0.35, 0.61], atol=1e-12)


def test_a_scene_stands_the_person_nearer_and_the_table_hand_and_arm_model_come_with_them(tmp_path):
    from hrc.errors import SceneError
    from hrc.scenes.person_model import PELVIS_X, person_ik_model, person_x

    usual, jenga = load("workcell_demo"), load("jenga")
    assert person_x(usual) == PELVIS_X and person_x(jenga) == 1.1
    shift = 1.1 - PELVIS_X
    for kind, name in (("body", "person_stance"), ("body", "person_hand"), ("site", "person_rest")):
        a, b = getattr(usual, kind)(name).pos, getattr(jenga, kind)(name).pos
        np.testing.assert_allclose(b - a, [shift, 0.0, 0.0], atol=1e-12)
    d = mujoco.MjData(jenga)
    mujoco.mj_forward(jenga, d)
    lo, hi = extent(jenga, d, [jenga.geom("table").id], np.array([1.0, 0.0, 0.0]))
    assert (lo, hi) == (pytest.approx(-0.3), pytest.approx(1.3 + shift))  # the near edge stays
    assert jenga.geom("table_leg_3").pos[0] == pytest.approx(1.25 + shift)
    ik = person_ik_model(1.1)  # the arms' IK stands where the body does
    np.testing.assert_allclose(ik.body("person_stance").pos, jenga.body("person_stance").pos)
    for bad in ("0.5", "1.1 0.2", "2.0"):
        scene = tmp_path / "bad.xml"
        text = scene_path("jenga").read_text().replace('data="1.1"', f'data="{bad}"')
        scene.write_text(text.replace('file="common/', f'file="{scene_path("jenga").parent}/common/'))
        wanted = r"bad\.xml:\d+: numeric 'hrc_person_x' is .*expected one number"
        with pytest.raises(SceneError, match=wanted):
            scene_spec(scene)


def test_person_hand_can_be_moved():
    m = load("workcell_demo")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.site("person_hand_site").xpos, d.site("person_rest").xpos)
    mocap = m.body_mocapid[m.body("person_hand").id]
    target = d.site("handover_region").xpos - np.array([0.0, 0.0, 0.03])
    d.mocap_pos[mocap] = target
    mujoco.mj_forward(m, d)
    np.testing.assert_allclose(d.site("person_hand_site").xpos, target)
    np.testing.assert_allclose(d.geom("person_palm").xpos, target)


def test_person_takes_a_part_with_its_weld():
    """Activating person_grasp_<part> (relative pose set to the current one) carries the part."""
    m = compile_scene("workcell_demo")  # eq_data is written: a fresh copy
    d = home_state(m)
    part, hand = m.body("block_red").id, m.body("person_hand").id
    mocap = m.body_mocapid[hand]
    # bring the palm under the part (it passes through parts: contype 0), then weld
    d.mocap_pos[mocap] = d.xpos[part] - np.array([0.0, 0.0, 0.03])
    mujoco.mj_forward(m, d)
    eq = m.equality("person_grasp_block_red").id
    assert not d.eq_active[eq]
    rel_pos = d.xmat[hand].reshape(3, 3).T @ (d.xpos[part] - d.xpos[hand])
    hand_inv = np.zeros(4)
    mujoco.mju_negQuat(hand_inv, d.xquat[hand])
    rel_quat = np.zeros(4)
    mujoco.mju_mulQuat(rel_quat, hand_inv, d.xquat[part])
    m.eq_data[eq, 3:6] = rel_pos
    m.eq_data[eq, 6:10] = rel_quat
    d.eq_active[eq] = 1
    start = d.xpos[part].copy()
    lift = np.array([0.05, 0.0, 0.15])
    for i in range(250):  # 0.5 s: the hand rises and moves toward the person
        d.mocap_pos[mocap] = start - np.array([0.0, 0.0, 0.03]) + lift * min(1.0, (i + 1) / 200)
        mujoco.mj_step(m, d)
    assert np.linalg.norm(d.xpos[part] - (start + lift)) < 0.005


def test_head_actuators_turn_the_gaze():
    m = load("workcell_demo")
    d = home_state(m)
    target = d.site("block_red_grasp").xpos.copy()
    eye = d.site("head_gaze").xpos.copy()  # where the pan and tilt axes cross: the angles are exact
    delta = target - eye
    pan = np.arctan2(delta[1], delta[0])
    tilt = np.arctan2(-delta[2], np.hypot(delta[0], delta[1]))  # positive tilt looks down
    d.ctrl[m.actuator("head_pan").id] = pan
    d.ctrl[m.actuator("head_tilt").id] = tilt
    for _ in range(500):
        mujoco.mj_step(m, d)
    assert d.joint("head_pan").qpos[0] == pytest.approx(pan, abs=0.01)
    assert d.joint("head_tilt").qpos[0] == pytest.approx(tilt, abs=0.01)
    gaze = d.site("head_gaze").xmat.reshape(3, 3)[:, 0]
    to_target = target - d.site("head_gaze").xpos
    angle = np.arccos(np.clip(gaze @ to_target / np.linalg.norm(to_target), -1, 1))
    assert angle < 0.015
    np.testing.assert_allclose(d.site("head_gaze").xpos, eye, atol=1e-9)


def test_the_icub_points_at_every_ball_with_physics():
    """Each ball of coloured_balls, pointed at by the shipped tree's settings (the hand 0.15 m from
    it, 20 degrees up), in dynamic physics: the pointing ray passes within 1.5 cm of the ball's
    centre, no joint leaves its range and the arm touches nothing."""
    from hrc.orchestrator import load_tree_text, run
    from hrc.scenes.world import MujocoWorld

    world = MujocoWorld("coloured_balls", physics="dynamic")
    steps = "".join(
        f"    - point: {{target: {b}, distance: 0.15, elevation_deg: 20}}\n    - go_home: {{}}\n"
        for b in world.parts
    )
    result = run(
        load_tree_text(f"version: 1\nscene: coloured_balls\nroot:\n  sequence:\n{steps}"), world=world
    )
    episode = result.episodes[0]
    assert result.ok, (episode.outcomes, episode.error)
    points = [s for s in episode.record["skills"] if s["type"] == "point"]
    assert [p["target"] for p in points] == list(world.parts)
    assert max(p["ray_miss_m"] for p in points) <= 0.015
    assert world.min_limit_margin >= 0.0


def test_the_icubs_neck_and_eyes_bring_its_gaze_onto_every_ball():
    """The iCub's head (coloured_balls): the neck pitches, rolls and yaws, and its eyes tilt; the
    world's aim (Gauss-Newton on the kinematics) gives angles whose gaze falls on each ball, and
    the actuators get the head there within 2 degrees in 3 s, the neck taking the tilt it can and
    the eyes the rest."""
    from hrc.scenes.world import MujocoWorld

    world = MujocoWorld("coloured_balls", physics="dynamic")
    assert world.robot.name == "icub" and world.head.eyes
    for ball in world.parts:
        world.reset(0)
        target = world.part_pos(ball)
        pan, tilt, clipped = world.head_aim(target)
        assert not clipped, ball
        world.set_head(pan, tilt)
        for _ in range(150):  # 3 s
            world.advance()
        origin, axis = world.head.gaze()
        to = (target - origin) / np.linalg.norm(target - origin)
        assert np.degrees(np.arccos(np.clip(axis @ to, -1, 1))) < 2.0, ball
        neck, eyes = world.head.split(tilt)
        assert neck == pytest.approx(world.head.neck_range[1]) and eyes > 0, ball  # the balls lie below


# ------------------------------------------------------------------------------------- physics at rest


@pytest.mark.parametrize("name", SCENES)
def test_scene_key_home_is_the_start_state(name):
    """The robot's key 'home' (its additions), padded by MuJoCo with qpos0: the parts at their start poses."""
    m = load(name)
    d = home_state(m)
    key = m.key("home")
    np.testing.assert_allclose(key.qpos, d.qpos)
    np.testing.assert_allclose(key.ctrl, d.ctrl)


@pytest.mark.parametrize("name", SCENES)
def test_nothing_touches_at_start(name):
    m = load(name)
    d = home_state(m)
    robot = robot_body_ids(m)
    parts = {m.body(p).id for p in parts_of(m)}
    for g1, g2, dist in contacts(m, d):
        b1, b2 = m.geom_bodyid[g1], m.geom_bodyid[g2]
        pair = (m.geom(g1).name, m.geom(g2).name)
        assert dist >= -1e-5, f"initial penetration {pair}: {dist}"
        assert not ({b1, b2} <= parts and b1 != b2), f"parts touch at start: {pair}"
        if b1 in robot or b2 in robot:
            other = b2 if b1 in robot else b1
            assert other in robot, f"robot touches {pair} at home"


@pytest.mark.parametrize("name", SCENES)
def test_parts_stay_at_rest_while_the_robot_holds_home(name):
    m = load(name)
    d = home_state(m)
    parts = parts_of(m)
    start = {p: d.body(p).xpos.copy() for p in parts}
    arm_joints = robot_of(name).arm_joints
    q_home = np.array([d.joint(j).qpos[0] for j in arm_joints])
    for _ in range(round(1.0 / m.opt.timestep)):
        mujoco.mj_step(m, d)
    for p in parts:
        moved = np.linalg.norm(d.body(p).xpos - start[p])
        assert moved < 0.002, f"{p} moved {moved * 1000:.2f} mm"
        assert np.linalg.norm(d.joint(p).qvel) < 0.01, p
    q = np.array([d.joint(j).qpos[0] for j in arm_joints])
    assert np.max(np.abs(q - q_home)) < 0.01
    robot = robot_body_ids(m)
    for g1, g2, _ in contacts(m, d):
        b1, b2 = m.geom_bodyid[g1], m.geom_bodyid[g2]
        if b1 in robot or b2 in robot:
            assert b1 in robot and b2 in robot, f"robot touches {(m.geom(g1).name, m.geom(g2).name)}"
