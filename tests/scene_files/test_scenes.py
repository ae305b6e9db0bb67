"""The MuJoCo scenes: they load from anywhere, hold what other code relies on, and start at rest.

Names and conventions are in scenes/SCENES.md. Headless and deterministic: physics only, no rendering.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hrc.scenes.robot import load_robot_spec
from hrc.scenes.scene_names import robot_slot, scene_spec

mujoco = pytest.importorskip("mujoco")

SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"
SCENES = ["workcell_demo", "birdhouse", "lettered_blocks", "box_assembly", "coloured_balls", "jenga"]
#: The scenes whose parts the robot picks (the iCub points at the coloured balls).
GRASP_SCENES = [name for name in SCENES if name != "coloured_balls"]
CAMERAS = ["overview", "top", "head_camera"]

EXPECTED_PARTS = {
    "workcell_demo": ["block_red", "block_green", "block_blue"],
    "birdhouse": [
        "base",
        "front_panel",
        "back_panel",
        "left_panel",
        "right_panel",
        "roof_left",
        "roof_right",
        "perch",
    ],
    "lettered_blocks": [
        f"block_{c}" for c in ["R", "O1", "B", "O2", "T", "M", "A", "C", "E", "H", "I", "L", "N", "S", "U"]
    ],
    "box_assembly": ["base", "heater", "tray", "ring"],
    "coloured_balls": [f"ball_{c}" for c in ["red", "green", "blue", "yellow", "purple"]],
    "jenga": [f"jenga_{i}" for i in range(1, 13)],
}
EXPECTED_PLACES = {
    "workcell_demo": ["place_a", "place_b"],
    "birdhouse": ["place_assembly", "place_return"],
    "lettered_blocks": ["place_primary", "place_secondary"],
    "box_assembly": [
        "place_box",
        "place_heater",
        "place_tray",
        "place_ring",
        "place_out_of_reach",
        "place_person_side",
    ],
    "coloured_balls": [],
    "jenga": ["place_tower", "place_aside"],
}
FAR_PLACES = {"place_out_of_reach"}  # deliberately out of the robot's reach
# how wide a part may be across its grasp (m): 5 cm, but the Jenga blocks are grasped across their
# 7.5 cm length (the gripper opens to 8 cm) so that the fingers never come between two blocks of a layer
MAX_ACROSS = {"jenga": 0.0755}
GRIPPER_SPEED = 0.1  # m/s of the finger command, as the world ramps it (scenes/fingers.py)


def scene_path(name: str) -> Path:
    return SCENES_DIR / f"{name}.xml"


def robot_of(name: str):
    """The spec of the robot the scene names in its robot slot."""
    slot = robot_slot(scene_path(name))
    assert slot is not None, f"{name} has no robot slot"
    return load_robot_spec(slot[1])


_NAME_OF: dict[int, str] = {}


def compile_scene(name: str):
    """A fresh compiled scene, its robot in its robot slot."""
    m = scene_spec(scene_path(name))[0].compile()
    _NAME_OF[id(m)] = name
    return m


def robot_model(name: str):
    """The scene's robot alone, compiled from its own MJCF file."""
    return mujoco.MjModel.from_xml_path(str(robot_of(name).mjcf_path))


_MODELS: dict[str, object] = {}


def load(name: str):
    """The compiled scene (cached: MjModel is not modified by the tests)."""
    if name not in _MODELS:
        _MODELS[name] = compile_scene(name)
    return _MODELS[name]


def parts_of(m) -> list[str]:
    """The parts: bodies with a free joint, in model order."""
    return [
        m.body(m.jnt_bodyid[j]).name for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
    ]


def site_names(m) -> list[str]:
    return [m.site(i).name for i in range(m.nsite)]


def robot_root(m) -> int:
    """The robot's root body: the one the tool site hangs from."""
    return int(m.body_rootid[m.site_bodyid[m.site("tool").id]])


def robot_body_ids(m) -> set[int]:
    root = robot_root(m)
    return {b for b in range(m.nbody) if m.body_rootid[b] == root}


def part_geoms(m, part: str) -> list[int]:
    """The colliding geoms of a part."""
    b = m.body(part).id
    return [
        g for g in range(m.ngeom) if m.geom_bodyid[g] == b and (m.geom_contype[g] or m.geom_conaffinity[g])
    ]


def extent(m, d, geoms: list[int], axis: np.ndarray) -> tuple[float, float]:
    """The interval the geoms cover along a world direction (from their axis-aligned boxes)."""
    lo, hi = np.inf, -np.inf
    for g in geoms:
        centre_local, half = m.geom_aabb[g][:3], m.geom_aabb[g][3:]
        rot = d.geom_xmat[g].reshape(3, 3)
        centre = float(axis @ (d.geom_xpos[g] + rot @ centre_local))
        radius = float(np.abs(axis @ rot) @ half)
        lo, hi = min(lo, centre - radius), max(hi, centre + radius)
    return lo, hi


def home_state(m):
    """Data at the robot's home pose (from its spec), holding it, the gripper open, with
    everything else at qpos0. Built by hand, not from the scene's key."""
    spec = robot_of(_NAME_OF[id(m)])
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    for j, a, value in zip(spec.arm_joints, spec.arm_actuators, spec.home, strict=True):
        d.qpos[m.joint(j).qposadr[0]] = value
        d.ctrl[m.actuator(a).id] = value
    for j in spec.gripper_joints:
        d.qpos[m.joint(j).qposadr[0]] = spec.gripper_open
    for a in spec.gripper_actuators:
        d.ctrl[m.actuator(a).id] = spec.gripper_open
    for j, value in spec.rest:  # the robot's other joints (the iCub's left arm)
        d.qpos[m.joint(j).qposadr[0]] = value
        for a in range(m.nu):
            if m.actuator_trnid[a, 0] == m.joint(j).id:
                d.ctrl[a] = value
    mujoco.mj_forward(m, d)
    return d


def contacts(m, d) -> list[tuple[int, int, float]]:
    return [
        (int(d.contact[i].geom1), int(d.contact[i].geom2), float(d.contact[i].dist)) for i in range(d.ncon)
    ]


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


# ------------------------------------------------------------------------------------ parts and places


@pytest.mark.parametrize("name", SCENES)
def test_parts_and_places_are_the_documented_ones(name):
    m = load(name)
    assert parts_of(m) == EXPECTED_PARTS[name]
    assert sorted(s for s in site_names(m) if s.startswith("place_")) == sorted(EXPECTED_PLACES[name])


@pytest.mark.parametrize("name", SCENES)
def test_parts_are_free_bodies_with_grasp_site_and_realistic_mass(name):
    m = load(name)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    colours = []
    for part in parts_of(m):
        body = m.body(part)
        assert m.joint(part).bodyid[0] == body.id, "the free joint is named after its part"
        assert body.parentid[0] == 0, "parts are children of the world"
        assert 0.01 <= body.mass[0] <= 0.5, (part, body.mass[0])
        assert m.site(f"{part}_grasp").bodyid[0] == body.id
        geoms = part_geoms(m, part)
        assert geoms, part
        for g in geoms:
            assert m.geom_contype[g] == 1 and m.geom_conaffinity[g] == 1
            assert m.geom_condim[g] in (3, 4)
        colours.append(tuple(np.round(m.geom_rgba[geoms[0]], 3)))
        assert m.equality(f"person_grasp_{part}").type[0] == mujoco.mjtEq.mjEQ_WELD
    assert len(set(colours)) == len(colours), "every part has its own colour"


@pytest.mark.parametrize("name", SCENES)
def test_parts_start_in_reach_on_the_table_and_graspable(name):
    m = load(name)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    up = np.array([0.0, 0.0, 1.0])
    for part in parts_of(m):
        geoms = part_geoms(m, part)
        grasp = d.site(f"{part}_grasp")
        x, y, z = grasp.xpos
        near = 0.25 if name == "coloured_balls" else 0.35  # the child-size iCub's balls are nearer
        assert near <= x <= 0.65 and abs(y) <= 0.35, (part, grasp.xpos)
        bottom, top = extent(m, d, geoms, up)
        if not part.startswith("ball_"):  # the balls rest on static cups
            assert bottom == pytest.approx(0.0, abs=1e-9), (part, bottom)
        assert bottom >= -1e-9
        # top-down grasp: site z points down, closing direction (site y) horizontal
        frame = grasp.xmat.reshape(3, 3)
        np.testing.assert_allclose(frame[:, 2], [0, 0, -1], atol=1e-9)
        assert abs(frame[2, 1]) < 1e-9
        lo, hi = extent(m, d, geoms, frame[:, 1])
        assert 0.01 <= hi - lo <= MAX_ACROSS.get(name, 0.05) + 1e-9, (part, hi - lo)
        # the pads (±1.2 cm about the tool point) clear the table and overlap the part
        assert z >= 0.015 - 1e-9 and z <= top, (part, z, top)
        assert z - 0.012 >= bottom - 1e-9 or part.startswith("ball_")


@pytest.mark.parametrize("name", SCENES)
def test_grasp_and_place_sites_are_in_front_of_the_robot_within_reach(name):
    m = load(name)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    base = d.xpos[robot_root(m)]
    for s in site_names(m):
        if not (s.endswith("_grasp") or s.startswith("place_") or s.endswith("_target")):
            continue
        p = d.site(s).xpos - base
        if s in FAR_PLACES:
            assert np.linalg.norm(p) > 0.9, s
            continue
        assert p[0] > 0.2, (s, p)
        assert np.linalg.norm(p) <= 0.8, (s, np.linalg.norm(p))
        if s.startswith("place_"):
            assert m.site(s).group[0] == 4, s
            assert abs(p[1]) <= 0.5 and -1e-9 <= p[2] <= 0.1, (s, p)


def _top_down_ik(name, pos, rot, q0):
    """The arm joints that put the scene's robot's tool frame at (pos, rot), by the planner's own IK
    (mink, joint limits kept), or None when it cannot."""
    from hrc.skills.motion import MotionError, planner_for

    try:
        return planner_for(robot_of(name)).ik.solve(np.asarray(pos, dtype=float), rot, q0).q.copy()
    except MotionError:
        return None


@pytest.mark.parametrize("name", GRASP_SCENES)
def test_every_grasp_is_reachable_top_down(name):
    """The arm reaches every grasp frame (or its 180° twin) and a pre-grasp pose 12 cm above it."""
    m = load(name)
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    home = robot_of(name).home
    flip = np.diag([-1.0, -1.0, 1.0])
    for part in parts_of(m):
        site = d.site(f"{part}_grasp")
        rot = site.xmat.reshape(3, 3)
        ok = False
        for r in (rot, rot @ flip):
            above = _top_down_ik(name, site.xpos + np.array([0.0, 0.0, 0.12]), r, home)
            if above is not None and _top_down_ik(name, site.xpos.copy(), r, above) is not None:
                ok = True
                break
        assert ok, f"{part} at {site.xpos} is not reachable top-down"


# the widest or smallest part of each scene: a top-down grasp at its grasp site lifts it
PICK_CHECKS = [
    ("workcell_demo", "block_red"),
    ("birdhouse", "base"),
    ("birdhouse", "perch"),
    ("lettered_blocks", "block_U"),
    ("box_assembly", "tray"),
    ("box_assembly", "ring"),
    ("jenga", "jenga_12"),
]


@pytest.mark.parametrize(("name", "part"), PICK_CHECKS)
def test_a_top_down_grasp_at_the_grasp_site_lifts_the_part(name, part):
    m = load(name)
    d = home_state(m)
    spec = robot_of(name)
    site = d.site(f"{part}_grasp")
    grasp, rot = site.xpos.copy(), site.xmat.reshape(3, 3).copy()
    up = np.array([0.0, 0.0, 1.0])
    above = _top_down_ik(name, grasp + 0.1 * up, rot, spec.home)
    at = _top_down_ik(name, grasp, rot, above)
    lifted = _top_down_ik(name, grasp + 0.12 * up, rot, at)
    assert above is not None and at is not None and lifted is not None
    arm_act = [m.actuator(a).id for a in spec.arm_actuators]
    fingers = [m.actuator(a).id for a in spec.gripper_actuators]
    dof, opened, closed = spec.dof, spec.gripper_open, spec.gripper_closed
    robot = robot_body_ids(m)

    def move(q_goal, seconds, grip, settle=0.3):
        q_start = d.ctrl[arm_act].copy()
        n = round(seconds / m.opt.timestep)
        for i in range(n + round(settle / m.opt.timestep)):
            s = min(1.0, (i + 1) / max(n, 1))
            d.ctrl[arm_act] = q_start + (3 * s**2 - 2 * s**3) * (q_goal[:dof] - q_start)
            # the fingers' command moves at the world's gripper speed (slammed shut, they knock parts)
            step = GRIPPER_SPEED * m.opt.timestep
            d.ctrl[fingers] += np.clip(grip - d.ctrl[fingers], -step, step)
            mujoco.mj_step(m, d)

    move(above, 0.8, opened)
    move(at, 0.6, opened)
    for g1, g2, _ in contacts(m, d):  # the open fingers came down around the part, touching nothing
        b1, b2 = m.geom_bodyid[g1], m.geom_bodyid[g2]
        assert not ((b1 in robot) ^ (b2 in robot)), (m.geom(g1).name, m.geom(g2).name)
    z0 = d.body(part).xpos[2]
    move(at, 0.0, closed, settle=0.4)
    move(lifted, 0.6, closed)
    assert d.body(part).xpos[2] - z0 > 0.1, f"{part} was not lifted"
    pads = {m.geom(p).id for p in spec.gripper_pads}
    held = {g for g1, g2, _ in contacts(m, d) for g in (g1, g2) if m.geom_bodyid[g] == m.body(part).id}
    touching = {g2 if g1 in held else g1 for g1, g2, _ in contacts(m, d) if g1 in held or g2 in held}
    assert pads <= touching, f"{part} is not between the pads"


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


BOX_SPOTS = [
    ("base", "place_box"),
    ("heater", "place_heater"),
    ("tray", "place_tray"),
    ("ring", "place_ring"),
]


def box_assembled(m):
    """Home state with each part of the box assembly resting on its own spot of the box floor."""
    d = home_state(m)
    for part, place in BOX_SPOTS:
        adr = m.joint(part).qposadr[0]
        height = d.qpos[adr + 2]  # the part starts with its bottom on the table (z = 0)
        d.qpos[adr : adr + 3] = d.site(place).xpos + np.array([0.0, 0.0, height])
    mujoco.mj_forward(m, d)
    return d


def test_box_assembly_spots_are_on_the_box_floor_and_apart():
    """Fig. 5 of the eIRL paper, in any order: each part has its own spot on the box floor."""
    m = load("box_assembly")
    d = mujoco.MjData(m)
    mujoco.mj_forward(m, d)
    up = np.array([0.0, 0.0, 1.0])
    _, floor = extent(m, d, [m.geom("box_bottom").id], up)
    _, wall_top = extent(m, d, [m.geom("box_wall_near").id], up)
    assert floor == pytest.approx(0.01) and wall_top == pytest.approx(0.05)
    spots = {place: d.site(place).xpos.copy() for _, place in BOX_SPOTS}
    for place, pos in spots.items():
        assert pos[2] == pytest.approx(floor, abs=1e-9), place  # a placed part's bottom rests there
        for other, q in spots.items():
            if other != place:
                assert np.linalg.norm(pos[:2] - q[:2]) >= 0.099, (place, other)


def test_box_assembly_parts_rest_on_their_spots():
    m = load("box_assembly")
    d = box_assembled(m)
    parts = {m.body(p).id for p, _ in BOX_SPOTS}
    target = {p: d.body(p).xpos.copy() for p, _ in BOX_SPOTS}
    for g1, g2, dist in contacts(m, d):
        assert dist >= -1e-5, (m.geom(g1).name, m.geom(g2).name, dist)
        assert not {m.geom_bodyid[g1], m.geom_bodyid[g2]} <= parts, (m.geom(g1).name, m.geom(g2).name)
    for _ in range(500):
        mujoco.mj_step(m, d)
    for part, _ in BOX_SPOTS:
        moved = np.linalg.norm(d.body(part).xpos - target[part])
        assert moved < 0.002, f"{part} moved {moved * 1000:.2f} mm from its place"


@pytest.mark.parametrize(("part", "place"), BOX_SPOTS)
def test_open_fingers_releasing_a_part_clear_its_neighbours_and_the_walls(part, place):
    """With every other part on its spot, the open gripper at the release pose (the part's bottom
    2 mm above its spot, as ``place`` sets it down) keeps 1 cm from the parts and the walls and
    3 mm from the box floor: the steps can be done in any order."""
    m = load("box_assembly")
    d = box_assembled(m)
    spec = robot_of("box_assembly")
    site = d.site(f"{part}_grasp")
    release = site.xpos + np.array([0.0, 0.0, 0.002])
    rot = site.xmat.reshape(3, 3).copy()
    above = _top_down_ik("box_assembly", release + np.array([0.0, 0.0, 0.1]), rot, spec.home)
    assert above is not None
    q = _top_down_ik("box_assembly", release, rot, above)
    assert q is not None, f"{part} cannot be released at {place}"
    for j, value in zip(spec.arm_joints, q, strict=True):
        d.qpos[m.joint(j).qposadr[0]] = value
    for finger in spec.gripper_joints:
        d.qpos[m.joint(finger).qposadr[0]] = spec.gripper_open  # wide open
    mujoco.mj_forward(m, d)
    robot = robot_body_ids(m)
    held = m.body(part).id
    colliding = [g for g in range(m.ngeom) if m.geom_contype[g] or m.geom_conaffinity[g]]
    robot_geoms = [g for g in colliding if m.geom_bodyid[g] in robot]
    others = [g for g in colliding if m.geom_bodyid[g] not in robot and m.geom_bodyid[g] != held]
    for g in robot_geoms:
        for o in others:
            name = m.geom(o).name
            if name == "table":
                continue
            clearance = 0.003 if name == "box_bottom" else 0.01
            dist = mujoco.mj_geomDistance(m, d, g, o, 0.05, None)
            assert dist >= clearance, (m.geom(g).name, name, dist)
