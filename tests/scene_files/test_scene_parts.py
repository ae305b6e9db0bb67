"""The MuJoCo scenes' parts and places: the documented ones, free bodies of a realistic mass that
start on the table in reach, graspable top down at their grasp sites; and the box assembly's
spots on the box floor, where the parts rest and can be released in any order. The scenes'
loading, workcell and rest are tested in ``test_scenes.py``.

Names and conventions are in scenes/SCENES.md. Headless and deterministic: physics only, no rendering.
"""

from __future__ import annotations

import numpy as np
import pytest
from scene_helpers import (
    SCENES,
    contacts,
    extent,
    home_state,
    load,
    parts_of,
    robot_body_ids,
    robot_of,
    robot_root,
)

mujoco = pytest.importorskip("mujoco")


#: The scenes whose parts the robot picks (the iCub points at the coloured balls).
GRASP_SCENES = [name for name in SCENES if name != "coloured_balls"]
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


def site_names(m) -> list[str]:
    return [m.site(i).name for i in range(m.nsite)]


def part_geoms(m, part: str) -> list[int]:
    """The colliding geoms of a part."""
    b = m.body(part).id
    return [
        g for g in range(m.ngeom) if m.geom_bodyid[g] == b and (m.geom_contype[g] or m.geom_conaffinity[g])
    ]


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


# -------------------------------------------------------------------------------------- the box assembly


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
