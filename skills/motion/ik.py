"""Inverse kinematics of the tool site with mink: a pose target, solved by iterating differential IK."""

from __future__ import annotations

from dataclasses import dataclass

import mink
import mujoco
import numpy as np
import numpy.typing as npt

from .arm_model import ArmModel
from .exceptions import Unreachable
from .orientation import as_rotation_matrix, rotation_angle


@dataclass(frozen=True)
class IKResult:
    """A solved IK problem.

    Attributes:
        q: Joint positions reaching the target, within the position limits, shape (dof,).
        pos_error: Remaining distance of the tool to the target position, in m.
        rot_error: Remaining angle to the target orientation, in rad.
        iterations: Differential IK steps taken.
    """

    q: np.ndarray
    pos_error: float
    rot_error: float
    iterations: int


def _vector(value: npt.ArrayLike, n: int, what: str) -> np.ndarray:
    v = np.asarray(value, dtype=float)
    if v.shape != (n,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} must be {n} finite numbers, got {np.asarray(value).tolist()}")
    return v


class IKSolver:
    """Bring the robot's tool site to a target pose.

    Each step solves mink's differential IK (a QP) for a tool pose task, a weak posture task and
    the joint position and velocity limits, then integrates the velocity for ``dt``. It stops when
    the tool is within tolerance. When the error stops improving for ``patience`` steps (a local
    minimum at the joint limits, or a target out of reach) it starts again from the next of
    ``restarts`` fixed seeds, drawn once inside the limits from a generator seeded with ``seed``;
    it gives up with :class:`Unreachable` when the seeds or the budget of ``max_iters`` steps in
    all are used up.

    Example:

    .. code-block:: python

        arm = ArmModel(load_robot_spec("panda"))
        ik = IKSolver(arm)
        down = np.diag([1.0, -1.0, -1.0])                # tool z axis pointing down
        result = ik.solve([0.5, 0.0, 0.3], down, q_init=arm.spec.home)
        result.q, result.pos_error, result.iterations

    Args:
        arm: The arm-only model.
        position_cost: Cost of the tool position error (per m).
        orientation_cost: Cost of the tool orientation error (per rad).
        posture_cost: Cost of the distance to the posture (per rad); small, it only resolves redundancy.
        lm_damping: Levenberg-Marquardt damping of the pose task; 1.0 lets the velocity settle on
            unreachable targets instead of chattering.
        dt: Integration step in s; with the velocity limit it bounds a step to ``v_max * dt``.
        limit_margin: Distance kept from the position limits, in rad (m for slide joints).
        max_iters: Default budget of steps, over all starts.
        patience: Steps without improvement of the error after which a start has failed.
        restarts: Further starts tried after the first one fails.
        seed: Seed of the generator of the restart configurations.
        solver: QP solver of qpsolvers.
    """

    def __init__(
        self,
        arm: ArmModel,
        *,
        position_cost: float = 1.0,
        orientation_cost: float = 1.0,
        posture_cost: float = 1e-3,
        lm_damping: float = 1.0,
        dt: float = 0.2,
        limit_margin: float = 0.005,
        max_iters: int = 600,
        patience: int = 10,
        restarts: int = 16,
        seed: int = 0,
        solver: str = "daqp",
    ):
        if not 0.0 < dt <= 1.0:
            raise ValueError(f"dt must be in (0, 1] s, got {dt}")
        if limit_margin <= 0.0 or np.any(2 * limit_margin >= arm.upper - arm.lower):
            raise ValueError(
                f"limit_margin must be positive and under half of every joint range, got {limit_margin}"
            )
        if max_iters < 1 or patience < 1 or restarts < 0:
            raise ValueError(
                f"max_iters and patience must be at least 1 and restarts at least 0, "
                f"got {max_iters}, {patience} and {restarts}"
            )
        self.arm = arm
        self.dt = dt
        self.max_iters = max_iters
        self.patience = patience
        self.solver = solver
        self.seed_lower = arm.lower + limit_margin
        self.seed_upper = arm.upper - limit_margin
        self.restart_seeds = np.random.default_rng(seed).uniform(
            self.seed_lower, self.seed_upper, (restarts, arm.dof)
        )
        self.configuration = mink.Configuration(arm.model, arm.spec.home)
        self.pose_task = mink.FrameTask(
            arm.spec.tool_site,
            "site",
            position_cost=position_cost,
            orientation_cost=orientation_cost,
            lm_damping=lm_damping,
        )
        self.posture_task = mink.PostureTask(arm.model, cost=posture_cost)
        self.tasks = [self.pose_task, self.posture_task]
        velocity = dict(zip(arm.spec.arm_joints, arm.spec.limits.velocity, strict=True))
        self.limits = [
            mink.ConfigurationLimit(arm.model, min_distance_from_limits=limit_margin),
            mink.VelocityLimit(arm.model, velocity),
        ]
        self._site = arm.tool_site_id
        self._quat = np.empty(4)

    def solve(
        self,
        pos: npt.ArrayLike,
        rot: npt.ArrayLike,
        q_init: npt.ArrayLike,
        pos_tol: float = 1e-3,
        rot_tol: float = float(np.deg2rad(1.0)),
        max_iters: int | None = None,
        posture: npt.ArrayLike | None = None,
        restarts: int | None = None,
    ) -> IKResult:
        """Joint positions that put the tool at ``pos`` with orientation ``rot``.

        Args:
            pos: Target position of the tool site in the world, in m.
            rot: Target orientation: a (3, 3) rotation matrix or a wxyz quaternion.
            q_init: Start of the iteration (clipped into the limits less the margin).
            pos_tol: Position tolerance in m.
            rot_tol: Orientation tolerance in rad.
            max_iters: Budget of steps over all starts (default: the solver's).
            posture: Posture that resolves redundancy (default: the spec's home).
            restarts: How many of the solver's restart seeds to try after ``q_init`` (default: all;
                0 keeps the solution on the branch of ``q_init``, as a path following a line needs).

        Raises:
            Unreachable: The error stopped improving, or the cap was reached, before the tolerance.
            ValueError: An argument has the wrong shape or is not finite.
        """
        dof = self.arm.dof
        target_pos = _vector(pos, 3, "target position")
        target_rot = as_rotation_matrix(rot)
        q0 = np.clip(_vector(q_init, dof, "q_init"), self.seed_lower, self.seed_upper)
        q_posture = self.arm.spec.home if posture is None else _vector(posture, dof, "posture")
        if pos_tol <= 0.0 or rot_tol <= 0.0:
            raise ValueError(f"tolerances must be positive, got pos_tol={pos_tol} and rot_tol={rot_tol}")

        mujoco.mju_mat2Quat(self._quat, target_rot.reshape(9))
        self.pose_task.set_target(mink.SE3(wxyz_xyz=np.concatenate([self._quat, target_pos])))
        self.posture_task.set_target(q_posture)
        budget = self.max_iters if max_iters is None else int(max_iters)
        iterations = 0
        best: tuple[float, float] = (np.inf, np.inf)
        seeds = self.restart_seeds if restarts is None else self.restart_seeds[: max(0, restarts)]
        for start in (q0, *seeds):
            done, errors, steps = self._descend(
                start, target_pos, target_rot, pos_tol, rot_tol, budget - iterations
            )
            iterations += steps
            if done:
                q = np.clip(self.configuration.data.qpos, self.arm.lower, self.arm.upper)
                return IKResult(q, errors[0], errors[1], iterations)
            if errors[0] / pos_tol + errors[1] / rot_tol < best[0] / pos_tol + best[1] / rot_tol:
                best = errors
            if iterations >= budget:
                break
        raise Unreachable(best[0], best[1], iterations)

    def _descend(
        self,
        q_start: np.ndarray,
        target_pos: np.ndarray,
        target_rot: np.ndarray,
        pos_tol: float,
        rot_tol: float,
        budget: int,
    ) -> tuple[bool, tuple[float, float], int]:
        """Iterate from ``q_start``: (reached, best errors, steps taken)."""
        configuration = self.configuration
        configuration.update(q_start)
        data = configuration.data
        pos_error, rot_error = self._errors(data, target_pos, target_rot)
        best, since_best, steps = np.inf, 0, 0
        best_errors = (pos_error, rot_error)
        while not (pos_error <= pos_tol and rot_error <= rot_tol):
            if steps >= budget or since_best >= self.patience:
                return False, best_errors, steps
            velocity = mink.solve_ik(configuration, self.tasks, self.dt, self.solver, limits=self.limits)
            configuration.integrate_inplace(velocity, self.dt)
            steps += 1
            pos_error, rot_error = self._errors(data, target_pos, target_rot)
            score = pos_error / pos_tol + rot_error / rot_tol  # both errors in units of their tolerance
            if score < 0.999 * best:
                best, since_best, best_errors = score, 0, (pos_error, rot_error)
            else:
                since_best += 1
        return True, (pos_error, rot_error), steps

    def _errors(
        self, data: mujoco.MjData, target_pos: np.ndarray, target_rot: np.ndarray
    ) -> tuple[float, float]:
        pos_error = float(np.linalg.norm(data.site_xpos[self._site] - target_pos))
        rot_error = rotation_angle(data.site_xmat[self._site].reshape(3, 3), target_rot)
        return pos_error, rot_error
