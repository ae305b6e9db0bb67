"""The robot-world protocol: exactly what skills need of a world, and nothing else.

Skills see a world only through :class:`RobotWorld`: the arm's state and the trajectory it
follows, the gripper, the pan-tilt head, lookups of parts, places and frames, what the physics
says (contacts, the grasp) and the person's hand. The MuJoCo world
(:class:`hrc.scenes.world.MujocoWorld`) implements it, and so does the scripted fake world of
the tests (``tests/fake_world.py``), which runs skill logic without MuJoCo. A skill checks at
``setup`` that its world is one (:func:`require_robot_world`).

Units: positions in m (world frame), rotations as (3, 3) matrices whose columns are the frame's
axes in the world, joint positions in rad, times in s of simulated time. ::

    world: RobotWorld = MujocoWorld("workcell_demo")
    planner = planner_for(world.robot)
    world.follow(planner.to_joints(world.robot_q(), world.robot.home).trajectory)
    while not world.motion_done():
        world.advance()

The task nodes of :mod:`hrc.skills.task_nodes` need two more small protocols of the same world:
:class:`DeviationWorld` (deviations injected into the parts) and :class:`PersonTaskWorld` (a step
the person's hand does), :class:`PersonShareWorld` the person's share of the Jenga tower, and
:class:`FaceWorld` the robot's face.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, Protocol, runtime_checkable

import numpy as np

from hrc.errors import UsageError
from hrc.orchestrator.needs import scene_fix
from hrc.orchestrator.world import World

from .motion import RobotSpec, Trajectory

#: A joint state of the arm: positions (rad), velocities (rad/s), accelerations (rad/s²).
JointState = tuple[np.ndarray, np.ndarray, np.ndarray]
#: A pose: position (3,) in m and rotation matrix (3, 3), both in the world frame.
Pose = tuple[np.ndarray, np.ndarray]


@runtime_checkable
class RobotWorld(World, Protocol):
    """What a skill needs of a world (see the module docstring for units), beyond the runner's
    :class:`~hrc.orchestrator.world.World` (``time_s``, ``control_period_s``, ``reset``,
    ``advance``, ...)."""

    # -- the robot ------------------------------------------------------------------------------
    #: The robot's spec: joints, home, limits, gripper positions, approach axis.
    robot: RobotSpec
    #: Name of the body the arm is mounted on (its pose is the arm's base).
    robot_base: str

    def robot_q(self) -> np.ndarray:
        """The arm's measured joint positions (rad), shape (dof,)."""
        ...

    def reference_state(self) -> JointState:
        """The commanded (q, qd, qdd) now: where a new motion or a brake must start from."""
        ...

    def follow(self, trajectory: Trajectory) -> None:
        """Start following a joint trajectory now (it replaces the one being followed)."""
        ...

    def motion_done(self) -> bool:
        """The trajectory being followed has ended (the arm holds its last point)."""
        ...

    def tool_pose(self) -> Pose:
        """Where the tool frame is now."""
        ...

    @property
    def tool_speed(self) -> float:
        """Speed of the tool over the last control period, m/s."""
        ...

    # -- the gripper ----------------------------------------------------------------------------
    def set_gripper(self, opening: float) -> None:
        """Command the finger joints (``robot.gripper_open`` to open, ``gripper_closed`` to close)."""
        ...

    def gripper_opening(self) -> float:
        """The measured finger joint position (m, the mean of the fingers)."""
        ...

    # -- the pan-tilt head ----------------------------------------------------------------------
    @property
    def has_head(self) -> bool:
        """The scene has a pan-tilt head (a ``head_gaze`` site and ``head_pan`` / ``head_tilt``)."""
        ...

    def set_head(self, pan: float, tilt: float) -> None:
        """Command the head's pan and tilt (rad)."""
        ...

    def head_gaze(self) -> tuple[np.ndarray, np.ndarray]:
        """Origin (m) and unit axis of the head's gaze now."""
        ...

    def head_aim(self, target: np.ndarray) -> tuple[float, float, bool]:
        """Pan and tilt (rad) that point the gaze at ``target``, and whether the head's joint
        range cut them short (the target is outside what the head can look at)."""
        ...

    # -- lookups --------------------------------------------------------------------------------
    #: Names of the parts (the scene's free bodies).
    parts: Sequence[str]
    #: Names of the places (the scene's ``place_*`` sites).
    places: Sequence[str]

    def has_site(self, name: str) -> bool:
        """The scene has a site ``name``."""
        ...

    def site_pos(self, name: str) -> np.ndarray:
        """Position of a site, m."""
        ...

    def body_pose(self, name: str) -> Pose:
        """Pose of a body."""
        ...

    def frame(self, name: str) -> Pose:
        """Pose of a site, else a body, by name; raises ``KeyError`` if there is neither."""
        ...

    def part_pos(self, part: str) -> np.ndarray:
        """Position of a part's origin, m."""
        ...

    def grasp_point(self, part: str) -> np.ndarray:
        """Where a part is grasped (its ``<part>_grasp`` site, else its origin), m."""
        ...

    def start_pos(self, part: str) -> np.ndarray:
        """Where the part's origin rests at the start of an episode, m."""
        ...

    def rest_height(self, part: str) -> float:
        """Height of the part's origin above its support when it rests as at the start, m."""
        ...

    # -- what the physics says ------------------------------------------------------------------
    def in_gripper(self, part: str) -> bool:
        """The part is held between the finger pads."""
        ...

    def part_present(self, part: str) -> bool:
        """The part is in the workspace (held, or on or above the table): not taken away."""
        ...

    def robot_collisions(self, allowed: set[str] = ...) -> list[str]:
        """Names of the bodies the arm touches now, other than the parts in ``allowed`` (always
        empty in a world without contact dynamics)."""
        ...

    # -- the person's hand ----------------------------------------------------------------------
    @property
    def has_person(self) -> bool:
        """The scene has a person's hand to hand parts to."""
        ...

    def person_hand_pos(self) -> np.ndarray:
        """Where the person's palm is, m."""
        ...

    def in_person_hand(self, part: str) -> bool:
        """The person holds the part."""
        ...

    def offer(self, part: str | None) -> None:
        """The robot presents ``part`` to the person (None: nothing any more)."""
        ...

    def person_palm_below(self) -> float:
        """How far below a part's grasp point the person's palm takes it, m."""
        ...

    def person_expect(self, part: str) -> None:
        """The person starts waiting for ``part`` (they asked for it, or were told it comes)."""
        ...

    def person_relax(self) -> None:
        """Nothing is coming: the person stops waiting."""
        ...

    def person_rejected(self) -> str | None:
        """The part the person refused to take (not the one they wait for), if any."""
        ...

    def person_waited_s(self) -> float | None:
        """How long the person waited for the last part they took, s (None: not yet)."""
        ...

    def person_ready(self) -> bool:
        """The person is ready to take a part: their hand waits in the handover region and they
        have seen the robot hold still for their reaction time."""
        ...


@runtime_checkable
class DeviationWorld(Protocol):
    """What ``deviate`` needs: deviations injected into the parts (see ``MujocoWorld``)."""

    parts: Sequence[str]

    def displace(self, part: str, place: str) -> None:
        """Move a resting part at once onto a place (e.g. out of the robot's reach)."""
        ...

    def take_away(self, part: str) -> None:
        """The part leaves the workspace."""
        ...

    def make_slip(self, part: str) -> None:
        """The next grasp of the part slips."""
        ...


@runtime_checkable
class PersonTaskWorld(Protocol):
    """What ``person_place`` needs: the person's hand puts a part on a place."""

    parts: Sequence[str]
    places: Sequence[str]

    def on_place(self, part: str, place: str, tolerance: float = ...) -> bool:
        """The part rests on the place (within ``tolerance`` m horizontally), held by no one."""
        ...

    def person_pick_place(self, part: str, place: str) -> None:
        """Start the person's hand putting ``part`` onto ``place``."""
        ...

    def person_busy(self) -> bool:
        """The person's hand is still doing such a task."""
        ...


@runtime_checkable
class PersonShareWorld(Protocol):
    """What the person's share of the Jenga tower needs (``person_fetch``, ``person_stack``,
    ``receive``): the person's hand takes a block and holds it out, lets go of it, or sets it down."""

    parts: Sequence[str]

    def person_fetch(self, part: str) -> None:
        """Start the person's hand taking ``part`` from where it lies and holding it out to the robot."""
        ...

    def person_put(self, part: str, pos: np.ndarray, yaw: float) -> None:
        """Start the person's hand setting ``part`` down with its origin at ``pos`` (m) and its y
        axis along the horizontal direction ``yaw`` (rad, either way)."""
        ...

    def person_holding_out(self) -> str | None:
        """The part the person holds out to the robot now, if any."""
        ...

    def person_let_go(self, part: str) -> None:
        """The person lets go of the part they hold out (the robot has it)."""
        ...

    def person_expect_taker(self, part: str | None) -> None:
        """The robot comes to take ``part`` from the person's hand (None: it does not any more);
        until then a person holding a part out keeps their hand out of the moving robot's way."""
        ...

    def person_busy(self) -> bool:
        """The person's hand is still doing a scripted task."""
        ...


#: The expressions of the robot's face: paper 003's Table I (TD error -2..2), and doubt (Fig. 4).
FACE_EXPRESSIONS = ("very_sad", "sad", "neutral", "happy", "very_happy", "doubt")


@runtime_checkable
class FaceWorld(Protocol):
    """What the ``face`` node needs: a face on the robot's head that shows an expression (one of
    ``FACE_EXPRESSIONS``) and goes back to neutral on its own after ``hold_s`` of simulated time."""

    @property
    def has_face(self) -> bool:
        """The scene's robot has a face."""
        ...

    def show_face(self, expression: str, hold_s: float | None = None) -> None:
        """Show ``expression`` now; back to neutral after ``hold_s`` (None: until told otherwise)."""
        ...

    @property
    def face_expression(self) -> str:
        """The expression the face shows now."""
        ...


def require_robot_world(world: object, who: str, protocol: type = RobotWorld, tree_file: str = "") -> None:
    """Raise :class:`UsageError` naming ``who`` (a node's path and type) and what is missing,
    unless ``world`` implements ``protocol``; the fix it gives is in the terms of ``tree_file``'s
    format (a BT.CPP XML file takes its scene from ``<hrc>`` or a sidecar)."""
    if isinstance(world, protocol):
        return
    missing = [name for name in _members(protocol) if not hasattr(world, name)]
    fix = scene_fix(tree_file)
    raise UsageError(
        f"{who} needs a robot world ({protocol.__name__}); {fix} "
        f"(the world here is {type(world).__name__}, without {', '.join(missing[:6])}"
        f"{', ...' if len(missing) > 6 else ''})"
    )


def node_needs(node: Any, protocol: type = RobotWorld, what: str | None = None) -> None:
    """:func:`require_robot_world` for a node of the tree (its world, path, type and tree file):
    ``node_needs(self, PersonTaskWorld)`` in a node's ``initialise``; ``what`` names the node in
    the message (default: its type, quoted)."""
    context = node.context
    who = f"{node.path}: {what or repr(node.type_name)}"
    require_robot_world(context.world, who, protocol, context.tree_file)


def _members(protocol: type) -> list[str]:
    names: set[str] = set()
    for cls in protocol.__mro__:
        if cls is object or cls is Protocol or not getattr(cls, "_is_protocol", False):
            continue
        names |= set(getattr(cls, "__annotations__", {}))
        names |= {name for name in vars(cls) if not name.startswith("_")}
    return sorted(names)
