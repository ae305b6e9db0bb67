"""Joint trajectories: the abstract :class:`Trajectory`, and jerk-limited joint motions planned
with ruckig (:func:`plan_joint_motion` to a goal, :func:`plan_brake` to rest)."""

from __future__ import annotations

import abc
import math
import numbers
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import ruckig

from .exceptions import JointLimitViolation, PlanningError
from .robot_spec import Limits

#: Tolerance on a start position outside the limits (rounding, not a real violation).
START_TOLERANCE = 1e-9
#: Sample period of the limit check of a motion from a moving start, s.
EXTREMA_DT = 0.001


class Trajectory(abc.ABC):
    """A joint trajectory from ``t = 0`` to ``duration`` that ends at rest at :attr:`q_end`.

    Example:

    .. code-block:: python

        traj = plan_joint_motion(q0, q_goal, spec.limits, 0.5, lower, upper)
        q, qd, qdd = traj.sample(0.5 * traj.duration)
        qs, qds, qdds = traj.sample_many(traj.times(0.002))   # arrays (n, dof)
        traj.q_end                                             # == q_goal
    """

    duration: float

    @property
    @abc.abstractmethod
    def q_end(self) -> np.ndarray:
        """Joint positions at the end, where the trajectory comes to rest."""

    @abc.abstractmethod
    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Position, velocity and acceleration at time ``t``, clamped to [0, duration]."""

    def sample_many(self, times: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Positions, velocities and accelerations at ``times``, each an array (len(times), dof)."""
        samples = [self.sample(float(t)) for t in np.asarray(times, dtype=float)]
        q, qd, qdd = (np.array(column) for column in zip(*samples, strict=True))
        return q, qd, qdd

    def times(self, dt: float) -> np.ndarray:
        """Sample times every ``dt`` from 0, and the end time."""
        if dt <= 0.0:
            raise ValueError(f"dt must be positive, got {dt}")
        grid = np.arange(0.0, self.duration, dt)
        return np.append(grid, self.duration)


class JointMotion(Trajectory):
    """A time-optimal jerk-limited joint trajectory computed offline by ruckig.

    Made by :func:`plan_joint_motion` and :func:`plan_brake`; both end at rest.

    Attributes:
        duration: Duration in s.
        dof: Number of joints.
    """

    def __init__(self, trajectory: ruckig.Trajectory, q_end: np.ndarray):
        self._trajectory = trajectory
        self.duration = float(trajectory.duration)
        self.dof = int(trajectory.degrees_of_freedom)
        self._q_end = np.array(q_end, dtype=float)
        self._q_end.setflags(write=False)
        self._phases: list[Phases] | None = None  # each joint's, when no profile has a pre-phase

    @property
    def q_end(self) -> np.ndarray:
        return self._q_end

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        if t >= self.duration:
            return self._q_end.copy(), np.zeros(self.dof), np.zeros(self.dof)
        q, qd, qdd = self._trajectory.at_time(max(t, 0.0))
        return np.array(q), np.array(qd), np.array(qdd)

    def sample_many(self, times: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        ts = np.clip(np.asarray(times, dtype=float), 0.0, self.duration)
        if self._phases is None:  # read once: the trajectory does not change
            profiles = self._trajectory.profiles[0]
            plain = all(p.brake.duration == 0.0 and p.accel.duration == 0.0 for p in profiles)
            self._phases = [phases_of(p) for p in profiles] if plain else []
        if self._phases:
            out = np.empty((len(ts), 3, self.dof))
            for j, phases in enumerate(self._phases):  # each joint's phases, at all times at once
                out[:, 0, j], out[:, 1, j], out[:, 2, j] = evaluate_phases(phases, ts)
        else:  # a profile with a pre-phase (a brake from a moving state): ruckig's own evaluation
            at_time = self._trajectory.at_time
            out = np.array([at_time(t) for t in ts.tolist()])  # (n, 3, dof)
        at_end = ts >= self.duration
        out[at_end, 0] = self._q_end
        out[at_end, 1:] = 0.0
        return out[:, 0], out[:, 1], out[:, 2]


Phases = tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]


def phases_of(profile: ruckig.Profile) -> Phases:
    """A ruckig profile's phases as arrays, read once (each read of a profile's list crosses into
    C++ and copies it): the phases' start times (and the end), and each phase's j, a, v and p."""
    edges = np.concatenate([[0.0], np.cumsum(profile.t)])
    return edges, np.asarray(profile.j), np.asarray(profile.a), np.asarray(profile.v), np.asarray(profile.p)


def evaluate_phases(
    profile: ruckig.Profile | Phases, ts: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Evaluate ruckig's seven constant-jerk phases at many times at once (vectorised); the
    profile itself or its :func:`phases_of`.

    Each phase k starts at (p[k], v[k], a[k]) and has jerk j[k] for t[k] seconds, so within it
    s = p + v dt + a dt^2/2 + j dt^3/6 — the same polynomial ruckig's ``at_time`` evaluates.
    """
    edges, jerk, acc, vel, pos = profile if isinstance(profile, tuple) else phases_of(profile)
    k = np.clip(np.searchsorted(edges, ts, side="right") - 1, 0, len(edges) - 2)
    dt = ts - edges[k]
    j, a = jerk[k], acc[k]
    v, p = vel[k], pos[k]
    return p + dt * (v + dt * (a / 2 + dt * j / 6)), v + dt * (a + dt * j / 2), a + dt * j


def _names(joint_names: Sequence[str] | None, dof: int) -> Sequence[str]:
    return joint_names if joint_names is not None else [f"joint {i}" for i in range(dof)]


def _vector(value: npt.ArrayLike | None, dof: int, what: str) -> np.ndarray:
    if value is None:
        return np.zeros(dof)
    v = np.asarray(value, dtype=float)
    if v.shape != (dof,) or not np.all(np.isfinite(v)):
        raise ValueError(f"{what} must be {dof} finite numbers, got {np.asarray(value).tolist()}")
    return v


def _check_limits(limits: Limits) -> int:
    dof = len(limits.velocity)
    for what in ("velocity", "acceleration", "jerk"):
        value = np.asarray(getattr(limits, what), dtype=float)
        if value.shape != (dof,) or not np.all(np.isfinite(value)) or np.any(value <= 0.0):
            raise ValueError(f"{what} limits must be {dof} positive finite numbers, got {value.tolist()}")
    return dof


def check_speed(speed: float) -> float:
    """``speed`` as a float, if it is a speed scale in (0, 1]; otherwise ValueError."""
    if not isinstance(speed, numbers.Real) or isinstance(speed, bool) or not 0.0 < speed <= 1.0:
        raise ValueError(f"speed must be a number in (0, 1], got {speed!r}")
    return float(speed)


def check_within(
    q: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    joint_names: Sequence[str] | None = None,
    what: str = "goal",
    tolerance: float = 0.0,
) -> None:
    """Raise :class:`JointLimitViolation` for the first joint of ``q`` outside [lower, upper]."""
    outside = np.flatnonzero((q < lower - tolerance) | (q > upper + tolerance))
    if outside.size:
        i = int(outside[0])
        raise JointLimitViolation(_names(joint_names, len(q))[i], q[i], lower[i], upper[i], what)


def _calculate(inp: ruckig.InputParameter, dof: int) -> ruckig.Trajectory:
    trajectory = ruckig.Trajectory(dof)
    try:
        result = ruckig.Ruckig(dof).calculate(inp, trajectory)
    except ruckig.RuckigError as exc:
        raise PlanningError(f"ruckig refused the motion: {str(exc).strip().splitlines()[0]}") from None
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise PlanningError(f"ruckig could not plan the motion: {result}")
    return trajectory


def plan_joint_motion(
    q0: npt.ArrayLike,
    q_goal: npt.ArrayLike,
    limits: Limits,
    speed: float,
    lower: npt.ArrayLike,
    upper: npt.ArrayLike,
    v0: npt.ArrayLike | None = None,
    a0: npt.ArrayLike | None = None,
    *,
    joint_names: Sequence[str] | None = None,
    synchronization: ruckig.Synchronization = ruckig.Synchronization.Time,
    min_duration: float = 0.0,
) -> JointMotion:
    """A time-optimal jerk-limited motion from ``q0`` (with velocity ``v0``, acceleration ``a0``)
    to rest at ``q_goal``, within ``limits`` scaled by ``speed``.

    Example:

    .. code-block:: python

        arm = ArmModel(spec)
        traj = plan_joint_motion(spec.home, q_goal, spec.limits, 0.3, arm.lower, arm.upper)
        traj.duration                # about 1/0.3 times the duration at full speed
        q, qd, qdd = traj.sample(0.1)

    Args:
        q0, q_goal: Start and goal joint positions, shape (dof,).
        limits: Joint limits; velocity, acceleration and jerk are used.
        speed: Speed scale in (0, 1], applied with :meth:`Limits.scaled`.
        lower, upper: Joint position limits.
        v0, a0: Start velocity and acceleration (default rest).
        joint_names: Names of the joints, for the error messages.
        synchronization: ruckig synchronisation (default: all joints arrive together).
        min_duration: The motion lasts at least this long (s): ruckig's ``minimum_duration``,
            within the same limits (a motion that is slower anyway is unchanged).

    Raises:
        JointLimitViolation: The goal (or the start, or the motion from a moving start) is outside
            the position limits; ruckig does not check goals itself.
        ValueError: Wrong lengths, values that are not finite, or a speed outside (0, 1].
        PlanningError: ruckig found no trajectory.
    """
    dof = _check_limits(limits)
    speed = check_speed(speed)
    start = _vector(q0, dof, "q0")
    goal = _vector(q_goal, dof, "q_goal")
    lo = _vector(lower, dof, "lower")
    hi = _vector(upper, dof, "upper")
    if np.any(lo > hi):
        raise ValueError(f"lower limits {lo.tolist()} must not exceed upper limits {hi.tolist()}")
    check_within(goal, lo, hi, joint_names, "goal")
    check_within(start, lo, hi, joint_names, "start", START_TOLERANCE)
    scaled = limits.scaled(speed)

    inp = ruckig.InputParameter(dof)
    inp.synchronization = synchronization
    inp.current_position = start
    inp.current_velocity = _vector(v0, dof, "v0")
    inp.current_acceleration = _vector(a0, dof, "a0")
    inp.target_position = goal
    inp.target_velocity = np.zeros(dof)
    inp.target_acceleration = np.zeros(dof)
    inp.max_velocity = scaled.velocity
    inp.max_acceleration = scaled.acceleration
    inp.max_jerk = scaled.jerk
    if not math.isfinite(min_duration) or min_duration < 0.0:
        raise ValueError(f"min_duration must be a finite number >= 0, got {min_duration!r}")
    if min_duration > 0.0:
        inp.minimum_duration = float(min_duration)
    motion = JointMotion(_calculate(inp, dof), goal)
    if np.any(inp.current_velocity) or np.any(inp.current_acceleration):
        # From rest each joint moves monotonically to its goal; from a moving start it may
        # overshoot. ruckig's position_extrema misses extrema inside constant-acceleration
        # phases (0.19.4), so sample instead: between samples 1 ms apart, a joint near its
        # extremum moves at most a_max * dt^2 / 8 (2e-6 rad for the Panda).
        q, _, _ = motion.sample_many(motion.times(EXTREMA_DT))
        check_within(q.min(axis=0), lo, hi, joint_names, "motion", START_TOLERANCE)
        check_within(q.max(axis=0), lo, hi, joint_names, "motion", START_TOLERANCE)
    return motion


def plan_brake(q: npt.ArrayLike, qd: npt.ArrayLike, qdd: npt.ArrayLike, limits: Limits) -> JointMotion:
    """The quickest jerk-limited stop from the state (``q``, ``qd``, ``qdd``) to rest.

    Uses ruckig's velocity interface with target velocity and acceleration zero, every joint
    stopping on its own (no synchronisation), within the acceleration and jerk ``limits`` (give
    the unscaled ones: a stop may use all the robot can do). The commanded velocity and
    acceleration start at the state's, so there is no jump.

    Example:

    .. code-block:: python

        q, qd, qdd = motion.sample(t_preempted)
        stop = plan_brake(q, qd, qdd, spec.limits)
        stop.duration, stop.q_end            # time to rest and where the arm stops
        q, qd, qdd = stop.sample(0.01)

    Raises:
        ValueError: Wrong lengths or values that are not finite.
        PlanningError: ruckig found no trajectory.
    """
    dof = _check_limits(limits)
    inp = ruckig.InputParameter(dof)
    inp.control_interface = ruckig.ControlInterface.Velocity
    inp.synchronization = ruckig.Synchronization.No
    inp.current_position = _vector(q, dof, "q")
    inp.current_velocity = _vector(qd, dof, "qd")
    inp.current_acceleration = _vector(qdd, dof, "qdd")
    inp.target_velocity = np.zeros(dof)
    inp.target_acceleration = np.zeros(dof)
    inp.max_velocity = np.asarray(limits.velocity, dtype=float)
    inp.max_acceleration = np.asarray(limits.acceleration, dtype=float)
    inp.max_jerk = np.asarray(limits.jerk, dtype=float)
    trajectory = _calculate(inp, dof)
    q_end, _, _ = trajectory.at_time(trajectory.duration)
    return JointMotion(trajectory, np.array(q_end))
