"""The base of robot skills: plan when started, watch the motion on the world's clock, brake when halted.

A skill is a node type whose ``run`` is a generator, read top to bottom like the task it does;
it ``yield``s while it waits for the world (each ``yield`` is one tick) and returns a status::

    class Wave(Skill):
        type_name = "wave"
        ports = (*Skill.ports, Input("times", int, 2, "how many waves"))

        def run(self):
            for _ in range(self.input("times")):
                yield from self.move_pose(self.world.site_pos("handover_region"), DOWN, speed=0.5)
                yield from self.go(self.world.robot.home)
            return Status.SUCCESS     # or: raise SkillFailed(FailureReason.TIMEOUT, "nobody waved back")

Every failure reason is a member of :class:`~hrc.skills.motion.failure.FailureReason`. Planning
failures (:mod:`hrc.skills.motion` exceptions) become FAILURE with their reason
(``unreachable``, ``torque_limit``); ``raise SkillFailed(reason, message)`` anywhere in ``run``
fails with the others (``grasp_missed``, ``grasp_lost``, ``object_missing``, ``timeout``,
``collision``). A skill that is halted while the arm moves brakes it to rest within the
acceleration and jerk limits.

The skill sees its world through :class:`~hrc.skills.world.RobotWorld` (checked at
:meth:`Skill.setup`) and plans with :attr:`Skill.planner`, the robot's own.

Every finished skill adds an entry to the episode's ``skills`` list in the report (type, path,
outcome, reason and message, timing and the skill's own measurements) and a ``skill`` event to
the log.
"""

from __future__ import annotations

from collections.abc import Generator
from typing import Any, ClassVar, cast

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason, HrcError
from hrc.orchestrator import Input, Node, Output, Port

from .motion import MotionError, MotionPlanner, Plan, Unreachable, planner_for
from .poses import looking_along
from .world import RobotWorld, node_needs

#: The rolls about the approach axis :meth:`Skill.move_aimed` tries (rad), nearest the tool's first.
ROLLS = (0.0, np.pi / 2, np.pi, -np.pi / 2, np.pi / 4, 3 * np.pi / 4, -3 * np.pi / 4, -np.pi / 4)

Run = Generator[None, None, Status]
Wait = Generator[None, None, None]


def target_point(world: RobotWorld, name: str) -> np.ndarray:
    """A target's point: a part's grasp point, else the site's or body's position (KeyError: none)."""
    return world.grasp_point(name) if name in world.parts else world.frame(name)[0]


class SkillFailed(HrcError):
    """Raised inside a skill's ``run`` to fail with a reason::

    raise SkillFailed(FailureReason.GRASP_LOST, "'block' slipped out of the gripper")
    """

    def __init__(self, reason: FailureReason, message: str = ""):
        super().__init__(message or reason)
        self.reason = reason
        self.message = message or reason


#: Tool orientation for top-down grasps: the approach axis points down.
DOWN = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]])


class Skill(Node):
    """Base class of skills; subclasses implement :meth:`run`."""

    #: The ports every skill has; skills that do not move the arm leave out ``speed``.
    SPEED = Input("speed", float, 0.5, "speed scale of the motions, in (0, 1]", minimum=0.01)
    REASON = Output("reason", "the key that receives the failure reason (null on success)")
    ports: ClassVar[tuple[Port, ...]] = (SPEED, REASON)
    needs_world: ClassVar[tuple[type, ...]] = (RobotWorld,)

    _planner: MotionPlanner | None = None

    def setup(self, **kwargs: Any) -> None:
        self._prepare()

    def _prepare(self) -> MotionPlanner:
        """Check the world (once) and get the planner of its robot; a node built while the
        episode runs (a handler of ``recover``) is not set up, so it prepares on first use."""
        node_needs(self, what=f"the skill '{self.type_name}'")
        self._planner = planner_for(self.world.robot)
        return self._planner

    @property
    def planner(self) -> MotionPlanner:
        """The motion planner of the world's robot (shared by every skill of that robot)."""
        return self._planner or self._prepare()

    @property
    def world(self) -> RobotWorld:
        """The world, as the robot-world protocol (checked at :meth:`setup`)."""
        return cast(RobotWorld, self.context.world)

    def initialise(self) -> None:
        self.reason = None
        self._recorded = False
        self.started = self.now
        self.measurements: dict[str, Any] = {}
        # a part already in the gripper may touch the fingers, and must stay there while moving
        held = [p for p in self.world.parts if self.world.in_gripper(p)]
        self.allowed_contacts: set[str] = set(held)
        self.carrying: str | None = held[0] if held else None
        self._moving = False
        self._run = self.run()

    def run(self) -> Run:
        raise NotImplementedError

    def update(self) -> Status:
        try:
            next(self._run)
        except StopIteration as done:
            return self._finished(done.value)
        except (MotionError, SkillFailed) as exc:
            return self._finished(self.fail(exc.reason, str(exc)))
        return Status.RUNNING

    def _finished(self, status: Status) -> Status:
        self._moving = False
        if self._keys.get("reason") is not None:
            self.output("reason", self.reason if status == Status.FAILURE else None)
        return status

    def terminate(self, new_status: Status) -> None:
        if getattr(self, "_recorded", True):
            return  # a finished run that a parent resets later is not halted a second time
        if new_status == Status.INVALID and self._moving and not self.world.motion_done():
            self._brake()
            self.measurements["braked_at_s"] = round(self.now, 6)
        self._moving = False
        self._recorded = True
        self._record(new_status)

    def _record(self, status: Status) -> None:
        entry = {
            "type": self.type_name,
            "path": self.path,
            "outcome": "HALTED" if status == Status.INVALID else status.name,
            "reason": self.reason if status == Status.FAILURE else None,
            "message": (self.feedback_message or None) if status == Status.FAILURE else None,
            "t_start": round(self.started, 6),
            "duration_s": round(self.now - self.started, 6),
            **self.measurements,
        }
        self.context.record.setdefault("skills", []).append(entry)
        self.context.emit({"event": "skill", **entry})

    # -- building blocks for run() ------------------------------------------------------------
    @property
    def speed(self) -> float:
        return min(1.0, float(self.input("speed")))

    def follow(self, plan: Plan) -> Wait:
        """Follow a plan's trajectory until it ends; fail with ``collision`` if the arm hits something."""
        world = self.world
        world.follow(plan.trajectory)
        self._moving = True
        self.measurements.setdefault("plans", 0)
        self.measurements["plans"] += 1
        slipping = 0
        while not world.motion_done():
            yield
            self.on_tick()
            hits = world.robot_collisions(self.allowed_contacts)
            if hits:
                self._brake()
                raise SkillFailed(FailureReason.COLLISION, f"the arm touched {', '.join(sorted(set(hits)))}")
            if self.carrying is not None:
                # contacts flicker for a step now and then: lost means gone for 0.1 s
                slipping = 0 if world.in_gripper(self.carrying) else slipping + 1
                if slipping * world.control_period_s >= 0.1 - 1e-9:
                    self._brake()
                    raise SkillFailed(
                        FailureReason.GRASP_LOST, f"'{self.carrying}' slipped out of the gripper"
                    )
        self._moving = False

    def on_tick(self) -> None:
        """Called every tick while the arm moves (a skill measures what it needs here)."""

    def _brake(self) -> None:
        q, qd, qdd = self.world.reference_state()
        self.world.follow(self.planner.brake(q, qd, qdd))
        self._moving = False

    def go(self, q_goal: np.ndarray, speed: float | None = None) -> Wait:
        """Move to a joint configuration."""
        yield from self.settle()
        q0, _, _ = self.world.reference_state()
        plan = self.planner.to_joints(q0, np.asarray(q_goal, dtype=float), speed or self.speed)
        yield from self.follow(plan)

    def move_pose(self, pos: np.ndarray, rot: np.ndarray, speed: float | None = None) -> Wait:
        """Move the tool to a pose (inverse kinematics, then a joint motion)."""
        yield from self.settle()
        q0, _, _ = self.world.reference_state()
        plan = self.planner.to_pose(q0, pos, rot, speed or self.speed)
        yield from self.follow(plan)

    def move_aimed(
        self, pos: np.ndarray, direction: np.ndarray, speed: float | None = None, min_duration: float = 0.0
    ) -> Wait:
        """Move the tool to ``pos``, its approach axis along ``direction``, in at least
        ``min_duration`` s: an aim is the same whatever the roll about that axis, so the rolls of
        :data:`ROLLS` are tried from the one nearest the tool's orientation now (the least turn of
        the wrist) and the first the arm reaches is taken (a short arm with stiff wrists, the
        iCub's, reaches some and not others)."""
        yield from self.settle()
        q0, _, _ = self.world.reference_state()
        axis = self.world.robot.approach_axis
        _, now = self.world.tool_pose()
        options = [looking_along(direction, axis, roll) for roll in ROLLS]
        options.sort(key=lambda rot: -float(np.trace(now.T @ rot)))  # the least turn of the wrist first
        plan = None
        for i, rot in enumerate(options):
            try:
                plan = self.planner.to_pose(q0, pos, rot, speed or self.speed, min_duration=min_duration)
                break
            except Unreachable:
                if i == len(options) - 1:
                    raise
        assert plan is not None
        yield from self.follow(plan)

    def move_line(self, pos: np.ndarray, rot: np.ndarray, speed: float | None = None) -> Wait:
        """Move the tool along a straight line to a pose (approach and retreat)."""
        yield from self.settle()
        q0, _, _ = self.world.reference_state()
        plan = self.planner.line(q0, pos, rot, speed or self.speed)
        yield from self.follow(plan)

    def grip(self, opening: float, settle_s: float = 0.6) -> Wait:
        """Command the fingers and wait until they stop moving (or ``settle_s`` passes)."""
        world = self.world
        world.set_gripper(opening)
        start, last = self.now, world.gripper_opening()
        while True:
            yield
            current = world.gripper_opening()
            if (self.now - start >= 0.1 and abs(current - last) < 2e-5) or self.now - start >= settle_s:
                return
            last = current

    def settle(self) -> Wait:
        """Wait until the arm's current motion (e.g. a brake left by a halted skill) has ended,
        so that the next motion starts from rest where the command is — never with a jump."""
        while not self.world.motion_done():
            yield

    def wait(self, seconds: float) -> Wait:
        """Wait in place for ``seconds`` of simulated time."""
        until = self.now + seconds
        while self.now < until - 1e-9:
            yield

    def require_free_gripper(self) -> None:
        """Fail with ``gripper_full`` while the gripper carries a part (a skill that grasps one)."""
        if self.carrying is not None:
            raise SkillFailed(
                FailureReason.GRIPPER_FULL,
                f"the gripper holds '{self.carrying}'; place or hand it over first",
            )

    def target_point(self, name: str, what: str) -> np.ndarray:
        """Where ``name`` is: a part's grasp point, else the site's or body's position; fails with
        ``object_missing`` naming ``what`` the skill wanted it for ("to point at") when there is none."""
        try:
            return target_point(self.world, name)
        except KeyError:
            raise SkillFailed(
                FailureReason.OBJECT_MISSING, f"nothing named '{name}' in the scene {what}"
            ) from None

    def require_part(self, part: str) -> None:
        """Fail with ``object_missing`` unless ``part`` is in the scene."""
        if part not in self.world.parts:
            raise SkillFailed(
                FailureReason.OBJECT_MISSING,
                f"no part '{part}' in the scene (parts: {', '.join(self.world.parts)})",
            )
