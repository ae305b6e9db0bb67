"""The person's own share of the Jenga tower (MRLC, paper 004, Sec. 3.6): scripted motions of
their hand that take a block and hold it out to the robot, or set a block on the tower.

A :class:`HandTask` is a list of :class:`Move` legs of the hand, each a straight move to a
position *and an orientation* (the hand turns palm down to take a block from above and palm up
to hold it out), then a pause, then an event for the world to carry out: ``"take"`` (weld the
block to the palm, as in a handover), ``"place"`` (let go of it just above where it goes) or,
after a leg that ``hold``\\ s, ``"let_go"`` once :meth:`HandTask.release` is called (the robot
has the block between its fingers). The world builds the legs (:mod:`hrc.scenes.person_tasks`)::

    task = HandTask("jenga_1", legs)
    pos, quat, event = task.step(0.02, pos, quat)   # every control period
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np

from .lookups import pose_matrix
from .person_hand import PersonHand
from .person_model import PELVIS_X, person_x
from .scene_model import SceneModel

#: The hand palm up (its rest orientation), w x y z.
PALM_UP = np.array([1.0, 0.0, 0.0, 0.0])
#: How far the palm-down hand is tipped, fingers down, wrist up (rad): the wrist and the forearm then
#: clear what lies beside the part at its height (a neighbour in the pile, a box's wall).
GRASP_PITCH = math.radians(20.0)
#: The hand palm down (half a turn about x), tipped by ``GRASP_PITCH`` about its y axis, w x y z.
PALM_DOWN = np.array([0.0, math.cos(GRASP_PITCH / 2), 0.0, math.sin(GRASP_PITCH / 2)])
#: How high the palm's centre (``person_hand``) is above a part's top when the palm-down hand takes
#: it (m): the tipped hand's lowest point, its fingertips, 1 mm above the top (the human model's
#: hand, scenes/person_model.py; a flat palm's surface is 1.25 cm from its centre).
PALM_DOWN_HEIGHT = 0.0287
#: The hand palm down, flat: half a turn about x from palm up.
PALM_UP_TURNED = np.array([0.0, 1.0, 0.0, 0.0])
#: Where the person's right shoulder joint is when they stand upright (scenes/person_model.py), for
#: the workcell's person (pelvis at x = 1.45; :func:`~hrc.scenes.person_model.person_x` moves it).
SHOULDER = (1.442, 0.21, 0.63)
#: A part is set down on its largest face instead of the one nearest the table when that one is this
#: many times thicker (a Jenga block on its 2.5 cm edge instead of its 1.5 cm face; a cube or a board
#: lying as it lay keeps its face).
EDGE_RATIO = 1.2
#: How fast the hand turns where it stands (rad/s), e.g. palm up again at rest.
TURN_SPEED = 3.0


def turned_about_z(quat: np.ndarray, angle: float) -> np.ndarray:
    """``quat`` turned by ``angle`` (rad) about the world's vertical."""
    out, z = np.zeros(4), np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])
    mujoco.mju_mulQuat(out, z, quat)
    return out


def _mul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    out = np.zeros(4)
    mujoco.mju_mulQuat(out, a, b)
    return out


def _slerp(a: np.ndarray, b: np.ndarray, s: float) -> np.ndarray:
    """From ``a`` to ``b`` (taken as given: its sign says which way to turn)."""
    dot = max(-1.0, min(1.0, float(a @ b)))
    angle = math.acos(dot)
    if angle < 1e-9:
        return b.copy()
    out = (math.sin((1 - s) * angle) * a + math.sin(s * angle) * b) / math.sin(angle)
    return out / np.linalg.norm(out)


class _Turn:
    """A turn of the hand from ``q0`` to ``q1`` the way a person turns it, in proportion ``s``: its
    forearm swings about the vertical (the yaw of the hand's x axis, towards the wrist) while the
    hand rolls about the forearm (with what pitch it takes) — rather than along the shortest
    rotation, which would point the wrist up or down on the way. A roll of more than 90° goes by
    pronation (about the hand's +x) when the palm turns down, by supination when it comes up."""

    def __init__(self, q0: np.ndarray, q1: np.ndarray):
        self.q0 = q0.copy()
        x0, x1 = _quat_matrix(q0)[:, 0], _quat_matrix(q1)[:, 0]
        flat = math.hypot(x0[0], x0[1]) > 0.1 and math.hypot(x1[0], x1[1]) > 0.1
        self.yaw = math.atan2(x0[0] * x1[1] - x0[1] * x1[0], x0[0] * x1[0] + x0[1] * x1[1]) if flat else 0.0
        roll = _mul(_mul(np.array([q0[0], -q0[1], -q0[2], -q0[3]]), _about_z_quat(-self.yaw)), q1)
        if abs(roll[0]) >= math.cos(math.pi / 4):  # less than 90°: the short way
            roll = roll if roll[0] >= 0.0 else -roll
        else:
            pronation = _quat_matrix(q1)[2, 2] < _quat_matrix(q0)[2, 2]  # the palm turns down
            roll = roll if (roll[1] > 0.0) == pronation else -roll
        self.roll = roll
        self.angle = max(abs(self.yaw), 2.0 * math.acos(min(1.0, abs(float(roll[0])))))

    def at(self, s: float) -> np.ndarray:
        return _mul(
            _mul(_about_z_quat(s * self.yaw), self.q0), _slerp(np.array([1.0, 0.0, 0.0, 0.0]), self.roll, s)
        )


def _about_z_quat(angle: float) -> np.ndarray:
    return np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])


@dataclass
class Move:
    """One straight move of the hand to ``target`` turning to ``quat`` on the way (in proportion
    to the distance covered), then a pause, then an event (or none). A leg that ``hold``\\ s stays
    there until the task is released, then its event happens."""

    target: np.ndarray
    quat: np.ndarray
    speed: float
    pause_s: float = 0.0
    event: str | None = None
    hold: bool = False
    #: The part turns this much (rad) on the palm, about the palm's normal, during the pause: the
    #: person changes their grip with the fingers, the hand still.
    spin: float = 0.0


class HandTask:
    """A scripted motion of the person's hand with one block (see the module docstring).

    >>> task = HandTask("jenga_1", [Move(np.zeros(3), PALM_UP, 0.3, event="take")])
    >>> task.step(0.02, np.zeros(3), PALM_UP)[2], task.done
    ('take', True)
    """

    def __init__(self, part: str, legs: list[Move], place: str | None = None, wait_for_robot: bool = False):
        self.part, self.place, self.legs = part, place, legs
        #: The hand holds still while the robot's fingers still hold the part (after a handover).
        self.wait_for_robot = wait_for_robot
        #: Why the person does this: "build", "aside" (set down to wait, or by their side), None.
        self.purpose: str | None = None
        self.phase = 0
        self.paused_s = 0.0
        self.released = False
        self.waiting = False  # at a holding leg, waiting to be released
        # where the current leg started, and how the hand turns on it
        self._from: tuple[np.ndarray, _Turn] | None = None

    @property
    def done(self) -> bool:
        """The last leg has ended."""
        return self.phase >= len(self.legs)

    @property
    def spin_rate(self) -> float:
        """How fast the part turns on the palm now (rad/s; 0 but on a spinning leg)."""
        leg = None if self.done else self.legs[self.phase]
        return 0.0 if leg is None or not leg.spin or leg.pause_s <= 0.0 else leg.spin / leg.pause_s

    @property
    def holding_out(self) -> bool:
        """The hand has arrived at a leg that holds and waits there for :meth:`release`."""
        return self.waiting

    @property
    def on_hold_leg(self) -> bool:
        """The hand is on its way to, or at, a leg that holds (not yet released)."""
        return not self.done and self.legs[self.phase].hold and not self.released

    def keep_clear(self, hand: np.ndarray, away: np.ndarray, step: float) -> np.ndarray:
        """The hand ``step`` (m) nearer ``away`` instead of holding out (the robot is busy with
        something else): it holds out no more and goes back to the holding leg's target after."""
        self.waiting, self._from = False, None
        dist = math.dist(hand, away)
        return away.copy() if dist <= step else hand + (away - hand) * (step / dist)

    def release(self) -> None:
        """Let go at the holding leg (the robot has the block)."""
        self.released = True
        self.waiting = False

    def step(
        self, dt: float, hand: np.ndarray, quat: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, str | None]:
        """Advance by ``dt``: the hand's new position and orientation, and an event or None."""
        while not self.done:
            leg = self.legs[self.phase]
            if self._from is None and math.dist(hand, leg.target) > 1e-9:
                self._from = (hand.copy(), _Turn(quat, leg.quat))
            if self._from is not None:
                start, turn = self._from
                total = math.dist(start, leg.target)
                delta = leg.target - hand
                dist = math.dist(hand, leg.target)
                step = leg.speed * dt
                hand = leg.target.copy() if dist <= step else hand + delta * (step / dist)
                covered = 1.0 if total < 1e-12 else 1.0 - math.dist(hand, leg.target) / total
                quat = turn.at(covered)
                if math.dist(hand, leg.target) <= 1e-9:
                    self._from = None
                    quat = leg.quat.copy()
                return hand, quat, None
            if abs(float(quat @ leg.quat)) < 1.0 - 1e-12:  # a turn on the spot, at TURN_SPEED
                on_spot = _Turn(quat, leg.quat)
                step = TURN_SPEED * dt
                quat = leg.quat.copy() if on_spot.angle <= step else on_spot.at(step / on_spot.angle)
                return hand, quat, None
            if leg.hold and not self.released:
                self.waiting = True
                return hand, quat, None
            if self.paused_s < leg.pause_s - 1e-9:
                self.paused_s += dt
                return hand, quat, None
            self.phase += 1
            self.paused_s = 0.0
            if leg.event is not None:  # the world acts with the hand where it is now
                return hand, quat, leg.event
        return hand, quat, None


#: The hand changes its grip of a part it carries when its wrist would otherwise point further
#: than this from the shoulder where it sets the part down (rad).
REGRIP_ANGLE = math.radians(25.0)
#: ... where it reaches out: at least the far one of these horizontal distances from the shoulder
#: (m); at the near one or nearer it never does, in between it changes grip from 90° to 25° off.
REGRIP_REACH = (0.45, 0.65)
#: How far the hand backs away from the robot's open fingers with a part just handed over, and
#: how much lower it goes on the way (m).
BACK_AWAY, BACK_AWAY_DROP = 0.12, 0.02
#: A person holding a block out keeps it from where they would hold it out while the robot's tool
#: is within this of it (m): the robot holds its fingers there (its home pose is 8.6 cm from the
#: jenga scene's region).
KEEP_CLEAR_M = 0.06
#: ... and until the robot's tool has been still this long (s): the gripper closing on a block
#: (about 0.6 s) is a pause of a pick, not its end.
STILL_FOR_S = 1.0
#: How the hand moves with a block of the person's own share (m, m/s, s).
CARRY_HEIGHT, GENTLE_HEIGHT, GENTLE_SPEED = 0.10, 0.03, 0.1
GRIP_PAUSE_S, SETTLE_PAUSE_S, RELEASE_PAUSE_S, RISE = 0.1, 0.15, 0.1, 0.05


class PersonShare:
    """Builds and steps the hand's tasks of the person's share for the world's
    :class:`~hrc.scenes.person_tasks.PersonTasks`, which runs one task of the hand at a time::

        tasks.task = share.fetch("jenga_3", busy=False)
        tasks.task = share.step(tasks.task, events)   # every control period
    """

    def __init__(self, hand: PersonHand):
        self.hand = hand
        self.lookups, self.scene = hand.lookups, hand.scene
        #: The block the robot comes to take from the hand (``receive`` says so), or None.
        self.taking: str | None = None
        #: When the person last saw the robot's tool move (s, simulated), while holding a block out.
        self.robot_moved_at: float | None = None
        # where a part from the hand goes, once the hand is still: pos, yaw, surface, place, purpose
        self._pending: tuple[np.ndarray, float, bool, str | None, str | None] = (
            np.zeros(3),
            0.0,
            False,
            None,
            None,
        )

    def fetch(self, part: str, busy: bool) -> HandTask:
        """The task of the hand taking ``part`` from where it lies and holding it out to the robot.

        The hand turns palm down on its way above the part, comes down onto its top, takes it
        (the weld ``person_grasp_<part>``; kinematic physics: the part moves with the hand), lifts
        it, turns palm up on its way to ``handover_region`` — the block now lies level on the hand,
        on its fingers, the hand tipped back as much as it was tipped to take it — and holds it out there
        (:meth:`holding_out`) until :meth:`let_go`, then goes back to rest.
        Raises ``ValueError`` if the part is unknown or held, or the hand is ``busy``.
        """
        hand = self.hand
        self._require_free(part, "fetch", busy)
        _, legs = self._take_legs(part)
        region = hand.region
        # palm up, tipped as much as it takes for the part (taken with the hand tipped) to lie level
        # taken by the tipped hand, it lies level on the fingers of the hand tipped back as much
        rel = _quat_matrix(legs[-1].quat).T @ self.lookups.part_matrix(part)[:3, :3]
        up = _quat_matrix(PALM_UP)
        held_out = np.zeros(4)
        mujoco.mju_mat2Quat(held_out, (_levelling(up @ rel) @ up).ravel())
        legs += [
            Move(region, held_out, hand.params.reach_speed, event="let_go", hold=True),
            Move(region - np.array([0.0, 0.0, RISE]), PALM_UP, hand.params.reach_speed),
            Move(hand.rest.copy(), PALM_UP, hand.params.retract_speed),
        ]
        return HandTask(part, legs)

    def put(
        self,
        part: str,
        pos: np.ndarray,
        yaw: float,
        task: object,
        surface: bool = False,
        place: str | None = None,
        purpose: str | None = None,
    ) -> HandTask:
        """The task of the hand putting ``part`` down with its origin at ``pos`` (``surface``: with
        its bottom on the surface at ``pos``'s height) and its y axis (the axis parts are grasped
        across) along the horizontal direction ``yaw`` (rad, either way).

        A part the person holds (handed over, or fetched and held out) is carried from the hand;
        any other is taken from where it lies first, palm down as in :meth:`fetch`. The hand
        carries it ``CARRY_HEIGHT`` above the higher end, turns palm down and about the vertical
        on the way — the part level — lowers it slowly until it is 2 mm above where it goes,
        holds still, lets go (event ``place``: it settles there; on ``place`` in kinematic
        physics), rises and goes back to rest palm up. A task of the hand setting this part aside
        (``purpose`` ``"aside"``) gives way to it. Raises ``ValueError`` if the part is unknown,
        in the gripper, or the hand is busy with another part.
        """
        hand = self.hand
        pos = np.asarray(pos, dtype=float)
        aside = isinstance(task, HandTask) and task.part == part and task.purpose == "aside"
        if hand.holds(part) and not hand.physics.in_gripper(part):
            if (
                task is not None
                and not aside
                and not (isinstance(task, HandTask) and task.part == part and task.holding_out)
            ):
                raise ValueError(f"the person's hand is busy; cannot put '{part}' down now")
            hand.body.wanting = False  # they carry on with it: the handover behaviour lets it go
            return self.keep(part, pos, yaw, surface, place, purpose, wait_for_robot=False)
        self._require_free(part, "put down", task is not None and not aside)
        take_at, legs = self._take_legs(part)
        down = legs[-1].quat  # how the hand holds it once taken
        task = HandTask(part, legs + self._put_legs(part, pos, yaw, take_at, down, surface), place)
        task.purpose = purpose
        return task

    def keep(
        self,
        part: str,
        pos: np.ndarray,
        yaw: float,
        surface: bool = False,
        place: str | None = None,
        purpose: str | None = None,
        wait_for_robot: bool = True,
    ) -> HandTask:
        """The task of the hand carrying the part it holds down at ``pos`` (as :meth:`put`); with
        ``wait_for_robot`` (a part just handed over) it holds still until the robot has let go."""
        hand = self.hand
        # the hand's task carries the part now: the handover behaviour lets go of it (whether the
        # person wants another part stays as it is: they come for it once the task is done)
        body = hand.body
        body.holding, body.state, body.rest_since = None, "rest", None
        at, quat = hand.mocap_pos(), self._mocap_quat()
        legs = []
        if wait_for_robot:  # out from between the robot's open fingers first, towards the person
            towards = self._shoulder() - at
            towards[2] = 0.0
            away = at + BACK_AWAY * towards / max(float(np.linalg.norm(towards)), 1e-9)
            legs.append(Move(away - np.array([0.0, 0.0, BACK_AWAY_DROP]), quat, hand.params.retract_speed))
            at = legs[-1].target
        # hold still a moment, so that the part's pose in the hand is what it is at rest
        legs.append(Move(at, quat, hand.params.reach_speed, 0.06, "replan"))
        self._pending = (np.asarray(pos, dtype=float), yaw, surface, place, purpose)
        task = HandTask(part, legs, place, wait_for_robot=wait_for_robot)
        task.purpose = purpose
        return task

    def _put_legs(
        self,
        part: str,
        pos: np.ndarray,
        yaw: float,
        start: np.ndarray,
        quat: np.ndarray,
        surface: bool,
        lifted: bool = False,
    ) -> list[Move]:
        """The legs that carry ``part``, in the hand at ``start`` turned ``quat``, down at ``pos``:
        the hand turns palm down, then as much as it takes for the part to sit level (on its largest
        face if it would sit on an edge, :data:`EDGE_RATIO`), then about the vertical for the part's y
        axis to lie along ``yaw``."""
        hand = self.hand
        reach = hand.params.reach_speed
        rel, hand_final = self._final_hand(part, pos, yaw, start, quat)
        final = np.zeros(4)
        mujoco.mju_mat2Quat(final, hand_final.ravel())
        if surface:  # pos is on the surface: the part's origin goes as high above it as its bottom is below
            corners = hand_final @ rel[:3, :3] @ part_corners(self.scene, part).T
            pos = pos + np.array([0.0, 0.0, -float(corners[2].min())])
        put_at = pos + np.array([0.0, 0.0, 0.002]) - hand_final @ rel[:3, 3]
        # over the higher end, the part lifted off what it lay on (held, it is lifted already)
        z = max(start[2] + (0.0 if lifted else CARRY_HEIGHT), put_at[2] + CARRY_HEIGHT)
        up = np.array([0.0, 0.0, 1.0])
        return [
            Move(np.array([start[0], start[1], z]), quat, reach),
            Move(np.array([put_at[0], put_at[1], z]), final, reach),
            Move(put_at + GENTLE_HEIGHT * up, final, reach),
            Move(put_at, final, min(reach, GENTLE_SPEED), SETTLE_PAUSE_S, "place"),
            Move(put_at, final, reach, RELEASE_PAUSE_S),
            Move(put_at + RISE * up, final, reach),
            Move(hand.rest.copy(), PALM_UP, hand.params.retract_speed),
        ]

    def _final_hand(
        self, part: str, pos: np.ndarray, yaw: float, start: np.ndarray, quat: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """The part's pose in the hand (at ``start`` turned ``quat``), and the hand's orientation
        that sets it down at ``pos``: palm down, as much more as it takes for the part to sit
        level, and about the vertical for the part's y axis to lie along ``yaw`` — of the two
        turns that do, the one with the wrist towards the shoulder."""
        rel = np.linalg.inv(pose_matrix(start, _quat_matrix(quat))) @ self.lookups.part_matrix(part)
        flat = _quat_matrix(PALM_UP_TURNED) @ rel[:3, :3]  # the part, the hand flat palm down
        # it goes down on the face nearest the table, unless that is a narrow one (a block on its
        # edge, turned in the hand by a knock): then on its largest face, its thinnest axis vertical
        corners = part_corners(self.scene, part)
        size = corners.max(axis=0) - corners.min(axis=0)
        nearest, thinnest = int(np.argmax(np.abs(flat[2]))), int(np.argmin(size))
        upright = thinnest if size[nearest] > EDGE_RATIO * size[thinnest] else nearest
        level = _levelling(flat, upright) @ _quat_matrix(PALM_UP_TURNED)  # the hand that holds it level
        axis = level @ rel[:3, 1]  # its y axis
        turn = float(np.angle(np.exp(2j * (yaw - math.atan2(axis[1], axis[0]))))) / 2  # an axis: mod pi
        towards = self._shoulder()[:2] - pos[:2]
        turn = max((turn, turn + math.pi), key=lambda t: float((_about_z(t) @ level)[:2, 0] @ towards))
        return rel, _about_z(turn) @ level

    def _regrip_angle(
        self, part: str, pos: np.ndarray, yaw: float, start: np.ndarray, quat: np.ndarray
    ) -> float:
        """How far the part turns on the palm (about its normal) before the hand carries it to
        ``pos``: as far as the wrist would otherwise point away from the shoulder there, if that
        is more than ``REGRIP_ANGLE`` where the arm reaches out (a right hand reaching out cannot
        set a part down with its wrist pointing left or away from the body); else 0."""
        _, hand_final = self._final_hand(part, pos, yaw, start, quat)
        wrist, towards = hand_final[:2, 0], self._shoulder()[:2] - pos[:2]
        off = math.atan2(wrist[0] * towards[1] - wrist[1] * towards[0], float(wrist @ towards))
        # near the body the elbow swings out and the forearm need not point at the shoulder
        near, far = REGRIP_REACH
        share = min(1.0, max(0.0, (float(np.linalg.norm(towards)) - near) / (far - near)))
        return off if abs(off) > REGRIP_ANGLE + (1.0 - share) * (math.pi / 2 - REGRIP_ANGLE) else 0.0

    def _require_free(self, part: str, what: str, busy: bool) -> None:
        hand, scene = self.hand, self.scene
        scene.require_part(part)
        if not scene.has_person:
            raise ValueError(f"{scene.path.name} has no person")
        body = hand.body
        if busy or body.state != "rest" or body.holding is not None:
            raise ValueError(f"the person's hand is busy; cannot {what} '{part}' now")
        if hand.physics.in_gripper(part) or hand.holds(part):
            raise ValueError(f"'{part}' is held; the person takes only a part that lies somewhere")

    def _take_legs(self, part: str) -> tuple[np.ndarray, list[Move]]:
        """The legs that take ``part`` from where it lies, the palm-down hand on its top."""
        hand, lookups = self.hand, self.lookups
        at = lookups.part_pos(part)
        take_at = np.array([at[0], at[1], lookups.part_top(part) + PALM_DOWN_HEIGHT])
        towards = self._shoulder() - at  # the hand comes palm down, its wrist towards the shoulder
        down = turned_about_z(PALM_DOWN, math.atan2(towards[1], towards[0]))
        up = np.array([0.0, 0.0, 1.0])
        above = take_at + CARRY_HEIGHT * up
        reach = hand.params.reach_speed
        return take_at, [
            Move(above, down, reach),
            Move(take_at + GENTLE_HEIGHT * up, down, reach),
            Move(take_at, down, min(reach, GENTLE_SPEED), GRIP_PAUSE_S, "take"),
            Move(above, down, reach),
        ]

    def _robot_in_the_way(self) -> bool:
        """The robot moves or has moved within :data:`STILL_FOR_S` (its tool faster than the
        person's ``offer_speed``: a pause in a motion is not its end), or holds its tool where
        they would hold the block out (within :data:`KEEP_CLEAR_M` of the handover region)."""
        hand, now = self.hand, float(self.hand.data.time)
        if hand.monitor.tool_speed > hand.params.offer_speed:
            self.robot_moved_at = now
        if self.robot_moved_at is not None and now - self.robot_moved_at < STILL_FOR_S:
            return True
        return math.dist(hand.data.site_xpos[self.scene.robot.tool_site], hand.region) < KEEP_CLEAR_M

    def _shoulder(self) -> np.ndarray:
        """Where the person's right shoulder is when they stand upright (their arm reaches from
        there: the hand's wrist points back towards it)."""
        return np.array(SHOULDER) + np.array([person_x(self.scene.model) - PELVIS_X, 0.0, 0.0])

    def _mocap_quat(self) -> np.ndarray:
        return self.hand.data.mocap_quat[self.scene.person_mocap].copy()

    def step(self, task: HandTask, events: list[dict[str, Any]]) -> HandTask | None:
        """One control period of ``task``: the hand's task after it (None once it is done).

        A hand on its way to hold a block out, or holding it out, keeps out of the robot's way
        while the robot moves for something else (its tool faster than the person's
        ``offer_speed`` within the last :data:`STILL_FOR_S`, or still within :data:`KEEP_CLEAR_M`
        of the handover region, and not coming for this block, :attr:`taking`): it goes back
        towards its rest with the block, and holds it out again once the robot has been still
        elsewhere for a second, or comes for it."""
        hand = self.hand
        d, mocap = hand.data, self.scene.person_mocap
        if task.wait_for_robot and hand.physics.in_gripper(task.part):
            return task  # the robot's fingers still hold it: the hand holds still
        if task.on_hold_leg and self._robot_in_the_way() and self.taking != task.part:
            step = hand.params.retract_speed * hand.period_s
            d.mocap_pos[mocap] = task.keep_clear(d.mocap_pos[mocap].copy(), hand.rest, step)
            return task
        at, quat, event = task.step(hand.period_s, d.mocap_pos[mocap].copy(), self._mocap_quat())
        d.mocap_pos[mocap], d.mocap_quat[mocap] = at, quat
        rate = task.spin_rate
        if rate:  # the part turns on the still palm, about the palm's normal through its origin
            T_hand = pose_matrix(at, _quat_matrix(quat))
            rel = np.linalg.inv(T_hand) @ self.lookups.part_matrix(task.part)
            rel[:3, :3] = _about_z(rate * hand.period_s) @ rel[:3, :3]
            hand.physics.hand_grasps(task.part, rel)
        if event == "replan":  # the hand holds still: carry the part from here
            pos, yaw, surface, place, purpose = self._pending
            spin = self._regrip_angle(task.part, pos, yaw, at, quat)
            if spin:  # first turn it on the palm, then plan again from there
                spin_s = abs(spin) / TURN_SPEED
                legs = [Move(at, quat, 0.0, spin_s, spin=spin), Move(at, quat, 0.0, 0.06, "replan")]
            else:
                legs = self._put_legs(task.part, pos, yaw, at, quat, surface, True)
            carry = HandTask(task.part, legs, place)
            carry.purpose = purpose
            return carry
        if event == "take":
            hand.grasp(task.part, pose_matrix(at, _quat_matrix(quat)))
        elif event in ("place", "let_go"):
            hand.physics.hand_releases(task.part, task.place if event == "place" else None)
        if event is not None:
            events.append({"event": "person", "action": event, "part": task.part})
        return None if task.done else task


def _quat_matrix(quat: np.ndarray) -> np.ndarray:
    mat = np.zeros(9)
    mujoco.mju_quat2Mat(mat, quat)
    return mat.reshape(3, 3)


def _about_z(angle: float) -> np.ndarray:
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def _levelling(rot: np.ndarray, column: int | None = None) -> np.ndarray:
    """The smallest rotation that turns axis ``column`` of ``rot`` (default: the one nearest the
    vertical) vertical, up or down."""
    if column is None:
        column = int(np.argmax(np.abs(rot[2])))
    axis = rot[:, column] * np.sign(rot[2, column])
    up = np.array([0.0, 0.0, 1.0])
    cross, dot = np.cross(axis, up), float(axis @ up)
    if float(np.linalg.norm(cross)) < 1e-12:
        return np.eye(3)
    skew = np.array([[0.0, -cross[2], cross[1]], [cross[2], 0.0, -cross[0]], [-cross[1], cross[0], 0.0]])
    return np.eye(3) + skew + skew @ skew / (1.0 + dot)


def part_corners(scene: SceneModel, part: str) -> np.ndarray:
    """The corners of the part's colliding geoms' bounding boxes, in the part's body frame (n, 3)."""
    m = scene.model
    out = []
    for g in scene.part_geoms[part]:
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, m.geom_quat[g])
        centre, half = m.geom_aabb[g][:3], m.geom_aabb[g][3:]
        signs = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
        out.append(m.geom_pos[g] + (centre + signs * half) @ rot.reshape(3, 3).T)
    return np.concatenate(out) if out else np.zeros((1, 3))
