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
        self._right_palm, self._left_palm = (
            ik.site(f"{PREFIX}right_palm").id,
            ik.site(f"{PREFIX}left_palm").id,
        )
        self._left_shoulder = ik.body(f"{PREFIX}left_upperarm_virtual").id
        self._jac = np.zeros((12, ik.nv))  # the right palm's 6 rows, then the left palm's
        self._err = np.zeros(12)
        tol = self.tolerance
        weighted = [tol.position_m**2, (tol.rotation_weight * tol.angle_rad) ** 2]
        # right position, orientation, left position, orientation (the left hand: 4 and 10 times looser)
        self._err_bound = [*weighted, 16 * weighted[0], 100 * weighted[1]]
        self._hang_to_rest = np.zeros(4)
        mujoco.mju_mulQuat(self._hang_to_rest, np.array([0.5, 0.5, 0.5, 0.5]), LEFT_REST)  # hang⁻¹ rest
        self._pull_gain = self.posture.gain
        self._left_target = np.zeros(3)  # where the left palm goes (for where the trunk is)
        self._quat, self._vel = np.zeros(4), np.zeros(3)
        self._gram, self._step, self._no_pull = np.zeros((12, 12)), np.zeros(12), np.zeros(ik.nq)
        self._elbow_chain = [ik.body(f"{PREFIX}right_{b}").id for b in ("upperarm", "lowerarm", "hand")]
        self._elbow_jac = np.zeros((3, ik.nv))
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
        self.iterations = self._solve(pos.copy(), quat.copy(), iterations or self.tolerance.iterations)
        self._target = target
        self._pose()

    def _solve(self, pos: Vector, quat: Vector, iterations: int) -> int:
        """Damped least squares for both palms, from the last solution; returns the iterations it
        took. A step from a small error (:data:`SMALL`: a hand that moved for a period) is the last
        of its period: :attr:`converged` is then False and the next period checks it, rather than
        this one spending a second solve to confirm it."""
        m, d, q, tol = self.ik, self.ik_data, self.q, self.tolerance
        jac, err, left_target, gram, step = self._jac, self._err, self._left_target, self._gram, self._step
        previous = math.inf
        for done in range(iterations):
            d.qpos[:] = q
            mujoco.mj_kinematics(m, d)
            left_quat = self._place_left(d.xpos[self._left_shoulder])
            self._error(err[:6], self._right_palm, pos, quat)
            self._error(err[6:], self._left_palm, left_target, left_quat)
            e = err.tolist()
            squares = [e[i] ** 2 + e[i + 1] ** 2 + e[i + 2] ** 2 for i in (0, 3, 6, 9)]
            if all(sq <= bound for sq, bound in zip(squares, self._err_bound, strict=True)):
                self.converged = True
                return done
            total = sum(sq / bound for sq, bound in zip(squares, self._err_bound, strict=True))
            if total > STALLED * previous:  # no better than the last step: near, as near as it
                self.converged = total <= NEAR  # gets; far, on
                return done  # the next period again
            previous = total
            small = all(sq <= SMALL * bound for sq, bound in zip(squares, self._err_bound, strict=True))
            mujoco.mj_comPos(m, d)
            mujoco.mj_jacSite(m, d, jac[0:3], jac[3:6], self._right_palm)
            mujoco.mj_jacSite(m, d, jac[6:9], jac[9:12], self._left_palm)
            jac[6:, : self._trunk] = 0.0  # the left hand follows the trunk, it does not move it
            jac[3:6] *= tol.rotation_weight
            jac[9:12] *= tol.rotation_weight
            # towards the posture (once the palms are nearly there: it would slow them down), in
            # the null space of the palms' tasks: dq = pull + W^-1 J^T (J W^-1 J^T + λI)^-1 (e - J pull);
            # a joint the step would take past a limit stops there, and the others make up for it
            inv_stiffness = self._inv_stiffness
            pull = self._posture_pull(q) if small else self._no_pull
            for _ in range(3):
                weighted = jac * inv_stiffness  # J W^-1
                np.matmul(weighted, jac.T, out=gram)
                gram.flat[:: len(gram) + 1] += tol.damping
                mujoco.mju_cholFactor(gram, 0.0)
                mujoco.mju_cholSolve(step, gram, err - jac @ pull)
                moved = q + pull + weighted.T @ step
                over = (moved < self.lower) | (moved > self.upper)
                if not over.any():
                    break
                # those joints stop at their limit (their step is fixed, in pull), the rest re-solve
                over &= inv_stiffness > 0.0
                pull = np.where(over, np.clip(moved, self.lower, self.upper) - q, pull)
                inv_stiffness = np.where(over, 0.0, inv_stiffness)
            if not small:  # a far target: in steps the linearisation holds for
                moved -= q
                largest = float(np.abs(moved).max())
                if largest > MAX_STEP:
                    moved *= MAX_STEP / largest
                moved += q
            np.clip(moved, self.lower, self.upper, out=q)
            if small:
                break
        self.converged = False
        return done + 1

    def _posture_pull(self, q: Vector) -> Vector:
        """The change of the joints towards the preferred posture: the joints' preferred angles,
        and the right elbow towards a point below and outside the middle of the arm (down and
        out) through the arm's joints alone (the solve keeps it out of the palms' way)."""
        m, d = self.ik, self.ik_data
        pull = self._pull_gain * (self._preferred - q)
        shoulder, elbow, wrist = (d.xpos[b] for b in self._elbow_chain)
        towards = ELBOW_GAIN * ((shoulder + wrist) / 2 + ELBOW_OUT_DOWN - elbow)
        jac = self._elbow_jac
        mujoco.mj_jacBody(m, d, jac, None, self._elbow_chain[1])
        jac[:, : self._trunk] = 0.0
        weighted = jac * self._inv_stiffness
        gram = weighted @ jac.T
        gram.flat[::4] += self.tolerance.damping
        mujoco.mju_cholFactor(gram, 0.0)
        mujoco.mju_cholSolve(towards, gram, towards.copy())
        return pull + weighted.T @ towards

    def _place_left(self, shoulder: Vector) -> Vector:
        """Where the left palm goes for where the left shoulder is (into ``_left_target``), and its
        orientation (see :data:`LEFT_HANG_X`)."""
        x, y, z = float(shoulder[0]), float(shoulder[1]) - LEFT_OUT, float(shoulder[2])
        target = self._left_target
        on_table = min(1.0, max(0.0, (self._hang_x - x) / (self._hang_x - self._rest_x)))
        on_table = _smooth(on_table)
        if on_table == 0.0:
            target[:] = (x, y, z - LEFT_HANG_BELOW)
            return LEFT_HANG
        rest = (min(self._rest_x_max, x - LEFT_REST_AHEAD), y, LEFT_REST_HEIGHT)
        if on_table == 1.0:
            target[:] = rest
            return LEFT_REST
        # up first, above the table's top, then over it and down onto it
        hang = (x, y, z - LEFT_HANG_BELOW)
        up, over = _smooth(min(1.0, 2.0 * on_table)), _smooth(max(0.0, (on_table - 0.3) / 0.7))
        target[0] = hang[0] + over * (rest[0] - hang[0])
        target[1] = y
        target[2] = (
            hang[2] + up * (rest[2] + LEFT_ARC - hang[2]) - _smooth(max(0.0, 2.0 * on_table - 1.0)) * LEFT_ARC
        )
        quat = np.zeros(4)
        mujoco.mju_mulQuat(quat, LEFT_HANG, _pow(self._hang_to_rest, on_table))
        return quat

    def _error(self, out: Vector, site: int, pos: Vector, quat: Vector) -> None:
        """The pose error of a palm: its position's, then its orientation's (a rotation vector in
        the world frame, weighted)."""
        d, current, local = self.ik_data, self._quat, self._vel
        np.subtract(pos, d.site_xpos[site], out=out[:3])
        mujoco.mju_mat2Quat(current, d.site_xmat[site])
        mujoco.mju_subQuat(local, quat, current)  # current ⊗ exp(local) = target
        local *= self.tolerance.rotation_weight
        mujoco.mju_rotVecQuat(out[3:], local, current)

    def _pose(self) -> None:
        """Write the solution into the scene's bodies: each joint's turn about its axis, after the
        body's frame with the joint at zero."""
        half = self.q / 2  # the IK model's qpos is in the order of its joints
        self.model.body_quat[self._bodies] = (
            np.cos(half)[:, None] * self._turn_a + np.sin(half)[:, None] * self._turn_b
        )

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
