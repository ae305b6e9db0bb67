"""The MuJoCo world: a scene with a robot and a simulated person, on a simulated clock.

It satisfies the runner's world (``time_s``, ``reset``, ``advance``, ``pop_events``,
``describe``, ``close``) and the skills' :class:`~hrc.skills.world.RobotWorld` protocol, as a
thin facade over parts that each do one thing::

    world = MujocoWorld("workcell_demo")          # a shipped scene by name, or a path
    world.reset(seed=0)
    world.follow(planner_for(world.robot).to_joints(world.robot_q(), q_goal, speed=0.5).trajectory)
    while not world.motion_done():
        world.advance()
    world.in_gripper("block_red"), world.on_place("block_red", "place_a")

| part | module | does |
|---|---|---|
| :class:`SceneModel` | ``scene_model`` | compiles the MJCF, adds the person's welds, indexes the parts |
| :class:`RobotIndex` | ``robot_index`` | finds the robot's joints, actuators, tool and pads in the model |
| :class:`TrajectoryController` | ``controller`` | the joint trajectory the arm follows |
| :class:`Fingers` | ``fingers`` | the gripper's command and opening |
| :class:`Head` | ``head`` | the pan-tilt head, and where to point it |
| :class:`Face` | ``face`` | the face on the head, and its expression |
| :class:`Lookups` | ``lookups`` | sites, bodies, parts by name |
| :class:`Contacts` | ``contacts`` | what touches what |
| :class:`PersonHand` | ``person_hand`` | the person's hand in handovers |
| :class:`PersonArm` | ``person_arm`` | the person's arms, following the hand (IK on the human model) |
| :class:`PersonTasks` | ``person_tasks`` | the person's scripted steps |
| :class:`PersonShare` | ``person_blocks`` | the person's share of the Jenga tower (hand tasks with a block) |
| :class:`Deviations` | ``deviations`` | the eIRL deviations (moved, taken, slipping parts) |
| :class:`Slips` | ``slips`` | slipping grasps |
| :class:`ArmMonitor` | ``monitor`` | the tool's speed, the joints' margins |
| :class:`SafetyMonitor` | ``safety`` | the safety figures (ISO/TS 15066 SSM), the scene's speed rule |
| :class:`DynamicPhysics` | ``dynamic`` | the backend of contact physics |
| :class:`KinematicPhysics` | ``kinematic`` | the backend of kinematics alone |

Every control period it steps the backend (dynamic: e.g. 10 steps of 2 ms of contact physics
while the position actuators track the trajectory; kinematic: the arm exactly on its trajectory,
held parts carried rigidly — for long learning runs), then moves the person's hand.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from hrc.errors import SceneError
from hrc.skills.motion.robot_spec import RobotSpec

from .catalog import SCENES_DIR, find_scene, shipped_scenes
from .contacts import Contacts
from .controller import Hold, JointTrajectory, TrajectoryController
from .deviations import Deviations
from .dynamic import DynamicPhysics
from .face import Face
from .fingers import Fingers
from .head import Head
from .kinematic import KinematicPhysics
from .lookups import Lookups, Pose
from .monitor import ArmMonitor
from .person import PersonBody, PersonParams
from .person_arm import PersonArm
from .person_hand import PersonHand
from .person_tasks import PersonTasks
from .physics import Physics, WorldParts
from .robot import load_robot_spec
from .safety import SafetyMonitor
from .scene_model import SceneModel
from .scene_names import DEFAULT_ROBOT, robot_slot
from .slips import Slips
from .ssm import SsmParams
from .video import VideoError, VideoRecorder, VideoSettings, Viewer  # imageio, the viewer: on use

#: The physics backends by the name ``physics=`` takes.
BACKENDS: dict[str, type[Physics]] = {"dynamic": DynamicPhysics, "kinematic": KinematicPhysics}
PHYSICS_MODES = tuple(BACKENDS)

__all__ = ["BACKENDS", "SCENES_DIR", "MujocoWorld", "find_scene", "open_world", "shipped_scenes"]


class MujocoWorld:
    """A MuJoCo scene with a robot (from its spec) and a simulated person's hand."""

    def __init__(
        self,
        scene: str | Path = "workcell_demo",
        robot: str | Path | None = None,
        physics: str = "dynamic",
        control_period_s: float = 0.02,
        person: PersonParams | None = None,
    ):
        if physics not in BACKENDS:
            raise SceneError(f"physics must be one of {PHYSICS_MODES}, got {physics!r}")
        path = find_scene(scene)
        if not path.is_file():
            raise SceneError(
                f"scene '{scene}' not found (looked for {path}); "
                f"shipped scenes: {', '.join(shipped_scenes())}"
            )
        self.scene_path = path
        self.physics = physics
        slot = robot_slot(path)
        self.robot: RobotSpec = load_robot_spec(robot or (slot[1] if slot else DEFAULT_ROBOT))
        self.scene = SceneModel(path, self.robot)
        self.model, self.data = self.scene.model, self.scene.data
        timestep = self.model.opt.timestep
        self.control_period_s = float(control_period_s)
        self.substeps = max(1, round(self.control_period_s / timestep))
        if abs(self.substeps * timestep - self.control_period_s) > 1e-9:
            raise SceneError(
                f"control period {control_period_s} s is not a multiple of the scene's timestep {timestep} s"
            )
        index = self.scene.robot
        self.arm_qpos, self.arm_act, self.robot_base = index.arm_qpos, index.arm_act, index.base
        self.parts, self.places, self.has_person = self.scene.parts, self.scene.places, self.scene.has_person
        self.lookups = Lookups(self.scene)
        self.controller = TrajectoryController(self.model, self.data, index)
        self.fingers = Fingers(self.data, index)
        self.slips = Slips(self.scene)
        self.contacts = Contacts(self.scene)
        self.head = Head(self.lookups)
        self.face = Face(self.lookups)
        self._face_until: float | None = None
        parts = WorldParts(
            self.scene, self.lookups, self.controller, self.fingers, self.slips, self.contacts, self.head,
            self.control_period_s, self.substeps,
        )  # fmt: skip
        self.backend: Physics = BACKENDS[physics](parts)
        self.monitor = ArmMonitor(self.data, index, self.control_period_s)
        #: The scene's speed-and-separation parameters and rule (its ``hrc_ssm_*`` numerics).
        self.ssm = SsmParams.from_model(self.model, str(path))
        self.safety = SafetyMonitor(
            self.scene, self.controller, self.monitor, self.control_period_s, self.ssm
        )
        self.hand = PersonHand(self.lookups, self.backend, self.monitor, person, self.control_period_s)
        self.arm = PersonArm(self.scene)
        self.tasks = PersonTasks(self.hand)
        self.deviations = Deviations(
            self.lookups, self.backend, self.slips, self.contacts, self._held, self.tasks_busy_with
        )
        self._workspace = self.lookups.table_bounds()
        self.recorder: VideoRecorder | None = None
        self.viewer: Viewer | None = None
        self.events: list[dict[str, Any]] = []
        self.reset(0)

    # -- the clock -----------------------------------------------------------------------------
    def reset(self, seed: int) -> None:
        m, d, robot = self.model, self.data, self.robot
        mujoco.mj_resetData(m, d)
        if robot.rest:  # the robot's other joints (a free arm) where its spec keeps them
            for name, value in robot.rest:
                d.qpos[m.joint(name).qposadr[0]] = value
            for a in range(m.nu):
                joint = m.actuator_trnid[a, 0]
                for name, value in robot.rest:
                    if m.actuator_trntype[a] == mujoco.mjtTrn.mjTRN_JOINT and m.joint(name).id == joint:
                        d.ctrl[a] = value
        index = self.scene.robot
        d.qpos[index.arm_qpos] = robot.home
        d.qpos[index.grip_qpos] = robot.gripper_open
        d.ctrl[index.arm_act] = robot.home
        d.ctrl[index.gripper_actuators] = robot.gripper_open
        self.rng = np.random.default_rng(seed)
        self.seed = seed
        self.controller.follow(Hold(robot.home.copy()))
        self.fingers.reset()
        self.backend.reset()
        self.tasks.reset()
        self.slips.reset()
        mujoco.mj_kinematics(m, d)  # site positions, before the person's hand is put at rest
        self.hand.reset()
        self.arm.reset()
        mujoco.mj_forward(m, d)
        self.contacts.forget()
        self.monitor.reset()
        self.safety.reset()
        self.face.show("neutral")
        self._face_until = None
        self.events = []

    @property
    def time_s(self) -> float:
        return float(self.data.time)

    def advance(self) -> None:
        """One control period: the robot (the backend), then the person's hand, then measuring."""
        self.backend.step()
        if self.has_person:
            if self.tasks.task is not None:  # one thing at a time: a handover waits for the task
                self.tasks.step(self.events)
            else:
                self.hand.step(self.events)
            self.arm.follow()  # the arms follow the hand (the body's frames, for the next step)
        self.backend.after_person()
        self.monitor.measure()
        self.safety.measure()
        if self._face_until is not None and self.time_s >= self._face_until - 1e-9:
            self._face_until = None
            self.face.show("neutral")
            self.events.append({"event": "face", "expression": "neutral", "because": "held"})
        if self.recorder is not None:
            self.recorder.capture(self)
        if self.viewer is not None:
            self.viewer.sync(self)

    def pop_events(self) -> list[dict[str, Any]]:
        events, self.events = self.events, []
        return events

    # -- the robot -----------------------------------------------------------------------------
    def robot_q(self) -> np.ndarray:
        """The arm's measured joint positions."""
        return self.data.qpos[self.arm_qpos].copy()

    def reference_state(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.controller.reference_state()

    def follow(self, trajectory: JointTrajectory) -> None:
        self.controller.follow(trajectory)

    def hold(self) -> None:
        self.controller.hold()

    def motion_done(self) -> bool:
        return self.controller.motion_done()

    def motion_time_left(self) -> float:
        return self.controller.motion_time_left()

    @property
    def trajectory(self) -> JointTrajectory:
        """The trajectory being followed."""
        return self.controller.trajectory

    def tool_pose(self) -> Pose:
        """Position and rotation matrix of the tool frame."""
        d, site = self.data, self.scene.robot.tool_site
        return d.site_xpos[site].copy(), d.site_xmat[site].reshape(3, 3).copy()

    @property
    def tool_speed(self) -> float:
        return self.monitor.tool_speed

    @property
    def min_limit_margin(self) -> float:
        """The worst distance in rad of an arm joint to its position limit since the reset."""
        return self.monitor.min_limit_margin

    def set_gripper(self, opening: float) -> None:
        """Command the finger joints (``robot.gripper_open`` to open, ``gripper_closed`` to close)."""
        self.fingers.command = float(opening)
        self.backend.set_gripper(self.fingers.closing(opening))

    def gripper_opening(self) -> float:
        return self.fingers.opening()

    # -- the pan-tilt head ---------------------------------------------------------------------
    @property
    def has_head(self) -> bool:
        return self.head.present

    def set_head(self, pan: float, tilt: float) -> None:
        """Command the head's pan and tilt (rad); in kinematic physics the head is there at once."""
        self.head.command(pan, tilt)
        self.backend.head_commanded(pan, tilt)

    def head_angles(self) -> tuple[float, float]:
        return self.head.angles()

    def head_gaze(self) -> tuple[np.ndarray, np.ndarray]:
        return self.head.gaze()

    def head_aim(self, target: np.ndarray) -> tuple[float, float, bool]:
        return self.head.aim(target)

    def scratch_data(self) -> mujoco.MjData:
        return self.head.scratch_data()

    # -- the face --------------------------------------------------------------------------------
    @property
    def has_face(self) -> bool:
        return self.face.present

    def show_face(self, expression: str, hold_s: float | None = None) -> None:
        """Show ``expression``; back to neutral after ``hold_s`` (that return is logged as a
        ``face`` event with ``because: held``; the node that shows a face logs its own)."""
        self.face.show(expression)
        self._face_until = None if hold_s is None or expression == "neutral" else self.time_s + hold_s

    @property
    def face_expression(self) -> str:
        return self.face.expression

    # -- lookups -------------------------------------------------------------------------------
    def has_site(self, name: str) -> bool:
        return self.lookups.has_site(name)

    def has_body(self, name: str) -> bool:
        return self.lookups.has_body(name)

    def site_pos(self, name: str) -> np.ndarray:
        return self.lookups.site_pos(name)

    def site_pose(self, name: str) -> Pose:
        return self.lookups.site_pose(name)

    def body_pose(self, name: str) -> Pose:
        return self.lookups.body_pose(name)

    def frame(self, name: str) -> Pose:
        return self.lookups.frame(name)

    def part_pos(self, part: str) -> np.ndarray:
        return self.lookups.part_pos(part)

    def grasp_point(self, part: str) -> np.ndarray:
        return self.lookups.grasp_point(part)

    def start_pos(self, part: str) -> np.ndarray:
        return self.lookups.start_pos(part)

    def rest_height(self, part: str) -> float:
        return self.lookups.rest_height(part)

    # -- what the physics says -----------------------------------------------------------------
    def part_contacts(self, part: str) -> set[int]:
        return self.contacts.part_contacts(part)

    def in_gripper(self, part: str) -> bool:
        """The part is held between the finger pads (kinematic physics: attached to the gripper)."""
        return self.backend.in_gripper(part)

    def robot_collisions(self, allowed: set[str] | frozenset[str] = frozenset()) -> list[str]:
        return self.backend.robot_collisions(allowed)

    def on_place(self, part: str, place: str, tolerance: float = 0.01) -> bool:
        """The part rests within ``tolerance`` (horizontally) of a place, not held by anyone."""
        if self._held(part):
            return False
        offset = self.part_pos(part)[:2] - self.site_pos(place)[:2]
        return float(np.linalg.norm(offset)) <= tolerance

    def part_present(self, part: str) -> bool:
        """The part is in the workspace: held by the robot or the person, or on (or above) the
        table. False for a part taken away (or fallen off the table); in a scene without a geom
        ``table``, every part is present."""
        if self._held(part) or self._workspace is None:
            return True
        (x0, y0), (x1, y1), top = self._workspace
        x, y, z = self.part_pos(part)
        return bool(x0 <= x <= x1 and y0 <= y <= y1 and z >= top - 0.02)

    def _held(self, part: str) -> bool:
        return self.in_gripper(part) or self.in_person_hand(part)

    # -- the person ----------------------------------------------------------------------------
    @property
    def person(self) -> PersonBody:
        """The person's body (its state machine and parameters)."""
        return self.hand.body

    def person_hand_pos(self) -> np.ndarray:
        return self.hand.pos()

    def in_person_hand(self, part: str) -> bool:
        return self.hand.holds(part)

    def offer(self, part: str | None) -> None:
        self.hand.offer(part)

    def person_palm_below(self) -> float:
        return self.hand.params.palm_below

    def person_expect(self, part: str) -> None:
        self.hand.body.expect(part, self.time_s)

    def person_relax(self) -> None:
        self.hand.body.relax()

    def person_rejected(self) -> str | None:
        return self.hand.body.rejected

    def person_ready(self) -> bool:
        return self.hand.ready()

    def person_waited_s(self) -> float | None:
        return self.hand.body.waited_s

    def set_person_body(self, body: Mapping[str, float]) -> None:
        """Move the person's hand as a participant's profile says (reach speed, reaction time)."""
        self.hand.set_body(body)

    def set_person_accepts(self, accepts: Callable[[str, str | None], bool] | None) -> None:
        """The person takes an offered part when ``accepts(part, requested)`` (a participant's
        :meth:`~hrc.orchestrator.hri.participant.Participant.hand_accepts`); None: only the part
        they asked for."""
        self.hand.body.accepts = accepts

    def person_pick_place(self, part: str, place: str) -> None:
        """The person puts ``part`` onto ``place`` with their hand (see :meth:`PersonTasks.pick_place`)."""
        self.tasks.pick_place(part, place, self.events)

    def person_busy(self) -> bool:
        return self.tasks.busy()

    def person_fetch(self, part: str) -> None:
        """The person takes ``part`` into their palm and holds it out (see :meth:`PersonTasks.fetch`)."""
        self.tasks.fetch(part, self.events)

    def person_put(self, part: str, pos: np.ndarray, yaw: float) -> None:
        """The person sets ``part`` down at ``pos``, its y axis along ``yaw`` (:meth:`PersonTasks.put`)."""
        self.tasks.put(part, pos, yaw, self.events)

    def person_holding_out(self) -> str | None:
        """The part the person holds out to the robot now, if any."""
        return self.tasks.holding_out()

    def person_let_go(self, part: str) -> None:
        """The person lets go of the part they hold out (the robot has it)."""
        self.tasks.let_go(part)

    def person_expect_taker(self, part: str | None) -> None:
        """The robot comes to take ``part`` from the person's hand (None: it does not any more)."""
        self.tasks.expect_taker(part)

    def tasks_busy_with(self, part: str) -> bool:
        task = self.tasks.task
        return task is not None and task.part == part

    # -- deviations ----------------------------------------------------------------------------
    def displace(self, part: str, place: str) -> None:
        """Move a resting part onto a place at once (see :meth:`Deviations.displace`)."""
        self.deviations.displace(part, place, self.events)

    def take_away(self, part: str) -> None:
        """The part leaves the workspace (see :meth:`Deviations.take_away`)."""
        self.deviations.take_away(part, self.events)

    def make_slip(self, part: str) -> None:
        """The next grasp of the part slips (see :meth:`Deviations.make_slip`)."""
        self.deviations.make_slip(part, self.events)

    # -- watching ------------------------------------------------------------------------------
    @property
    def tape(self) -> list[tuple[np.ndarray, ...]] | None:
        """When a list, the inputs of every physics step are appended to it (benchmarks replay them)."""
        return self.backend.tape

    @tape.setter
    def tape(self, tape: list[tuple[np.ndarray, ...]] | None) -> None:
        self.backend.tape = tape

    def record_video(
        self,
        path: str | Path,
        fps: int = 30,
        camera: str = "overview",
        quality: str = "default",
        size: tuple[int, int] = (640, 480),
        on_frame: Callable[[float], None] | None = None,
    ) -> None:
        """Render every run of this world offscreen into an mp4 at ``path``, seen by ``camera``,
        ``size`` (width, height) pixels at ``fps`` frames per simulated second, drawn at
        ``quality`` (a name of :data:`~hrc.scenes.video.QUALITIES`); ``on_frame(time_s)`` is
        called after each frame. :attr:`recorder` has the frames' count and timings."""
        cameras = [self.model.camera(i).name for i in range(self.model.ncam)]
        if camera not in cameras:
            raise SceneError(
                f"scene '{self.scene_path.stem}' has no camera '{camera}'; its cameras: {', '.join(cameras)}"
            )
        try:
            settings = VideoSettings(width=size[0], height=size[1], fps=fps, quality=quality)
            self.recorder = VideoRecorder(self, path, settings, camera=camera, on_frame=on_frame)
        except VideoError as exc:
            raise SceneError(str(exc)) from None

    def open_viewer(self) -> None:
        """Show the run in MuJoCo's viewer, paced to real time."""
        try:
            self.viewer = Viewer(self)
        except VideoError as exc:
            raise SceneError(str(exc)) from None

    def episode_report(self) -> dict[str, Any]:
        """The episode's own sections of the report: ``safety`` (docs/safety.md)."""
        return {"safety": self.safety.report()}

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
