"""The MuJoCo world: a scene, the robot's trajectory controller, the person's hand, and what
the physics says about parts.

Implements :class:`orchestrator.world.World`. Every control period it steps physics (e.g. 10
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
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from orchestrator.world import World

from .person import PersonBody, PersonParams
from .robot import RobotSpec, load_robot_spec, position_limits

SCENES_DIR = Path(__file__).resolve().parent
PHYSICS_MODES = ("dynamic", "kinematic")
GRIPPER_SPEED = 0.1  # m/s of each finger's commanded position


class SceneError(ValueError):
    """A scene could not be loaded or lacks what the world needs (named in the message)."""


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
            from skills.motion import MotionPlanner  # the planner lives with the skills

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
        self.offering: str | None = None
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
        if self.physics == "kinematic":
            if opening <= self.robot.gripper_closed + 1e-9:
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
        hand, event = self.person.step(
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
        if body is not None:
            self.person.params = body

    # -- kinematic mode ------------------------------------------------------------------------
    def _attach_kinematic(self) -> None:
        d = self.data
        tool = d.site_xpos[self.tool_site]
        best, best_dist = None, 0.025  # a part whose grasp point is between the fingers
        for part in self.parts:
            if part in self.person_attached_rel:
                continue
            dist = float(np.linalg.norm(self.grasp_point(part) - tool))
            if dist < best_dist:
                best, best_dist = part, dist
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
