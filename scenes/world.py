"""The MuJoCo world: a scene, the robot's trajectory controller, the person's hand, and what
the physics says about parts.

Implements :class:`hrc.orchestrator.world.World`. Every control period it steps physics (e.g. 10
steps of 2 ms) while the robot's position actuators track the active joint trajectory (the
reference velocity is fed forward, ``ctrl = q_ref + kv/kp · qd_ref``, which turns the position
actuators into a PD tracker), and moves the person's hand. ::

    world = MujocoWorld("workcell_demo")          # a shipped scene by name, or a path
    world.reset(seed=0)
    world.follow(world.planner.to_joints(world.robot_q(), q_goal, speed=0.5).trajectory)
    while not world.motion_done():
        world.advance()
    world.in_gripper("block_red"), world.on_place("block_red", "place_a")

In ``physics="kinematic"`` mode the arm follows its trajectories exactly and grasped parts move
rigidly with the hand, without contact dynamics — for long learning runs where contact physics
is not the point. Trees, skills and planning are the same in both modes.

Deviations are injected into the world itself, so that the skills find the failures with their
own checks: ``displace`` (a part moved, e.g. out of reach), ``take_away`` (the part leaves the
workspace, see ``part_present``) and ``make_slip`` (the next grasp slips); ``person_pick_place``
has the person's hand put a part on a place. ``reset`` undoes all of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from hrc.errors import SceneError
from hrc.orchestrator.world import World

from .person import PersonBody, PersonParams, PlaceTask
from .robot import RobotSpec, load_robot_spec, position_limits

SCENES_DIR = Path(__file__).resolve().parent
PHYSICS_MODES = ("dynamic", "kinematic")
GRIPPER_SPEED = 0.1  # m/s of each finger's commanded position
SLIP_FRICTION = (1e-4, 1e-6, 1e-6)  # a slippery part's sliding, torsional and rolling friction
SLIP_PRIORITY = 10  # above the finger pads' contact priority, so that the part's friction counts
GRASP_RADIUS = 0.025  # m, a part whose grasp point is this close to the tool is the one grasped
STORAGE_X, STORAGE_Y0, STORAGE_DY = 1.75, -0.45, 0.15  # where taken parts lie on the floor (m)



def find_scene(name_or_path: str | Path) -> Path:
    """A scene file by path, or a shipped scene by name (``workcell_demo``)."""
    path = Path(name_or_path)
    if path.suffix == ".xml" or path.exists():
        return path
    return SCENES_DIR / f"{name_or_path}.xml"


def shipped_scenes() -> list[str]:
    """Names of the scenes shipped in ``scenes/``."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.xml"))


@dataclass
class _Hold:
    """A trajectory that holds a joint configuration (what the arm does between motions)."""

    q: np.ndarray
    duration: float = 0.0

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        zero = np.zeros_like(self.q)
        return self.q, zero, zero

    @property
    def q_end(self) -> np.ndarray:
        return self.q


def _as_slice(index: np.ndarray) -> slice | np.ndarray:
    """A slice for consecutive indices (cheaper to assign through), else the indices."""
    if len(index) and np.all(np.diff(index) == 1):
        return slice(int(index[0]), int(index[-1]) + 1)
    return index


def _pose(pos: np.ndarray, mat: np.ndarray) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = mat.reshape(3, 3)
    T[:3, 3] = pos
    return T


class MujocoWorld(World):
    """A MuJoCo scene with a robot (from its spec) and a simulated person's hand."""

    def __init__(
        self,
        scene: str | Path = "workcell_demo",
        robot: str | Path = "panda",
        physics: str = "dynamic",
        control_period_s: float = 0.02,
        person: PersonParams | None = None,
    ):
        if physics not in PHYSICS_MODES:
            raise SceneError(f"physics must be one of {PHYSICS_MODES}, got {physics!r}")
        path = find_scene(scene)
        if not path.is_file():
            raise SceneError(
                f"scene '{scene}' not found (looked for {path}); "
                f"shipped scenes: {', '.join(shipped_scenes())}"
            )
        self.scene_path = path
        self.physics = physics
        self.robot: RobotSpec = load_robot_spec(robot)
        spec = mujoco.MjSpec.from_file(str(path))
        self.parts = [
            b.name
            for b in spec.bodies
            if b.name and any(j.type == mujoco.mjtJoint.mjJNT_FREE for j in b.joints)
        ]
        has_person = any(b.name == "person_hand" for b in spec.bodies)
        existing = {e.name for e in spec.equalities}
        for part in self.parts if has_person else []:
            if f"person_grasp_{part}" in existing:  # a scene may declare its welds itself
                continue
            spec.add_equality(
                name=f"person_grasp_{part}",
                type=mujoco.mjtEq.mjEQ_WELD,
                objtype=mujoco.mjtObj.mjOBJ_BODY,
                name1="person_hand",
                name2=part,
                active=0,
                solref=[0.005, 1.0],
            )
        try:
            self.model = spec.compile()
        except Exception as exc:
            raise SceneError(f"{path}: {exc}") from None
        self.data = mujoco.MjData(self.model)
        m = self.model
        self.control_period_s = float(control_period_s)
        self.substeps = max(1, round(self.control_period_s / m.opt.timestep))
        if abs(self.substeps * m.opt.timestep - self.control_period_s) > 1e-9:
            raise SceneError(
                f"control period {control_period_s} s is not a multiple of "
                f"the scene's timestep {m.opt.timestep} s"
            )
        self._index_robot()
        self.has_person = has_person
        self.places = [m.site(i).name for i in range(m.nsite) if m.site(i).name.startswith("place_")]
        self.person = PersonBody(person)
        self._person_welds = {p: m.equality(f"person_grasp_{p}").id for p in self.parts} if has_person else {}
        self._part_bodies = {p: m.body(p).id for p in self.parts}
        self._part_qpos = {p: m.jnt_qposadr[m.body_jntadr[bid]] for p, bid in self._part_bodies.items()}
        self._part_dofs = {p: m.jnt_dofadr[m.body_jntadr[bid]] for p, bid in self._part_bodies.items()}
        colliding = (m.geom_contype != 0) | (m.geom_conaffinity != 0)
        self._part_geoms = {
            p: np.flatnonzero((m.geom_bodyid == bid) & colliding) for p, bid in self._part_bodies.items()
        }
        self._friction0 = m.geom_friction.copy()  # make_slip changes these until the gripper opens
        self._priority0 = m.geom_priority.copy()
        self._workspace = self._table_bounds()
        self._planner = None
        self._site_ids: dict[str, int] = {}
        self._body_ids: dict[str, int] = {}
        self.recorder: Any = None
        self.viewer: Any = None
        self.tape: list | None = None
        self._scratch: mujoco.MjData | None = None
        self._pinched: set[int] = set()
        self._pinched_at = -1.0
        self.reset(0)

    # -- set-up --------------------------------------------------------------------------------
    def _index_robot(self) -> None:
        m, spec = self.model, self.robot
        try:
            joints = [m.joint(n).id for n in spec.arm_joints]
            actuators = [m.actuator(n).id for n in spec.arm_actuators]
            self.tool_site = m.site(spec.tool_site).id
            self.gripper_joints = [m.joint(n).id for n in spec.gripper_joints]
            self.gripper_actuators = [m.actuator(n).id for n in spec.gripper_actuators]
            self.pad_geoms = {m.geom(n).id for n in spec.gripper_pads}
        except KeyError as exc:
            raise SceneError(f"{self.scene_path}: the robot '{spec.name}' needs {exc} in the scene") from None
        self.arm_qpos = np.array([m.jnt_qposadr[j] for j in joints])
        self.arm_qvel = np.array([m.jnt_dofadr[j] for j in joints])
        self.arm_act = np.array(actuators)
        self.grip_qpos = np.array([m.jnt_qposadr[j] for j in self.gripper_joints])
        for a in self.gripper_actuators:  # the spec's finger force limit is the one that holds
            m.actuator_forcelimited[a] = 1
            m.actuator_forcerange[a] = (-spec.gripper_max_force, spec.gripper_max_force)
        self._arm_ctrl = _as_slice(self.arm_act)  # basic slices index faster in the control loop
        self._arm_qpos = _as_slice(self.arm_qpos)
        self._grip_ctrl_index = _as_slice(np.array(self.gripper_actuators))
        kp = m.actuator_gainprm[self.arm_act, 0]
        kv = -m.actuator_biasprm[self.arm_act, 2]
        self.kv_over_kp = kv / kp  # feed-forward of the reference velocity
        self.lower, self.upper = position_limits(m, spec)
        self.hand_body = m.site_bodyid[self.tool_site]
        self.robot_base = m.body(m.body_parentid[m.jnt_bodyid[joints[0]]]).name
        self.arm_bodies = set()
        for j in joints:
            self.arm_bodies.add(m.jnt_bodyid[j])
        for b in range(m.nbody):  # the hand and fingers hang below the last arm joint
            parent = b
            while parent > 0 and parent not in self.arm_bodies:
                parent = m.body_parentid[parent]
            if parent in self.arm_bodies:
                self.arm_bodies.add(b)
        self._arm_geom_mask = np.isin(m.geom_bodyid, list(self.arm_bodies))

    @property
    def planner(self) -> Any:
        """The motion planner of this world's robot (built on first use)."""
        if self._planner is None:
            from hrc.skills.motion import MotionPlanner  # the planner lives with the skills

            self._planner = MotionPlanner(self.robot)
        return self._planner

    def reset(self, seed: int) -> None:
        m, d = self.model, self.data
        mujoco.mj_resetData(m, d)
        d.qpos[self.arm_qpos] = self.robot.home
        d.qpos[self.grip_qpos] = self.robot.gripper_open
        d.ctrl[self.arm_act] = self.robot.home
        d.ctrl[self.gripper_actuators] = self.robot.gripper_open
        for eq in self._person_welds.values():
            d.eq_active[eq] = 0
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        self.follow(_Hold(self.robot.home.copy()))
        self.gripper_command = self.robot.gripper_open
        self.grip_ctrl = self.robot.gripper_open
        self.attached: str | None = None  # kinematic mode: the part moving with the hand
        self.attached_rel: np.ndarray | None = None
        self.person_attached_rel: dict[str, np.ndarray] = {}
        self.person.reset()
        self.person_task: PlaceTask | None = None
        self.offering: str | None = None
        m.geom_friction[:] = self._friction0  # deviations of the last episode are undone
        m.geom_priority[:] = self._priority0
        self._slips: dict[str, str] = {}  # part -> "armed" (the next grasp slips) or "slipping"
        mujoco.mj_kinematics(m, d)  # site positions, before they are read below
        if self.has_person:
            self.person_hand_mocap = m.body_mocapid[m.body("person_hand").id]
            d.mocap_pos[self.person_hand_mocap] = self.site_pos("person_rest")
            self._region, self._rest = self.site_pos("handover_region"), self.site_pos("person_rest")
        mujoco.mj_forward(m, d)
        self._pinched_at = -1.0
        self.tool_speed = 0.0
        self._last_tool = d.site_xpos[self.tool_site].copy()
        q = d.qpos[self._arm_qpos]
        self._q_low, self._q_high = q.copy(), q.copy()  # the range each arm joint has visited
        self.events: list[dict[str, Any]] = []

    # -- the clock -----------------------------------------------------------------------------
    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def advance(self) -> None:
        m, d = self.model, self.data
        if self.physics == "dynamic":
            ref, last, n = self._ref_ctrl, len(self._ref_ctrl) - 1, self.substeps
            ctrl, arm = d.ctrl, self._arm_ctrl
            delta = self.gripper_command - self.grip_ctrl
            if delta:  # the fingers' command moves at a set speed: slamming them shut knocks thin parts away
                grip_step = GRIPPER_SPEED * self.control_period_s
                self.grip_ctrl += max(-grip_step, min(grip_step, delta))
                ctrl[self._grip_ctrl_index] = self.grip_ctrl
            if self._ref_step >= last and self.tape is None:  # holding still: one call for all steps
                ctrl[arm] = ref[last]
                self._ref_step += n
                mujoco.mj_step(m, d, n)
            elif self.tape is None:
                step, first = mujoco.mj_step, self._ref_step
                rows = ref[first : first + n]  # the reference at each physics step
                for row in rows:
                    ctrl[arm] = row
                    step(m, d)
                rest = n - len(rows)  # steps past the trajectory's end hold its last point
                if rest > 0:
                    ctrl[arm] = ref[last]
                    step(m, d, rest)
                self._ref_step = first + n
            else:
                for _ in range(n):
                    ctrl[arm] = ref[min(self._ref_step, last)]
                    self._ref_step += 1
                    # what drives this step, to replay the physics alone
                    self.tape.append((ctrl.copy(), d.mocap_pos.copy(), d.eq_active.copy(), m.eq_data.copy()))
                    mujoco.mj_step(m, d)
        else:
            d.time += self.control_period_s
            q, qd, _ = self.trajectory.sample(d.time - self.traj_t0)
            d.qpos[self.arm_qpos] = q
            d.qvel[self.arm_qvel] = qd
            d.qpos[self.grip_qpos] = self.gripper_command
            mujoco.mj_kinematics(m, d)
            self._carry_kinematic()
        self._step_person()
        if self.physics == "kinematic":
            mujoco.mj_kinematics(m, d)
        self._monitor()
        if self.recorder is not None:
            self.recorder.capture(self)
        if self.viewer is not None:
            self.viewer.sync(self)

    def _monitor(self) -> None:
        d = self.data
        tool = d.site_xpos[self.tool_site]
        self.tool_speed = math.dist(tool, self._last_tool) / self.control_period_s
        self._last_tool = tool.copy()
        q = d.qpos[self._arm_qpos]
        np.minimum(self._q_low, q, out=self._q_low)
        np.maximum(self._q_high, q, out=self._q_high)

    @property
    def min_limit_margin(self) -> float:
        """The worst distance in rad of an arm joint to its position limit since the reset."""
        return float(np.minimum(self._q_low - self.lower, self.upper - self._q_high).min())

    # -- the robot -----------------------------------------------------------------------------
    def robot_q(self) -> np.ndarray:
        """The arm's measured joint positions."""
        return self.data.qpos[self.arm_qpos].copy()

    def reference_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The commanded (q, qd, qdd) now: where a new motion or a brake must start from."""
        q, qd, qdd = self.trajectory.sample(self.data.time - self.traj_t0)
        return np.array(q, dtype=float), np.array(qd, dtype=float), np.array(qdd, dtype=float)

    def follow(self, trajectory: Any) -> None:
        """Start following a joint trajectory (anything with ``duration`` and ``sample(t)``) now.

        The trajectory is sampled once here at every physics step (vectorised where it offers
        ``sample_many``), so the control loop only looks commands up.
        """
        self.trajectory = trajectory
        self.traj_t0 = float(self.data.time)
        dt = self.model.opt.timestep
        n = int(np.ceil(trajectory.duration / dt - 1e-9)) + 1
        times = np.minimum(np.arange(n) * dt, trajectory.duration)
        if hasattr(trajectory, "sample_many"):
            q, qd, _ = trajectory.sample_many(times)
        else:
            samples = [trajectory.sample(float(t)) for t in times]
            q, qd = np.array([x[0] for x in samples]), np.array([x[1] for x in samples])
        # ctrl = q_ref + kv/kp * qd_ref makes the position actuators a PD tracker of the reference
        self._ref_ctrl = np.atleast_2d(q) + self.kv_over_kp * np.atleast_2d(qd)
        self._ref_step = 0

    def hold(self) -> None:
        """Hold the current commanded configuration."""
        q, _, _ = self.reference_state()
        self.follow(_Hold(q))

    def motion_done(self) -> bool:
        return self.data.time - self.traj_t0 >= self.trajectory.duration - 1e-9

    def motion_time_left(self) -> float:
        return max(0.0, self.trajectory.duration - (self.data.time - self.traj_t0))

    def tool_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """Position and rotation matrix of the tool frame."""
        d = self.data
        return d.site_xpos[self.tool_site].copy(), d.site_xmat[self.tool_site].reshape(3, 3).copy()

    def set_gripper(self, opening: float) -> None:
        """Command the finger joints (``robot.gripper_open`` to open, ``gripper_closed`` to close)."""
        self.gripper_command = float(opening)
        closing = opening <= self.robot.gripper_closed + 1e-9
        if self._slips and self.physics == "dynamic":
            self._slip_on_grip(closing)
        if self.physics == "kinematic":
            if closing:
                self._attach_kinematic()
            else:
                self.attached = None

    def gripper_opening(self) -> float:
        """The measured finger joint position (mean of the fingers)."""
        return float(np.mean(self.data.qpos[self.grip_qpos]))

    # -- the pan-tilt head ---------------------------------------------------------------------
    @property
    def has_head(self) -> bool:
        return (
            self.has_site("head_gaze")
            and mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_ACTUATOR, "head_pan") >= 0
        )

    def set_head(self, pan: float, tilt: float) -> None:
        """Command the head's pan and tilt (rad); in kinematic mode the head is there at once."""
        d = self.data
        d.ctrl[self.model.actuator("head_pan").id] = pan
        d.ctrl[self.model.actuator("head_tilt").id] = tilt
        if self.physics == "kinematic":
            d.qpos[self.model.joint("head_pan").qposadr[0]] = pan
            d.qpos[self.model.joint("head_tilt").qposadr[0]] = tilt
            mujoco.mj_kinematics(self.model, d)

    def head_angles(self) -> tuple[float, float]:
        d = self.data
        return float(d.joint("head_pan").qpos[0]), float(d.joint("head_tilt").qpos[0])

    def head_gaze(self) -> tuple[np.ndarray, np.ndarray]:
        """Origin and unit axis (the site's x axis) of the head's gaze."""
        pos, rot = self.site_pose("head_gaze")
        return pos, rot[:, 0]

    # -- lookups -------------------------------------------------------------------------------
    def has_site(self, name: str) -> bool:
        return mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_SITE, name) >= 0

    def has_body(self, name: str) -> bool:
        return mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, name) >= 0

    def _site_id(self, name: str) -> int:
        sid = self._site_ids.get(name)
        if sid is None:
            sid = self._site_ids[name] = self.model.site(name).id
        return sid

    def _body_id(self, name: str) -> int:
        bid = self._body_ids.get(name)
        if bid is None:
            bid = self._body_ids[name] = self.model.body(name).id
        return bid

    def site_pos(self, name: str) -> np.ndarray:
        return self.data.site_xpos[self._site_id(name)].copy()

    def site_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        sid = self._site_id(name)
        return self.data.site_xpos[sid].copy(), self.data.site_xmat[sid].reshape(3, 3).copy()

    def body_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        bid = self._body_id(name)
        return self.data.xpos[bid].copy(), self.data.xmat[bid].reshape(3, 3).copy()

    def part_pos(self, part: str) -> np.ndarray:
        return self.data.xpos[self._part_bodies[part]].copy()

    def start_pos(self, part: str) -> np.ndarray:
        """Where the part's origin rests at the start of an episode (the scene's pose of it)."""
        adr = self._part_qpos[part]
        return self.model.qpos0[adr : adr + 3].copy()

    def rest_height(self, part: str) -> float:
        """Height of the part's origin above its support when it rests as at the start (m)."""
        return float(self.model.qpos0[self._part_qpos[part] + 2])

    def scratch_data(self) -> mujoco.MjData:
        """A second MjData of this model, for what-if kinematics that must not touch the simulation."""
        if self._scratch is None:
            self._scratch = mujoco.MjData(self.model)
        return self._scratch

    def person_hand_pos(self) -> np.ndarray:
        """Where the person's palm is."""
        return self.data.xpos[self._body_id("person_hand")].copy()

    def grasp_point(self, part: str) -> np.ndarray:
        """The part's ``<part>_grasp`` site, or its body origin."""
        name = f"{part}_grasp"
        return self.site_pos(name) if self.has_site(name) else self.part_pos(part)

    def frame(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """The pose of a site, else a body, by name."""
        if self.has_site(name):
            return self.site_pose(name)
        if self.has_body(name):
            return self.body_pose(name)
        raise KeyError(name)

    # -- what the physics says -----------------------------------------------------------------
    def part_contacts(self, part: str) -> set[int]:
        """Ids of the geoms touching the part."""
        d = self.data
        if d.ncon == 0:
            return set()
        g1, g2 = d.contact.geom1, d.contact.geom2
        body = self._part_bodies[part]
        b1, b2 = self.model.geom_bodyid[g1] == body, self.model.geom_bodyid[g2] == body
        return {int(g) for g in g2[b1]} | {int(g) for g in g1[b2]}

    def in_gripper(self, part: str) -> bool:
        """The part is held between the finger pads (both pads touch it; kinematic: attached)."""
        if self.physics == "kinematic":
            return self.attached == part
        return self._part_bodies[part] in self._pinched_bodies()

    def _pinched_bodies(self) -> set[int]:
        """Bodies that every finger pad touches now (computed once per physics state)."""
        d = self.data
        if self._pinched_at == d.time:
            return self._pinched
        pinched: set[int] | None = None
        if d.ncon:
            geoms = d.contact.geom
            bodies = self.model.geom_bodyid[geoms]
            for pad in self.pad_geoms:
                touching = set(bodies[geoms[:, 1] == pad, 0].tolist()) | set(
                    bodies[geoms[:, 0] == pad, 1].tolist()
                )
                pinched = touching if pinched is None else pinched & touching
        self._pinched, self._pinched_at = pinched or set(), d.time
        return self._pinched

    def in_person_hand(self, part: str) -> bool:
        """The person holds the part (welded to the palm, and the palm is at it)."""
        if not self.has_person:
            return False
        if self.physics == "kinematic":
            return part in self.person_attached_rel
        if not self.data.eq_active[self._person_welds[part]]:
            return False
        hand = self.data.xpos[self._body_id("person_hand")]
        return float(np.linalg.norm(self.part_pos(part) - hand)) < 0.15

    def on_place(self, part: str, place: str, tolerance: float = 0.01) -> bool:
        """The part rests within ``tolerance`` (horizontally) of a place, not held by anyone."""
        if self.in_gripper(part) or self.in_person_hand(part):
            return False
        offset = self.part_pos(part)[:2] - self.site_pos(place)[:2]
        return float(np.linalg.norm(offset)) <= tolerance

    def robot_collisions(self, allowed: set[str] = frozenset()) -> list[str]:
        """Names of the bodies the arm touches, other than the parts in ``allowed``."""
        m, d = self.model, self.data
        if d.ncon == 0:
            return []
        geoms = d.contact.geom  # (ncon, 2)
        arm = self._arm_geom_mask[geoms]
        mixed = arm[:, 0] != arm[:, 1]
        if not mixed.any():  # the usual case: nothing touches the arm but itself
            return []
        pairs, arm = geoms[mixed], arm[mixed]
        others = m.geom_bodyid[np.where(arm[:, 0], pairs[:, 1], pairs[:, 0])]
        allowed_bodies = {self._part_bodies[p] for p in allowed if p in self._part_bodies}
        return [m.body(int(b)).name or f"body {int(b)}" for b in others if int(b) not in allowed_bodies]

    # -- the person ----------------------------------------------------------------------------
    def offer(self, part: str | None) -> None:
        """The robot presents ``part`` to the person (None: it presents nothing any more).

        The person reaches only for a part that is presented, held in the gripper near the
        handover region and nearly still — a robot passing by with a part is not offering it.
        """
        self.offering = part

    def _offered(self) -> tuple[str | None, np.ndarray | None]:
        """The part the robot holds out to the person, if it does."""
        if not self.has_person or self.offering is None:
            return None, None
        if self.tool_speed > self.person.params.offer_speed:
            return None, None
        near = math.dist(self.data.site_xpos[self.tool_site], self._region) <= self.person.params.offer_radius
        if not near:
            return None, None
        part = self.offering
        if self.in_gripper(part) and not self.in_person_hand(part):
            return part, self.grasp_point(part)
        return None, None

    def _step_person(self) -> None:
        if not self.has_person:
            return
        d = self.data
        if self.person_task is not None:  # one thing at a time: a handover waits for the task
            self._step_person_task()
            return
        person = self.person
        if (
            person.state == "rest"
            and not person.wanting
            and person.holding is None
            and person.rest_since is None
        ):
            if np.array_equal(d.mocap_pos[self.person_hand_mocap], self._rest):
                return  # at rest with nothing to do: nothing moves
        part, at = self._offered()
        hand, event = person.step(
            d.time,
            self.control_period_s,
            d.mocap_pos[self.person_hand_mocap].copy(),
            self._region,
            self._rest,
            part,
            at,
        )
        d.mocap_pos[self.person_hand_mocap] = hand
        if event is None:
            return
        kind, which = event
        if kind == "take":
            self._person_take(which)
        elif kind == "put_down":
            self._person_put_down(which)
        self.events.append({"event": "person", "action": kind, "part": which})

    def _person_take(self, part: str) -> None:
        m, d = self.model, self.data
        hand = m.body("person_hand").id
        T_hand = _pose(d.xpos[hand], d.xmat[hand])
        T_part = _pose(d.xpos[self._part_bodies[part]], d.xmat[self._part_bodies[part]])
        self._weld_to_hand(part, T_hand, T_part)

    def _weld_to_hand(self, part: str, T_hand: np.ndarray, T_part: np.ndarray | None = None) -> None:
        """The part moves with the person's hand (at ``T_hand``) from now on, where it is now."""
        m, d = self.model, self.data
        if T_part is None:
            bid = self._part_bodies[part]
            T_part = _pose(d.xpos[bid], d.xmat[bid])
        rel = np.linalg.inv(T_hand) @ T_part
        if self.physics == "kinematic":
            self.person_attached_rel[part] = rel
            return
        eq = self._person_welds[part]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, rel[:3, :3].flatten())
        m.eq_data[eq, 0:3] = 0.0
        m.eq_data[eq, 3:6] = rel[:3, 3]
        m.eq_data[eq, 6:10] = quat
        d.eq_active[eq] = 1

    def _person_put_down(self, part: str) -> None:
        if self.physics == "kinematic":  # no gravity here: the part is set down on the table
            rel = self.person_attached_rel.pop(part, None)
            if rel is not None:
                adr = self._part_qpos[part]
                self.data.qpos[adr + 2] = self.model.qpos0[adr + 2]
            return
        self.data.eq_active[self._person_welds[part]] = 0

    def set_participant(self, participant: Any) -> None:
        """Move the person's hand as the participant's profile says (reach speed, reaction time)."""
        body = getattr(getattr(participant, "profile", None), "body", None)
        if body is not None:  # the profile's values over the defaults
            self.person.params = PersonParams(**body)

    def person_pick_place(self, part: str, place: str) -> None:
        """The person puts ``part`` onto ``place`` with their hand (e.g. the heavy base into the box).

        Starts a scripted motion of the hand (:class:`hrc.scenes.person.PlaceTask`) that runs on the
        world's clock: the palm comes onto the part's top, takes it (the weld ``person_grasp_<part>``
        as in a handover; kinematic mode: the part moves with the hand), lifts and carries it
        above the place, lowers it until its bottom is 2 mm above the place, lets go (it settles
        on the place, as the robot's ``place`` sets parts down) and goes back to rest, at the
        person's reach speed (``PersonParams``). :meth:`person_busy` is True until the hand is
        back at rest. While the task runs, the handover behaviour waits: a part the person is
        asked for is fetched after it. Raises ``ValueError`` if the part or place is unknown, the
        part is held by the robot or the person, or the hand is busy (a task or a handover).
        """
        self._require_part(part)
        if not self.has_person:
            raise ValueError(f"{self.scene_path.name} has no person")
        if not self.has_site(place):
            raise ValueError(f"no place '{place}' in the scene (places: {', '.join(self.places)})")
        person = self.person
        if self.person_task is not None or person.state != "rest" or person.holding is not None:
            raise ValueError(f"the person's hand is busy; cannot pick and place '{part}' now")
        if self.in_gripper(part) or self.in_person_hand(part):
            raise ValueError(f"'{part}' is held; the person takes only a part that lies somewhere")
        m = self.model
        palm = (
            m.geom("person_palm").size[2]
            if mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "person_palm") >= 0
            else 0.0
        )
        body = self.part_pos(part)
        take_at = np.array([body[0], body[1], self._part_top(part) + palm])
        put_body = self.site_pos(place) + np.array([0.0, 0.0, self.rest_height(part) + 0.002])
        put_at = put_body + (take_at - body)  # the part keeps its place in the hand
        self.person_task = PlaceTask(part, take_at, put_at, self._rest, person.params, place=place)
        self.events.append({"event": "person", "action": "pick_place", "part": part, "place": place})

    def person_busy(self) -> bool:
        """The person's hand is still doing a :meth:`person_pick_place` task."""
        return self.person_task is not None

    def _step_person_task(self) -> None:
        task, d = self.person_task, self.data
        assert task is not None
        hand, event = task.step(self.control_period_s, d.mocap_pos[self.person_hand_mocap].copy())
        d.mocap_pos[self.person_hand_mocap] = hand
        if event == "take":
            self._weld_to_hand(task.part, _pose(hand, self._mocap_mat()))
        elif event == "place":
            self._person_release(task.part, task.place)
        if event is not None:
            entry = {"event": "person", "action": event, "part": task.part}
            if event == "place":
                entry["place"] = task.place
            self.events.append(entry)
        if task.done:
            self.person_task = None

    def _mocap_mat(self) -> np.ndarray:
        mat = np.zeros(9)
        mujoco.mju_quat2Mat(mat, self.data.mocap_quat[self.person_hand_mocap])
        return mat.reshape(3, 3)

    def _person_release(self, part: str, place: str | None) -> None:
        """The person lets go of a part above a place: it settles there."""
        if self.physics == "kinematic":  # no gravity: the part is set on the place
            rel = self.person_attached_rel.pop(part, None)
            if rel is not None:
                T = _pose(self.data.mocap_pos[self.person_hand_mocap], self._mocap_mat()) @ rel
                self._set_part_pose(part, T)
                if place is not None:
                    adr = self._part_qpos[part]
                    self.data.qpos[adr + 2] = self.site_pos(place)[2] + self.rest_height(part)
            return
        self.data.eq_active[self._person_welds[part]] = 0

    def _part_top(self, part: str) -> float:
        """The height of the part's highest point (from its colliding geoms' bounding boxes)."""
        top = float(self._part_box(part)[1][2])
        return top if np.isfinite(top) else float(self.part_pos(part)[2])

    # -- deviations ----------------------------------------------------------------------------
    def displace(self, part: str, place: str) -> None:
        """Move a resting part at once onto a place (e.g. ``place_out_of_reach``), at rest.

        The part keeps its orientation; its origin goes to the place's height plus its rest
        height, so that it rests on the place as it rested on the table at the start. If another
        part already lies there (two parts moved out of reach), it goes beside it instead, along
        y, where its footprint keeps 1 cm from every other part. Adds a ``deviation`` event of
        kind ``out_of_reach`` (to ``place_out_of_reach``) or ``displaced``. Raises ``ValueError``
        for an unknown part or place, or a part that someone holds.
        """
        self._require_loose(part)
        if not self.has_site(place):
            raise ValueError(f"no place '{place}' in the scene (places: {', '.join(self.places)})")
        to = self._free_spot(part, self.site_pos(place) + np.array([0.0, 0.0, self.rest_height(part)]))
        self._teleport(part, to)
        kind = "out_of_reach" if place == "place_out_of_reach" else "displaced"
        self.events.append({"event": "deviation", "kind": kind, "part": part, "place": place})

    def take_away(self, part: str) -> None:
        """The part leaves the workspace: someone takes it away (a resting part only).

        It is put down on the floor behind the person (x = 1.75 m, each part at its own y, so
        that taken parts do not touch), where it rests under gravity like any part: nothing
        needs to hold it, and :meth:`part_present` is False for it. ``reset`` brings it back.
        Adds a ``deviation`` event of kind ``taken``. Raises ``ValueError`` for an unknown part
        or a part that someone holds.
        """
        self._require_loose(part)
        m = self.model
        floor = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        if floor < 0:
            raise SceneError(
                f"{self.scene_path.name}: take_away puts parts on the geom 'floor', which is missing"
            )
        y = STORAGE_Y0 + STORAGE_DY * self.parts.index(part)
        self._teleport(part, np.array([STORAGE_X, y, m.geom_pos[floor][2] + self.rest_height(part)]))
        self.events.append({"event": "deviation", "kind": "taken", "part": part})

    def can_reach(self, part: str, approach: float = 0.10) -> bool:
        """Whether the robot could pick ``part`` now: IK finds the tool pointing down at the part's
        grasp point and ``approach`` above it (the pick skill's two poses), from the arm's pose."""
        from hrc.skills.motion import MotionError  # the world's planner is the skills' own
        from hrc.skills.poses import top_down

        planner = self.planner
        grasp = self.grasp_point(part)
        rot = top_down(0.0, self.robot.approach_axis)
        try:
            for height in (approach, 0.0):
                planner.ik.solve(grasp + np.array([0.0, 0.0, height]), rot, self.robot_q())
        except MotionError:
            return False
        return True

    def part_present(self, part: str) -> bool:
        """The part is in the workspace: held by the robot or the person, or on (or above) the table.

        False for a part taken away (or fallen off the table). In a scene without a geom
        ``table``, every part is present.
        """
        if self.in_gripper(part) or self.in_person_hand(part):
            return True
        if self._workspace is None:
            return True
        (x0, y0), (x1, y1), top = self._workspace
        x, y, z = self.part_pos(part)
        return bool(x0 <= x <= x1 and y0 <= y <= y1 and z >= top - 0.02)

    def make_slip(self, part: str) -> None:
        """The next grasp of the part slips (once); a later grasp holds again.

        Dynamic mode, physically: when the fingers next close on the part (the tool within
        2.5 cm of its grasp point), its colliding geoms get a near-zero friction, with a
        contact priority above the finger pads' so that it is the part's friction that counts;
        the fingers squeeze it but cannot hold it up, so ``pick`` finds ``grasp_missed`` or
        ``grasp_lost`` itself. The friction is restored when the gripper is next commanded open.
        Kinematic mode: the next attach of the part is refused, so the fingers close on nothing
        (``grasp_missed``). Adds a ``deviation`` event of kind ``slip``.
        """
        self._require_part(part)
        if self._slips.get(part) == "slipping":  # a grasp slipping now: the next one slips again
            self._slip_on_grip(closing=False)
        self._slips[part] = "armed"
        self.events.append({"event": "deviation", "kind": "slip", "part": part})

    def _slip_on_grip(self, closing: bool) -> None:
        m = self.model
        tool = self.data.site_xpos[self.tool_site]
        for part, state in list(self._slips.items()):
            geoms = self._part_geoms[part]
            if closing and state == "armed":
                if float(np.linalg.norm(self.grasp_point(part) - tool)) < GRASP_RADIUS:
                    m.geom_friction[geoms] = SLIP_FRICTION
                    m.geom_priority[geoms] = SLIP_PRIORITY
                    self._slips[part] = "slipping"
            elif not closing and state == "slipping":
                m.geom_friction[geoms] = self._friction0[geoms]
                m.geom_priority[geoms] = self._priority0[geoms]
                del self._slips[part]

    def _require_part(self, part: str) -> None:
        if part not in self._part_bodies:
            raise ValueError(f"no part '{part}' in the scene (parts: {', '.join(self.parts)})")

    def _require_loose(self, part: str) -> None:
        self._require_part(part)
        if self.in_gripper(part) or self.in_person_hand(part):
            raise ValueError(f"'{part}' is held; only a part that lies somewhere can be moved")
        if self.person_task is not None and self.person_task.part == part:
            raise ValueError(f"the person is placing '{part}'")

    def _part_box(self, part: str) -> tuple[np.ndarray, np.ndarray]:
        """The world-aligned bounding box (low and high corners) of the part's colliding geoms."""
        m, d = self.model, self.data
        lo, hi = np.full(3, np.inf), np.full(3, -np.inf)
        for g in self._part_geoms[part]:
            rot = d.geom_xmat[g].reshape(3, 3)
            centre = d.geom_xpos[g] + rot @ m.geom_aabb[g][:3]
            half = np.abs(rot) @ m.geom_aabb[g][3:]
            lo, hi = np.minimum(lo, centre - half), np.maximum(hi, centre + half)
        return lo, hi

    def _free_spot(self, part: str, pos: np.ndarray, clearance: float = 0.01) -> np.ndarray:
        """``pos`` for the part's origin, or the nearest spot beside it along y (±1, ±2, ... part
        widths) where the part's footprint keeps ``clearance`` from every other part's."""
        lo, hi = self._part_box(part)
        origin = self.part_pos(part)
        lo, hi = lo - origin, hi - origin  # the footprint about the origin, orientation kept
        others = [self._part_box(p) for p in self.parts if p != part]
        step = float(hi[1] - lo[1]) + 2 * clearance
        for k in range(13):
            candidate = pos + np.array([0.0, step * ((k + 1) // 2) * (1 if k % 2 else -1), 0.0])
            a_lo, a_hi = candidate + lo - clearance, candidate + hi + clearance
            if not any(np.all(a_lo[:2] < o_hi[:2]) and np.all(o_lo[:2] < a_hi[:2]) for o_lo, o_hi in others):
                return candidate
        return pos

    def _teleport(self, part: str, pos: np.ndarray) -> None:
        """Put a part's origin at ``pos``, keeping its orientation, at rest."""
        m, d = self.model, self.data
        adr, dof = self._part_qpos[part], self._part_dofs[part]
        d.qpos[adr : adr + 3] = pos
        d.qvel[dof : dof + 6] = 0.0
        if self.physics == "dynamic":
            mujoco.mj_forward(m, d)  # contacts and positions of the new state, for what is asked next
        else:
            mujoco.mj_kinematics(m, d)
        self._pinched_at = -1.0

    def _table_bounds(self) -> tuple[tuple[float, float], tuple[float, float], float] | None:
        """The table's footprint (x and y ranges) and top height, from the geom ``table``."""
        m = self.model
        g = mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "table")
        if g < 0:
            return None
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, m.geom_quat[g])
        rot = rot.reshape(3, 3)  # a static geom of the world body: its frame is its pos and quat
        centre = m.geom_pos[g] + rot @ m.geom_aabb[g][:3]
        half = np.abs(rot) @ m.geom_aabb[g][3:]
        lo, hi = centre - half, centre + half
        return (float(lo[0]), float(lo[1])), (float(hi[0]), float(hi[1])), float(hi[2])

    # -- kinematic mode ------------------------------------------------------------------------
    def _attach_kinematic(self) -> None:
        d = self.data
        tool = d.site_xpos[self.tool_site]
        best, best_dist = None, GRASP_RADIUS  # a part whose grasp point is between the fingers
        for part in self.parts:
            if part in self.person_attached_rel:
                continue
            dist = float(np.linalg.norm(self.grasp_point(part) - tool))
            if dist < best_dist:
                best, best_dist = part, dist
        if best is not None and self._slips.pop(best, None) is not None:
            best = None  # make_slip: this grasp slips, the fingers close on nothing
        self.attached = best
        if best is not None:
            T_hand = _pose(d.xpos[self.hand_body], d.xmat[self.hand_body])
            bid = self._part_bodies[best]
            self.attached_rel = np.linalg.inv(T_hand) @ _pose(d.xpos[bid], d.xmat[bid])

    def _set_part_pose(self, part: str, T: np.ndarray) -> None:
        adr = self._part_qpos[part]
        quat = np.zeros(4)
        mujoco.mju_mat2Quat(quat, T[:3, :3].flatten())
        self.data.qpos[adr : adr + 3] = T[:3, 3]
        self.data.qpos[adr + 3 : adr + 7] = quat

    def _carry_kinematic(self) -> None:
        d = self.data
        if self.attached is not None and self.attached_rel is not None:
            T_hand = _pose(d.xpos[self.hand_body], d.xmat[self.hand_body])
            self._set_part_pose(self.attached, T_hand @ self.attached_rel)
        if self.person_attached_rel:
            hand = self.model.body("person_hand").id
            T = _pose(d.mocap_pos[self.person_hand_mocap], d.xmat[hand])
            for part, rel in self.person_attached_rel.items():
                self._set_part_pose(part, T @ rel)

    def pop_events(self) -> list[dict[str, Any]]:
        events, self.events = self.events, []
        return events

    # -- watching ------------------------------------------------------------------------------
    def record_video(self, path: str | Path, fps: int = 30, camera: str = "overview") -> None:
        """Render every run of this world offscreen into an mp4 at ``path``."""
        from .video import VideoError, VideoRecorder

        try:
            self.recorder = VideoRecorder(self, path, fps=fps, camera=camera)
        except VideoError as exc:
            raise SceneError(str(exc)) from None

    def open_viewer(self) -> None:
        """Show the run in MuJoCo's viewer, paced to real time."""
        from .video import VideoError, Viewer

        try:
            self.viewer = Viewer(self)
        except VideoError as exc:
            raise SceneError(str(exc)) from None

    # -- reporting -----------------------------------------------------------------------------
    def describe(self) -> dict[str, Any]:
        return {
            "world": "MujocoWorld",
            "scene": self.scene_path.stem,
            "robot": self.robot.name,
            "physics": self.physics,
            "control_period_s": self.control_period_s,
            "timestep_s": float(self.model.opt.timestep),
        }

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self.viewer is not None:
            self.viewer.close()
            self.viewer = None


def open_world(
    scene: str, physics: str = "dynamic", control_period_s: float = 0.02, **options: Any
) -> MujocoWorld:
    """The world factory that ``hrc run`` finds through the ``hrc_orchestrator.worlds`` entry point."""
    return MujocoWorld(scene, physics=physics, control_period_s=control_period_s, **options)
