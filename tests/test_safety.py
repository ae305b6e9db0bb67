"""The safety figures of every episode, and a scene's speed-and-separation rule (docs/safety.md)."""

from __future__ import annotations

import math
from pathlib import Path

import mujoco
import numpy as np
import pytest

from hrc.errors import SceneError
from hrc.orchestrator import load_tree, run
from hrc.scenes.catalog import SCENES_DIR
from hrc.scenes.controller import Hold
from hrc.scenes.ssm import ISO_HUMAN_SPEED_MPS, SsmParams, protective_separation
from hrc.scenes.world import MujocoWorld
from hrc.skills.motion import Limits, planner_for
from hrc.skills.motion.time_scaling import (
    Peaks,
    PeakTable,
    PlaybackClock,
    RateLimits,
    rate_bounds,
    rate_limits,
    rate_stops,
)

#: Every key of an episode's ``safety`` section (docs/safety.md).
SAFETY_KEYS = {
    "min_separation_m",
    "min_separation_between",
    "peak_tool_speed_near_person",
    "protective_separation_m",
    "protective_separation_kept",
    "protective_separation_at",
    "joint_limit_margin_rad",
    "contacts_with_person",
    "slowed_s",
    "stopped_s",
    "parameters",
}


def scene_with(tmp_path: Path, numerics: dict[str, float], scene: str = "workcell_demo") -> Path:
    """A copy of a shipped scene with ``hrc_ssm_*`` numerics, next to links to the shipped
    ``common/`` and ``robots/`` folders its includes name."""
    for folder in ("common", "robots"):
        (tmp_path / folder).symlink_to(SCENES_DIR / folder)
    custom = "".join(f'<numeric name="hrc_ssm_{k}" data="{v}"/>' for k, v in numerics.items())
    text = (
        (SCENES_DIR / f"{scene}.xml").read_text().replace("</mujoco>", f"<custom>{custom}</custom></mujoco>")
    )
    path = tmp_path / f"{scene}_ssm.xml"
    path.write_text(text)
    return path


def robot_and_person_geoms(m: mujoco.MjModel, world: MujocoWorld) -> tuple[list[int], list[int]]:
    """The geoms docs/safety.md says count, found here on their own: the robot's colliding geoms
    of its moving bodies, and the person's drawn geoms (named person_*, groups 0-2)."""
    arm = world.scene.robot.arm_geom_mask
    robot = [g for g in range(m.ngeom) if arm[g] and (m.geom_contype[g] or m.geom_conaffinity[g])]
    person = [g for g in range(m.ngeom) if m.geom(g).name.startswith("person_") and m.geom_group[g] <= 2]
    return robot, person


def all_pairs_distance(world: MujocoWorld) -> tuple[float, int, int]:
    """The separation by brute force: mj_geomDistance of every robot geom with every person geom."""
    m, d = world.model, world.data
    robot, person = robot_and_person_geoms(m, world)
    return min((mujoco.mj_geomDistance(m, d, r, p, 10.0, None), r, p) for r in robot for p in person)


def surface_points(world: MujocoWorld, geom: int, spacing: float = 0.002) -> np.ndarray:
    """Points on a geom's surface in the world, at most ``spacing`` apart: a mesh's vertices and
    its triangles sampled on a grid, a box's faces on a grid."""
    m, d = world.model, world.data
    if m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_MESH:
        mesh = m.geom_dataid[geom]
        verts = m.mesh_vert[m.mesh_vertadr[mesh] : m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
        faces = m.mesh_face[m.mesh_faceadr[mesh] : m.mesh_faceadr[mesh] + m.mesh_facenum[mesh]]
        points = [verts]
        for a, b, c in verts[faces]:
            n = int(
                np.ceil(max(np.linalg.norm(b - a), np.linalg.norm(c - a), np.linalg.norm(c - b)) / spacing)
            )
            i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1))
            inside = i + j <= n
            u, v = i[inside] / max(n, 1), j[inside] / max(n, 1)
            points.append(a + u[:, None] * (b - a) + v[:, None] * (c - a))
        local = np.concatenate(points)
    elif m.geom_type[geom] == mujoco.mjtGeom.mjGEOM_BOX:
        half = m.geom_size[geom]
        faces = []
        for axis in range(3):
            o = [k for k in range(3) if k != axis]
            grid = np.meshgrid(
                *(np.linspace(-half[k], half[k], int(np.ceil(2 * half[k] / spacing)) + 1) for k in o)
            )
            for sign in (-1.0, 1.0):
                face = np.zeros((grid[0].size, 3))
                face[:, o[0]], face[:, o[1]], face[:, axis] = (
                    grid[0].ravel(),
                    grid[1].ravel(),
                    sign * half[axis],
                )
                faces.append(face)
        local = np.concatenate(faces)
    else:
        pytest.skip(f"no surface sampling for geom type {m.geom_type[geom]}")
    return d.geom_xpos[geom] + local @ d.geom_xmat[geom].reshape(3, 3).T


def cloud_distance(a: np.ndarray, b: np.ndarray) -> float:
    best = math.inf
    for chunk in np.array_split(a, max(1, len(a) // 1000)):
        best = min(best, float(((chunk[:, None, :] - b[None, :, :]) ** 2).sum(axis=-1).min()))
    return math.sqrt(best)


# -- the formula --------------------------------------------------------------------------------
def test_the_protective_separation_distance_is_the_iso_ts_15066_sum_worked_by_hand():
    # ISO/TS 15066:2016, 5.5.4.2.3: S_p = S_h + S_r + S_s + C + Z_d + Z_r, the speeds constant:
    # S_h = v_h (T_r + T_s) = 1.6 x (0.1 + 0.3) = 0.64; S_r = v_r T_r = 0.5 x 0.1 = 0.05;
    # S_s = 0.08; C = 0.05, Z_d = 0.02, Z_r = 0.01: S_p = 0.64 + 0.05 + 0.08 + 0.08 = 0.85 m
    assert protective_separation(1.6, 0.5, 0.1, 0.3, 0.08, 0.05, 0.02, 0.01) == pytest.approx(0.85, abs=1e-12)
    params = SsmParams(intrusion_m=0.05, human_uncertainty_m=0.02, robot_uncertainty_m=0.01)
    assert params.human_speed_mps == ISO_HUMAN_SPEED_MPS == 1.6  # ISO 13855's K, 1 600 mm/s
    # T_r unset is one control period: 1.6 x (0.02 + 0.3) + 0.5 x 0.02 + 0.08 + 0.08 = 0.682
    assert params.protective_separation(0.5, 0.3, 0.08, control_period_s=0.02) == pytest.approx(0.682)
    # a robot at rest that stops at once leaves the person's approach during one reaction time
    assert SsmParams().protective_separation(0.0, 0.0, 0.0, 0.02) == pytest.approx(1.6 * 0.02)


def test_the_stop_of_the_playback_rate_is_worked_by_hand_and_what_the_clock_does():
    # |ds/dt| <= 10 /s, |d2s/dt2| <= 1000 /s2 from s = 1: the deceleration ramps up in 10/1000 =
    # 0.01 s, the rate falling by 10 x 0.01 / 2 = 0.05; it holds at 10 /s for (1 - 2 x 0.05) / 10
    # = 0.09 s and ramps down in 0.01 s: 0.11 s; the profile is point-symmetric about its middle,
    # so the trajectory's own time advances by s x T / 2 = 0.055 s
    limits = RateLimits(10.0, 1000.0)
    assert limits.stop(1.0, 0.0) == pytest.approx((0.11, 0.055))
    clock = PlaybackClock(0.002)
    clock.restart(moving_start=False)
    clock.limit(limits)
    clock.target = 0.0
    steps = 0
    while clock.rate > 0.0 or clock.rate_dot != 0.0:
        clock.step()
        steps += 1
    assert steps * 0.002 == pytest.approx(0.11, abs=0.002)
    assert clock.tau == pytest.approx(0.055, abs=1e-9)


def test_the_bounds_of_the_rate_keep_every_joint_within_its_limits():
    # time_scaling (3) and (4): A' + V'|ds/dt| <= A and J' + 3 A'|ds/dt| + V'|d2s/dt2| <= J
    velocity, acceleration, jerk = np.array([2.0, 2.0]), np.array([15.0, 7.5]), np.array([7500.0, 3750.0])
    spec = Limits(velocity, acceleration, jerk, np.array([87.0, 87.0]))
    half = Peaks(velocity * 0.5, acceleration * 0.25, jerk * 0.125)  # a motion planned at speed 0.5
    bounds = rate_limits(half, spec)
    assert bounds.within_limits
    assert np.all(half.acceleration + half.velocity * bounds.rate <= acceleration + 1e-9)
    assert np.all(
        half.jerk + 3 * half.acceleration * bounds.rate + half.velocity * bounds.rate_change <= jerk + 1e-9
    )
    assert not rate_limits(Peaks(velocity, acceleration, jerk), spec).within_limits  # no room: the floor


def test_a_change_of_the_rate_is_bounded_by_the_rest_of_the_trajectory_only():
    # a joint accelerating at 3 rad/s2 for 0.5 s, then still: from 0.6 s on, nothing moves
    dt = 0.002
    times = np.arange(0.0, 1.0, dt)
    qd = np.where(times < 0.5, 3.0 * times, 0.0)[:, None]
    qdd = np.where(times < 0.5, 3.0, 0.0)[:, None]
    spec = Limits(np.array([2.0]), np.array([15.0]), np.array([7500.0]), np.array([87.0]))
    table = PeakTable(qd, qdd, dt)
    assert table.peaks(0).velocity[0] == pytest.approx(3.0 * 0.498)  # the last sample below 0.5 s
    assert table.peaks(0).jerk[0] == pytest.approx(3.0 / dt)  # the step down of the acceleration
    assert table.rate_limits(0.0, spec).rate == pytest.approx((15.0 - 3.0) / (3.0 * 0.498))  # (3)
    assert table.rate_limits(0.6, spec) == RateLimits()  # nothing left to limit


def test_the_plain_and_the_vectorised_forms_agree():
    # the report's numbers come from the plain-float forms, the pruning of periods from numpy's
    rng = np.random.default_rng(7)
    s, sd = rng.uniform(0.0, 1.0, 200), rng.uniform(-20.0, 20.0, 200)
    rate, change = rng.uniform(1.0, 50.0, 200), rng.uniform(10.0, 2500.0, 200)
    times, advances = rate_stops(s, sd, rate, change)
    for k in range(200):
        assert RateLimits(rate[k], change[k]).stop(s[k], sd[k]) == pytest.approx(
            (times[k], advances[k]), abs=1e-9
        )
    spec = Limits(
        np.full(3, 2.0), np.array([15.0, 7.5, 10.0]), np.array([7500.0, 3750.0, 5000.0]), np.ones(3)
    )
    peaks = rng.uniform(0.0, 1.0, (50, 9)) * np.concatenate([spec.velocity, spec.acceleration, spec.jerk])
    bound, change_bound, within = rate_bounds(peaks, spec)
    for k in range(50):
        one = rate_limits(Peaks(peaks[k, :3], peaks[k, 3:6], peaks[k, 6:]), spec)
        assert (one.rate, one.rate_change, one.within_limits) == pytest.approx(
            (bound[k], change_bound[k], within[k])
        )


# -- the figures ---------------------------------------------------------------------------------
def tool_above_the_waiting_hand(height: float, brute: list[float] | None = None) -> MujocoWorld:
    """A kinematic world where the person's hand waits in the handover region and the tool is
    ``height`` above it (put there at once); ``brute`` gets the brute-force separation of every period."""
    world = MujocoWorld("workcell_demo", physics="kinematic")
    world.reset(0)
    world.person_expect(None)
    for _ in range(150):  # 3 s: the hand comes to the region and waits there
        if brute is not None:
            brute.append(all_pairs_distance(world)[0])
        world.advance()
    region = world.site_pos("handover_region")
    np.testing.assert_allclose(world.person_hand_pos(), region, atol=1e-3)
    _, rot = world.tool_pose()
    above = planner_for(world.robot).to_pose(world.robot_q(), region + np.array([0.0, 0.0, height]), rot, 0.5)
    world.follow(Hold(np.array(above.trajectory.q_end)))
    if brute is not None:
        brute.append(all_pairs_distance(world)[0])
    world.advance()  # kinematic: the arm is at the held configuration
    if brute is not None:
        brute.append(all_pairs_distance(world)[0])
    return world


@pytest.fixture(scope="module")
def near_the_hand() -> tuple[MujocoWorld, list[float]]:
    """The tool 9 cm above the waiting hand, and the brute-force separation of every period."""
    brute: list[float] = []
    world = tool_above_the_waiting_hand(0.09, brute)
    return world, brute


def test_the_min_separation_is_the_brute_force_distance_of_every_period(near_the_hand):
    world, brute = near_the_hand
    safety = world.episode_report()["safety"]
    assert safety["min_separation_m"] == pytest.approx(min(brute), abs=5e-5)  # reported to 0.1 mm
    assert min(brute) == brute[-1] < 0.1  # the known configuration is the nearest
    assert safety["min_separation_between"] == {
        "robot": "panda_rightfinger",
        "person": "person_right_hand",
        "t_s": pytest.approx(world.time_s),
    }


def test_the_min_separation_is_the_geometric_distance_of_the_surfaces(near_the_hand):
    # independent of MuJoCo's distance: the robot's (convex) collision meshes sampled every 2 mm
    # against the person's mesh vertices; points on the surfaces are never nearer than the shapes
    world, _ = near_the_hand
    m = world.model
    _, robot_geom, person_geom = all_pairs_distance(world)
    mesh = m.geom_dataid[person_geom]
    verts = m.mesh_vert[m.mesh_vertadr[mesh] : m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]]
    person = world.data.geom_xpos[person_geom] + verts @ world.data.geom_xmat[person_geom].reshape(3, 3).T
    sampled = cloud_distance(surface_points(world, robot_geom), person)
    reported = world.episode_report()["safety"]["min_separation_m"]
    assert sampled == pytest.approx(reported, abs=5e-4)


def test_the_figures_of_the_approach(near_the_hand):
    world, brute = near_the_hand
    safety = world.episode_report()["safety"]
    # the arm was put there at once: the tool's speed is the jump over one period (not near before)
    assert safety["peak_tool_speed_near_person"] == pytest.approx(world.tool_speed, rel=1e-3)
    assert safety["protective_separation_kept"] is False  # 9 cm at that speed is not enough
    at = safety["protective_separation_at"]
    assert at["separation_m"] == pytest.approx(brute[-1], abs=5e-5)
    t_r = safety["parameters"]["reaction_time_s"]
    assert t_r == world.control_period_s
    s_h = 1.6 * (t_r + at["stop_time_s"])
    assert at["required_m"] == pytest.approx(
        s_h + at["tool_speed_mps"] * t_r + at["stop_distance_m"], abs=2e-4
    )
    assert safety["contacts_with_person"] == {
        "count": 0,
        "duration_s": 0.0,
        "peak_force_n": None,
        "measured": "overlap",
    }
    assert safety["slowed_s"] == safety["stopped_s"] == 0.0  # no rule in the shipped scene
    assert 0.0 < safety["joint_limit_margin_rad"] == pytest.approx(world.min_limit_margin, abs=1e-4)


def test_an_overlap_with_the_person_counts_as_a_contact():
    world = tool_above_the_waiting_hand(0.01)  # the fingertips in the palm
    distance, _, _ = all_pairs_distance(world)
    assert distance < 0.0  # the person's geoms do not collide: robot and hand overlap
    world.advance()
    safety = world.episode_report()["safety"]
    assert safety["min_separation_m"] == pytest.approx(distance, abs=5e-5)  # negative: the overlap
    contacts = safety["contacts_with_person"]
    assert contacts["count"] == 1 and contacts["duration_s"] == pytest.approx(2 * world.control_period_s)
    assert contacts["peak_force_n"] is None  # not measurable without contact physics


# -- the rule -------------------------------------------------------------------------------------
def test_a_robot_driven_towards_the_persons_hand_slows_stops_within_its_limits_and_resumes(tmp_path):
    scene = scene_with(tmp_path, {"slow_m": 0.3, "stop_m": 0.12})
    world = MujocoWorld(scene, physics="kinematic", control_period_s=0.002)  # the reference every 2 ms
    assert world.ssm.slow_m == 0.3 and world.ssm.stop_m == 0.12
    world.reset(0)
    world.person_expect(None)
    for _ in range(1000):  # 2 s: the hand comes to the handover region and waits
        world.advance()
    region = world.site_pos("handover_region")
    _, rot = world.tool_pose()
    line = planner_for(world.robot).line(world.robot_q(), region + np.array([0.0, 0.0, 0.05]), rot, 0.5)
    world.follow(line.trajectory)
    start = world.time_s
    rates, speeds, states = [], [], []
    while not world.motion_done() and world.time_s - start < 8.0:
        world.advance()
        if world.time_s - start >= 4.0 - 1e-9 and world.person.state != "rest":
            world.person_relax()  # the person takes their hand back: the robot goes on
        rates.append(world.controller.speed)
        speeds.append(world.tool_speed)
        states.append(world.reference_state())
    assert world.motion_done(), "the motion did not resume and end after the person left"
    np.testing.assert_allclose(world.robot_q(), line.trajectory.q_end, atol=1e-9)
    rates = np.array(rates)
    stopped = rates == 0.0
    assert ((rates > 0.0) & (rates < 1.0)).any() and stopped.any()  # slowed, and stopped
    assert np.all(np.array(speeds)[stopped][1:] < 1e-9)  # standing still while stopped
    safety = world.episode_report()["safety"]
    assert safety["slowed_s"] > 0.5 and safety["stopped_s"] > 1.0
    assert safety["min_separation_m"] >= 0.12 - 0.005  # the stop distance, less the stop's travel
    # the commanded joint motion, sampled every 2 ms, within the spec's limits
    dt, limits = world.control_period_s, world.robot.limits
    qd, qdd = np.array([s[1] for s in states]), np.array([s[2] for s in states])
    jerk = np.abs(np.diff(qdd, axis=0)) / dt
    assert np.all(np.abs(qd) <= limits.velocity * (1 + 1e-9))
    assert np.all(np.abs(qdd) <= limits.acceleration * (1 + 1e-6))
    assert np.all(jerk <= limits.jerk * (1 + 1e-6)), jerk.max(axis=0) / limits.jerk


def test_a_rule_keeps_the_separation_in_contact_physics_too(tmp_path):
    world = MujocoWorld(scene_with(tmp_path, {"slow_m": 0.3, "stop_m": 0.12}))
    world.reset(0)
    world.person_expect(None)
    for _ in range(100):
        world.advance()
    _, rot = world.tool_pose()
    goal = world.site_pos("handover_region") + np.array([0.0, 0.0, 0.05])
    world.follow(planner_for(world.robot).line(world.robot_q(), goal, rot, 0.5).trajectory)
    for _ in range(150):  # 3 s: slowed, then stopped in front of the hand
        world.advance()
    assert world.controller.speed == 0.0 and not world.motion_done()
    assert all_pairs_distance(world)[0] >= 0.12 - 0.005
    assert world.episode_report()["safety"]["min_separation_m"] >= 0.12 - 0.005


def test_the_scene_numerics_are_checked():
    def params(numerics: str) -> SsmParams:
        model = mujoco.MjModel.from_xml_string(f"<mujoco><custom>{numerics}</custom></mujoco>")
        return SsmParams.from_model(model, "scene.xml")

    assert params('<numeric name="hrc_ssm_intrusion_m" data="0.1"/>').intrusion_m == 0.1
    assert params('<numeric name="other_tool" data="3"/>') == SsmParams()  # not ours
    with pytest.raises(SceneError, match="unknown numeric 'hrc_ssm_slow_mm'; did you mean 'hrc_ssm_slow_m'"):
        params('<numeric name="hrc_ssm_slow_mm" data="0.5"/>')
    with pytest.raises(SceneError, match="slow_m and hrc_ssm_stop_m go together"):
        params('<numeric name="hrc_ssm_slow_m" data="0.5"/>')
    with pytest.raises(SceneError, match=r"stop_m \(0.6\) must be below hrc_ssm_slow_m \(0.5\)"):
        params('<numeric name="hrc_ssm_slow_m" data="0.5"/><numeric name="hrc_ssm_stop_m" data="0.6"/>')
    with pytest.raises(SceneError, match="must be one finite number >= 0"):
        params('<numeric name="hrc_ssm_human_speed_mps" data="-1"/>')
    rule = params('<numeric name="hrc_ssm_slow_m" data="0.5"/><numeric name="hrc_ssm_stop_m" data="0.2"/>')
    assert rule.target_speed(0.6, stopped=False) == 1.0
    assert rule.target_speed(0.35, stopped=False) == pytest.approx(0.25 + 0.75 * 0.5)  # halfway
    assert rule.target_speed(0.2, stopped=False) == 0.0
    assert rule.target_speed(0.23, stopped=True) == 0.0  # waits for 0.25 m (stop + 5 cm)
    assert rule.target_speed(0.25, stopped=True) == pytest.approx(0.25 + 0.75 * 0.05 / 0.3)


# -- every report --------------------------------------------------------------------------------
@pytest.mark.parametrize("tree", ["pick_and_handover", "box_assembly"])
def test_every_episode_of_a_shipped_tree_reports_its_safety(tree):
    result = run(load_tree(tree), seed=0)
    assert result.ok
    for episode in result.report()["episodes"]:
        safety = episode["safety"]
        assert set(safety) == SAFETY_KEYS
        assert 0.0 < safety["min_separation_m"] < 1.0
        assert isinstance(safety["protective_separation_kept"], bool)
        assert safety["protective_separation_m"] > 0.0
        assert safety["slowed_s"] == safety["stopped_s"] == 0.0  # no rule: the robot is never slowed
        assert safety["parameters"]["slow_m"] is None
        assert set(safety["contacts_with_person"]) == {"count", "duration_s", "peak_force_n", "measured"}


def test_a_world_without_physics_reports_no_safety():
    episode = run(load_tree("assembly_demo"), seed=0).report()["episodes"][0]
    assert "safety" not in episode
