"""The person's arms follow their hand: inverse kinematics on the human model, every control period.

The world moves the mocap body ``person_hand`` — where the person's behaviour
(:mod:`~hrc.scenes.person`, :mod:`~hrc.scenes.person_blocks`) wants their palm, and what a part
they hold is welded to. :class:`PersonArm` then solves the human model's joints so that the
site ``person_right_palm`` of their right hand is at that pose, with the shoulder, elbow and wrist
following, and poses the scene's copy of the body (:mod:`~hrc.scenes.person_model`) by writing its
bodies' frames into the model: the body has no joints in the physics, so it costs no physics step.

The solver is a damped least squares on the IK's copy of the body (:func:`person_ik_model`):
the hand's pose error (position, and orientation as a rotation vector) is reduced through a
weighted pseudo-inverse of its Jacobian, the weights making the trunk stiffer than the arm (the
person leans over the table only for what the arm cannot reach), and a preferred posture
(:class:`Posture`: upright, elbow bent, down and out, wrist straight) is pulled towards in the
task's null space, with the right elbow pulled down and out. It starts from the last period's
solution and stops when the palm is within 0.5 mm and 0.3° of its target, or after one step from
within 1 cm and 6° (a hand that moved for a period: one iteration, none while the hand stands
still); joints stop at their limits, the others making up for it. The left hand hangs beside the
thigh while the person stands upright and rests palm down on the table once they lean over it;
it follows the trunk (it does not move it)::

    arm = PersonArm(scene)        # a SceneModel with a person
    arm.reset()                   # after the hand is put at rest: the posture at rest
    arm.follow()                  # every control period, after the hand moved
    arm.palm_error()              # (m, rad): the palm from its target
    arm.clearance(data, held={"block_red"})   # the closest the arms come to anything else
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

import mujoco
import numpy as np
import numpy.typing as npt

from hrc.errors import SceneError

from .person_model import PELVIS_X, PREFIX, TRUNK_JOINTS, person_ik_model, person_x
from .scene_model import SceneModel

Vector = npt.NDArray[np.float64]

#: How much each joint resists moving in the solve (the weighted pseudo-inverse's weights): the
#: trunk and the clavicle much more than the arm, so that the person leans only when they must.
STIFFNESS = {
    "lean": 12.0,
    "middle_lumbar_Z": 25.0,
    "middle_lumbar_X": 60.0,
    "middle_thoracic_Y": 25.0,
    "right_clavicle_joint_X": 30.0,
    "right_wrist_Z": 2.0,
    "right_wrist_X": 2.0,
    "left_wrist_Z": 2.0,
    "left_wrist_X": 2.0,
}


#: Limits the solver keeps inside the model's (rad): the elbows never lock straight — a straight
#: arm is singular, and a person stretching further leans rather than lock their elbow; the spine
#: bends sideways and twists only so far.
SOLVER_LIMITS = {
    "right_elbow_Z": (0.2, math.inf),
    "left_elbow_Z": (0.1, math.inf),
    "middle_lumbar_X": (-0.2, 0.2),  # a side bend of at most 11°: they lean forward and turn
    "middle_thoracic_Y": (-0.7, 0.7),
}


@dataclass(frozen=True)
class Posture:
    """The posture the solver prefers where the hand's pose leaves it free (rad; unprefixed joint
    names; a joint not named prefers 0): upright, the elbow bent and pointing down and out, the
    forearm half turned, the wrist straight. ``gain`` is the share of the way to it taken per
    iteration, within the task's null space."""

    angles: dict[str, float] = field(
        default_factory=lambda: {
            "right_shoulder_Z": 0.3,
            "right_shoulder_X": 0.25,
            "right_shoulder_Y": -0.3,
            "right_elbow_Z": 1.3,
            "right_elbow_Y": 0.9,
            "left_shoulder_Z": 0.3,
            "left_shoulder_X": 0.25,
            "left_elbow_Z": 0.5,
            "left_elbow_Y": 1.5,
        }
    )
    gain: float = 0.05


@dataclass(frozen=True)
class Tolerance:
    """When the solve stops: the palm this close to its target, or after ``iterations`` (a step from
    within twenty times these errors is the period's last: the next period checks it)."""

    position_m: float = 0.0005
    angle_rad: float = 0.005
    iterations: int = 6
    #: m per rad: how an orientation error counts against a position error
    rotation_weight: float = 0.25
    #: m²: the damping of the least squares (it bounds a step near a stretched arm)
    damping: float = 1e-4


#: A step from within this many times the tolerance (squared: 20 times the distance, 1 cm, 6°)
#: is the period's last: one Newton step from there leaves at most a millimetre or two (the next
#: period goes on from there).
SMALL = 400.0
#: A step that leaves the palms' error above this share of the last one's ends the solve: the
#: target is out of reach (the pose is as near as it gets until the target moves).
STALLED = 0.9
#: ... and it counts as converged if the error is then within this many times the tolerance
#: (squared, summed over both palms' position and orientation): else the next period goes on.
NEAR = 100.0
#: The largest change of a joint in one iteration (rad).
MAX_STEP = 0.25

#: Where the right elbow is pulled, in the null space of the palms' tasks: this far below and to
#: the person's right (+y) of the middle of the line from shoulder to wrist (m), by this share of
#: the way per iteration — the elbow down and out.
ELBOW_OUT_DOWN, ELBOW_GAIN = np.array([0.0, 0.15, -0.12]), 0.15

#: Where the left hand goes: it hangs beside the thigh, the palm to it, while the person stands
#: upright (their left shoulder beyond ``LEFT_HANG_X``); it rests palm down on the table, ahead of
#: and outside the shoulder but not nearer the person than ``LEFT_REST_X_MAX`` (the table's edge),
#: once they lean over the table (the shoulder within ``LEFT_REST_X``); in between it rises above
#: the table's top first (``LEFT_ARC`` above where it rests), then goes over it and down (m).
#: (The x values are for the workcell's person, whose pelvis is at x = 1.45; a scene that stands them
#: elsewhere, ``hrc_person_x``, moves them with the person.)
LEFT_HANG_BELOW, LEFT_HANG_X, LEFT_REST_X = 0.6, 1.425, 1.36
LEFT_REST_HEIGHT, LEFT_REST_AHEAD, LEFT_OUT, LEFT_REST_X_MAX, LEFT_ARC = 0.032, 0.05, 0.03, 1.25, 0.1
#: The left palm hanging (its x axis, to the wrist, up; the palm to the thigh, +y) and resting palm
#: down (the wrist towards the person), w x y z.
LEFT_HANG = np.array([0.5, -0.5, -0.5, -0.5])
LEFT_REST = np.array([0.0, 1.0, 0.0, 0.0])


class PersonArm:
    """The person's arms, posed every control period from where their hand is to be (see the
    module's docstring)."""

    def __init__(self, scene: SceneModel, posture: Posture | None = None, tolerance: Tolerance | None = None):
        self.scene, self.model, self.data = scene, scene.model, scene.data
        self.posture, self.tolerance = posture or Posture(), tolerance or Tolerance()
        self.present = (
            scene.has_person
            and mujoco.mj_name2id(scene.model, mujoco.mjtObj.mjOBJ_BODY, f"{PREFIX}stance") >= 0
        )
        shift = person_x(scene.model) - PELVIS_X  # where the scene stands the person
        self._hang_x, self._rest_x = LEFT_HANG_X + shift, LEFT_REST_X + shift
        self._rest_x_max = LEFT_REST_X_MAX + shift
        self.ik = ik = person_ik_model(PELVIS_X + shift)
        self.ik_data = mujoco.MjData(ik)
        names = [ik.joint(j).name[len(PREFIX) :] for j in range(ik.njnt)]  # in dof order
        self._inv_stiffness = np.array([1.0 / STIFFNESS.get(n, 1.0) for n in names])
        self._preferred = np.array([self.posture.angles.get(n, 0.0) for n in names])
        self._trunk = len(TRUNK_JOINTS)  # the first dofs (the body's tree order): the trunk's
        if names[: self._trunk] != list(TRUNK_JOINTS):
            raise SceneError(f"the IK model's first joints are not the trunk's {TRUNK_JOINTS}: {names}")
        right_palm, left_palm = ik.site(f"{PREFIX}right_palm").id, ik.site(f"{PREFIX}left_palm").id
        if sorted((right_palm, left_palm)) != list(range(ik.nsite)):
            raise SceneError("the IK model's sites are not its two palms'")
        self._right_palm, self._left_palm = right_palm, left_palm
        self._left_shoulder = ik.body(f"{PREFIX}left_upperarm_virtual").id
        tol, d, nv = self.tolerance, self.ik_data, ik.nv
        # The solve's rows: the palms' positions (0:6), then their orientations (6:12), each palm's
        # three at 3 x its site's id (the order of site_xpos); then the right elbow's position
        # (12:15, for the posture's pull). Its Jacobian is taken as MuJoCo gives it and multiplied by
        # ``_rows``: the left hand and the elbow's pull follow the trunk, they do not move it.
        self._jac, self._weighted = np.zeros((15, nv)), np.zeros((15, nv))
        self._rows = np.ones((15, nv))
        self._err = np.zeros(12)
        self._err_pos = self._err[:6].reshape(2, 3)
        self._targets, self._hand_targets = np.zeros((2, 3)), np.zeros((2, 4))  # (rows: sites)
        positions = {site: slice(3 * site, 3 * site + 3) for site in (right_palm, left_palm)}
        turns = {site: slice(6 + 3 * site, 9 + 3 * site) for site in (right_palm, left_palm)}
        self._jac_right = (self._jac[positions[right_palm]], self._jac[turns[right_palm]])
        self._jac_left = (self._jac[positions[left_palm]], self._jac[turns[left_palm]])
        self._err_right, self._err_left = self._err[turns[right_palm]], self._err[turns[left_palm]]
        self._right_target, self._left_target = self._targets[right_palm], self._targets[left_palm]
        self._right_hand_target = self._hand_targets[right_palm]
        self._left_hand_target = self._hand_targets[left_palm]
        self._rows[positions[left_palm], : self._trunk] = 0.0
        self._rows[turns[left_palm], : self._trunk] = 0.0
        self._rows[12:, : self._trunk] = 0.0
        self._palm_jac, self._palm_weighted = self._jac[:12], self._weighted[:12]
        self._elbow_jac, self._elbow_weighted = self._jac[12:], self._weighted[12:]
        # An orientation counts rotation_weight m per rad against a position: in this form, where
        # the rows are not scaled, in the damping (with S the rows' scale, W⁻¹(SJ)ᵀ(SJW⁻¹(SJ)ᵀ + λI)⁻¹Se
        # = W⁻¹Jᵀ(JW⁻¹Jᵀ + λS⁻²)⁻¹e; without damping the rows' scale would not matter).
        self._damping = np.diag([tol.damping] * 6 + [tol.damping / tol.rotation_weight**2] * 6)
        self._elbow_damping = tol.damping * np.eye(3)
        # when the solve stops: position of site 0, of site 1, orientation of site 0, of site 1 (the
        # left hand: 4 and 10 times looser)
        looser = {right_palm: (1.0, 1.0), left_palm: (16.0, 100.0)}
        self._err_bound = (
            *(tol.position_m**2 * looser[s][0] for s in (0, 1)),
            *(tol.angle_rad**2 * looser[s][1] for s in (0, 1)),
        )
        # A palm's orientation is worked out from its hand's frame (mj_kinematics gives the bodies'
        # quaternions, a site only its matrix): the hand's target is the palm's, turned back by the
        # site's frame in the hand.
        self._site_inv: dict[int, Vector] = {}
        for site in (right_palm, left_palm):
            self._site_inv[site] = np.zeros(4)
            mujoco.mju_negQuat(self._site_inv[site], ik.site_quat[site])
        self._left_hang, self._left_rest = np.zeros(4), np.zeros(4)  # the left hand's, for LEFT_HANG, _REST
        mujoco.mju_mulQuat(self._left_hang, LEFT_HANG, self._site_inv[left_palm])
        mujoco.mju_mulQuat(self._left_rest, LEFT_REST, self._site_inv[left_palm])
        self._hang_to_rest = np.zeros(4)
        mujoco.mju_mulQuat(self._hang_to_rest, np.array([0.5, 0.5, 0.5, 0.5]), LEFT_REST)  # hang⁻¹ rest
        # the IK data's arrays the solve reads (views: MjData keeps its buffers)
        self._qpos, self._site_xpos = d.qpos, d.site_xpos
        self._right_hand = d.xquat[ik.site_bodyid[right_palm]]
        self._left_hand = d.xquat[ik.site_bodyid[left_palm]]
        self._shoulder_pos = d.xpos[self._left_shoulder]
        self._elbow = ik.body(f"{PREFIX}right_lowerarm").id
        self._elbow_chain = tuple(
            d.xpos[ik.body(f"{PREFIX}right_{b}").id] for b in ("upperarm", "lowerarm", "hand")
        )
        self._elbow_out = tuple(ELBOW_OUT_DOWN.tolist())
        self._pull_gain = self.posture.gain
        self._quat, self._vel = np.zeros(4), np.zeros(3)
        self._gram, self._step, self._rhs = np.zeros((12, 12)), np.zeros(12), np.zeros(12)
        self._elbow_gram, self._elbow_step = np.zeros((3, 3)), np.zeros(3)
        self._pull, self._no_pull, self._pulled = np.zeros(ik.nq), np.zeros(ik.nq), np.zeros(ik.nq)
        self._held, self._moved, self._clipped = np.zeros(ik.nq), np.zeros(ik.nq), np.zeros(ik.nq)
        self.converged = False
        self.lower, self.upper = ik.jnt_range[:, 0].copy(), ik.jnt_range[:, 1].copy()
        for i, name in enumerate(names):  # the solver's own limits, inside the model's
            low, high = SOLVER_LIMITS.get(name, (-math.inf, math.inf))
            self.lower[i], self.upper[i] = max(self.lower[i], low), min(self.upper[i], high)
        self.q = np.zeros(ik.nq)
        self.iterations = 0  # of the last solve
        self._target: tuple[float, ...] | None = None  # the hand's target the posture is for
        # each joint's body turns about the joint's axis: body_quat = rest ⊗ (cos θ/2, sin θ/2 axis),
        # i.e. cos θ/2 · A + sin θ/2 · B with A, B from the rest frame's left-multiplication matrix
        bodies = ik.jnt_bodyid.copy()
        rest, axes = ik.body_quat[bodies], ik.jnt_axis
        w, x, y, z = rest.T
        left = np.stack(
            [np.stack(r, axis=-1) for r in ([w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w])],
            axis=1,
        )  # (joints, 4, 4)
        self._turn_a, self._turn_b = left[:, :, 0], np.einsum("nij,nj->ni", left[:, :, 1:], axes)
        self._half, self._cos, self._sin = np.zeros(ik.nq), np.zeros(ik.nq), np.zeros(ik.nq)
        self._cos_column, self._sin_column = self._cos[:, None], self._sin[:, None]
        self._body_quat, self._turn = np.zeros((ik.nq, 4)), np.zeros((ik.nq, 4))
        self._bodies = (
            np.array([scene.model.body(ik.body(b).name).id for b in bodies]) if self.present else bodies
        )
        self._palm = scene.model.site(f"{PREFIX}right_palm").id if self.present else -1
        self._obstacles: np.ndarray | None = None

    # -- the posture -------------------------------------------------------------------------------
    def reset(self) -> None:
        """The posture for where the hand is now (at rest), solved from the preferred one."""
        if not self.present:
            return
        self.q[:] = self._preferred
        self._target = None
        self.follow(iterations=300)
        if not self.iterations:  # already there: follow() poses only what it moved
            self._pose()

    def follow(self, iterations: int | None = None) -> None:
        """Solve the arms for the hand's target (the mocap body ``person_hand``) and pose the body;
        nothing to do while the target stands still."""
        if not self.present:
            return
        d, mocap = self.data, self.scene.person_mocap
        pos, quat = d.mocap_pos[mocap], d.mocap_quat[mocap]
        target = (*pos.tolist(), *quat.tolist())
        if self.converged and target == self._target:
            self.iterations = 0
            return
        self.iterations = self._solve(pos, quat, iterations or self.tolerance.iterations)
        self._target = target
        if self.iterations:  # (none: the posture is the last one)
            self._pose()

    def _solve(self, pos: Vector, quat: Vector, iterations: int) -> int:
        """Damped least squares for both palms, from the last solution; returns the iterations it
        took. A step from a small error (:data:`SMALL`: a hand that moved for a period) is the last
        of its period: :attr:`converged` is then False and the next period checks it, rather than
        this one spending a second solve to confirm it."""
        m, d, q = self.ik, self.ik_data, self.q
        jac, (b0, b1, b2, b3) = self._jac, self._err_bound
        right, left = self._jac_right, self._jac_left
        self._right_target[:] = pos
        mujoco.mju_mulQuat(self._right_hand_target, quat, self._site_inv[self._right_palm])
        previous = math.inf
        for done in range(iterations):
            self._qpos[:] = q
            mujoco.mj_kinematics(m, d)
            self._place_left()
            e0, e1, e2, e3, e4, e5, e6, e7, e8, e9, e10, e11 = self._errors()
            # the squared errors: position of site 0, of site 1, orientation of site 0, of site 1
            pos_0, pos_1 = e0 * e0 + e1 * e1 + e2 * e2, e3 * e3 + e4 * e4 + e5 * e5
            rot_0, rot_1 = e6 * e6 + e7 * e7 + e8 * e8, e9 * e9 + e10 * e10 + e11 * e11
            if pos_0 <= b0 and pos_1 <= b1 and rot_0 <= b2 and rot_1 <= b3:
                self.converged = True
                return done
            total = pos_0 / b0 + pos_1 / b1 + rot_0 / b2 + rot_1 / b3
            if total > STALLED * previous:  # no better than the last step: near, as near as it
                self.converged = total <= NEAR  # gets; far, on
                return done  # the next period again
            previous = total
            small = (
                pos_0 <= SMALL * b0 and pos_1 <= SMALL * b1 and rot_0 <= SMALL * b2 and rot_1 <= SMALL * b3
            )
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, right[0], right[1], self._right_palm)
            mujoco.mj_jacSite(m, d, left[0], left[1], self._left_palm)
            if small:
                mujoco.mj_jacBody(m, d, self._elbow_jac, None, self._elbow)
            jac *= self._rows
            np.multiply(jac, self._inv_stiffness, out=self._weighted)  # J W^-1
            # towards the posture (once the palms are nearly there: it would slow them down), in
            # the null space of the palms' tasks
            moved = self._step_to(q, self._posture_pull(q) if small else self._no_pull)
            if not small:  # a far target: in steps the linearisation holds for
                moved -= q
                largest = float(np.abs(moved).max())
                if largest > MAX_STEP:
                    moved *= MAX_STEP / largest
                moved += q
                np.clip(moved, self.lower, self.upper, out=q)
            else:
                q[:] = moved
                break
        self.converged = False
        return done + 1

    def _step_to(self, q: Vector, pull: Vector) -> Vector:
        """The joints after one step, within their limits (into ``_clipped``):
        dq = pull + W^-1 J^T (J W^-1 J^T + Λ)^-1 (e - J pull), Λ the damping (``_damping``). A joint
        the step would take past a limit stops there (its step is fixed, in pull), and the others
        make up for it."""
        jac, weighted, step, rhs = self._palm_jac, self._palm_weighted, self._step, self._rhs
        gram, moved, clipped = self._gram, self._moved, self._clipped
        for attempt in range(3):
            np.dot(weighted, jac.T, out=gram)
            gram += self._damping
            mujoco.mju_cholFactor(gram, 0.0)
            np.dot(jac, pull, out=rhs)
            np.subtract(self._err, rhs, out=rhs)
            mujoco.mju_cholSolve(step, gram, rhs)
            np.dot(weighted.T, step, out=moved)
            moved += pull
            moved += q
            np.maximum(moved, self.lower, out=clipped)  # (np.clip's wrapper costs more than both)
            np.minimum(clipped, self.upper, out=clipped)
            free, held = moved.tolist(), clipped.tolist()
            if attempt == 2 or free == held:
                break
            if pull is not self._held:  # (the caller's pull is left as it is)
                np.copyto(self._held, pull)
                pull = self._held
            for j, (a, b) in enumerate(zip(free, held, strict=True)):
                if a != b:  # this joint stops at its limit, the rest re-solve without it
                    pull[j] = b - q[j]
                    weighted[:, j] = 0.0
        return clipped

    def _posture_pull(self, q: Vector) -> Vector:
        """The change of the joints towards the preferred posture (into ``_pull``): the joints'
        preferred angles, and the right elbow towards a point below and outside the middle of the
        arm (down and out) through the arm's joints alone (the solve keeps it out of the palms'
        way). Needs the elbow's rows of the solve's Jacobian."""
        pull, towards, gram, weighted = self._pull, self._elbow_step, self._elbow_gram, self._elbow_weighted
        np.subtract(self._preferred, q, out=pull)
        pull *= self._pull_gain
        shoulder, elbow, wrist = self._elbow_chain
        (sx, sy, sz), (ex, ey, ez), (wx, wy, wz) = shoulder.tolist(), elbow.tolist(), wrist.tolist()
        out_x, out_y, out_z = self._elbow_out
        towards[0] = ELBOW_GAIN * ((sx + wx) / 2 + out_x - ex)
        towards[1] = ELBOW_GAIN * ((sy + wy) / 2 + out_y - ey)
        towards[2] = ELBOW_GAIN * ((sz + wz) / 2 + out_z - ez)
        np.dot(weighted, self._elbow_jac.T, out=gram)
        gram += self._elbow_damping
        mujoco.mju_cholFactor(gram, 0.0)
        mujoco.mju_cholSolve(towards, gram, towards)
        pull += np.dot(weighted.T, towards, out=self._pulled)
        return pull

    def _place_left(self) -> None:
        """Where the left palm goes for where the left shoulder is, and how its hand is turned for
        it (into ``_left_target``, ``_left_hand_target``; see :data:`LEFT_HANG_X`)."""
        x, y, z = self._shoulder_pos.tolist()
        y -= LEFT_OUT
        target, hand = self._left_target, self._left_hand_target
        on_table = min(1.0, max(0.0, (self._hang_x - x) / (self._hang_x - self._rest_x)))
        on_table = _smooth(on_table)
        if on_table == 0.0:
            target[:] = (x, y, z - LEFT_HANG_BELOW)
            hand[:] = self._left_hang
            return
        rest = (min(self._rest_x_max, x - LEFT_REST_AHEAD), y, LEFT_REST_HEIGHT)
        if on_table == 1.0:
            target[:] = rest
            hand[:] = self._left_rest
            return
        # up first, above the table's top, then over it and down onto it
        hang = (x, y, z - LEFT_HANG_BELOW)
        up, over = _smooth(min(1.0, 2.0 * on_table)), _smooth(max(0.0, (on_table - 0.3) / 0.7))
        target[0] = hang[0] + over * (rest[0] - hang[0])
        target[1] = y
        target[2] = (
            hang[2] + up * (rest[2] + LEFT_ARC - hang[2]) - _smooth(max(0.0, 2.0 * on_table - 1.0)) * LEFT_ARC
        )
        palm = self._quat
        mujoco.mju_mulQuat(palm, LEFT_HANG, _pow(self._hang_to_rest, on_table))
        mujoco.mju_mulQuat(hand, palm, self._site_inv[self._left_palm])

    def _errors(self) -> list[float]:
        """The palms' pose errors, into ``_err`` (see the solve's rows: positions, then orientations
        as rotation vectors in the world frame) and as a list."""
        local, right, left = self._vel, self._right_hand, self._left_hand
        np.subtract(self._targets, self._site_xpos, out=self._err_pos)
        # hand ⊗ exp(local) = the hand's target: the palm's error, in the hand's frame
        mujoco.mju_subQuat(local, self._right_hand_target, right)
        mujoco.mju_rotVecQuat(self._err_right, local, right)
        mujoco.mju_subQuat(local, self._left_hand_target, left)
        mujoco.mju_rotVecQuat(self._err_left, local, left)
        return self._err.tolist()

    def _pose(self) -> None:
        """Write the solution into the scene's bodies: each joint's turn about its axis, after the
        body's frame with the joint at zero."""
        half, quat, turn = self._half, self._body_quat, self._turn
        np.multiply(self.q, 0.5, out=half)  # the IK model's qpos is in the order of its joints
        np.cos(half, out=self._cos)
        np.sin(half, out=self._sin)
        np.multiply(self._turn_a, self._cos_column, out=quat)
        np.multiply(self._turn_b, self._sin_column, out=turn)
        quat += turn
        self.model.body_quat[self._bodies] = quat

    # -- what tests and monitors ask ---------------------------------------------------------------
    def palm_error(self) -> tuple[float, float]:
        """How far the palm (site ``person_right_palm``, after ``mj_kinematics``) is from the hand's
        target: metres and radians."""
        if not self.present:
            return 0.0, 0.0
        d, mocap = self.data, self.scene.person_mocap
        err = float(np.linalg.norm(d.site_xpos[self._palm] - d.mocap_pos[mocap]))
        target = np.zeros(9)
        mujoco.mju_quat2Mat(target, d.mocap_quat[mocap])
        turn = target.reshape(3, 3) @ d.site_xmat[self._palm].reshape(3, 3).T
        angle = math.acos(max(-1.0, min(1.0, (float(np.trace(turn)) - 1.0) / 2.0)))
        return err, angle

    def clearance(
        self, data: mujoco.MjData, held: Iterable[str] = (), distmax: float = 0.05
    ) -> tuple[float, str, str]:
        """The smallest distance (m, negative: they overlap) between the person's arms and hands and
        anything that collides — the table, the fixtures, the parts other than those in ``held``
        and the robot — in ``data`` (after its kinematics), with the two geoms' names; ``distmax``
        when nothing is nearer. The arms are measured by their meshes' convex hulls."""
        m = self.model
        if self._obstacles is None:
            person = np.array([m.body(int(b)).name.startswith(PREFIX) for b in m.geom_bodyid])
            colliding = ((m.geom_contype & 3) != 0) | ((m.geom_conaffinity & 3) != 0)
            self._arm_geoms = np.flatnonzero(person & ((m.geom_conaffinity & 4) != 0))
            self._obstacles = np.flatnonzero(colliding & ~person)
        skip: set[int] = set()
        for part in held:
            skip.update(int(g) for g in self.scene.part_geoms[part])
        others = np.array([g for g in self._obstacles if int(g) not in skip])
        best = (distmax, "", "")
        if not len(others):
            return best
        # bounding spheres first: only pairs that may be nearer than distmax are measured
        gap = (
            np.linalg.norm(data.geom_xpos[self._arm_geoms][:, None] - data.geom_xpos[others][None], axis=2)
            - m.geom_rbound[self._arm_geoms][:, None]
            - m.geom_rbound[others][None]
        )
        for i, j in zip(*np.nonzero(gap < distmax), strict=True):
            a, b = int(self._arm_geoms[i]), int(others[j])
            dist = mujoco.mj_geomDistance(m, data, a, b, distmax, None)
            if dist < best[0]:
                best = (dist, m.geom(a).name, m.geom(b).name or m.body(int(m.geom_bodyid[b])).name)
        return best


def _smooth(s: float) -> float:
    """0 to 1, smooth at both ends (smoothstep)."""
    return s * s * (3.0 - 2.0 * s)


def _pow(quat: Vector, s: float) -> Vector:
    """The rotation ``quat`` (w >= 0 taken) scaled to the share ``s`` of its angle."""
    q = quat if quat[0] >= 0.0 else -quat
    angle = 2.0 * math.acos(min(1.0, float(q[0])))
    if angle < 1e-9:
        return np.array([1.0, 0.0, 0.0, 0.0])
    axis = q[1:] / math.sin(angle / 2)
    half = s * angle / 2
    return np.array([math.cos(half), *(math.sin(half) * axis)])
