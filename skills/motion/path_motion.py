"""A joint path timed by a jerk-limited 1-DoF profile s(t), planned so that the joints stay within
their velocity, acceleration and jerk limits."""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
import ruckig

from .exceptions import PlanningError
from .joint_path import CubicJointPath
from .robot_spec import Limits
from .trajectory import Trajectory, check_speed, evaluate_phases, phases_of

#: Time step of the limit check, s.
CHECK_DT = 0.001
#: Fraction of a limit a re-timed path is aimed at (the check samples; keep clear of the edge).
SAFETY = 0.98
#: Path samples per knot interval when the path derivatives are bounded.
SAMPLES_PER_INTERVAL = 8


class PathMotion(Trajectory):
    """A joint path q(s) traversed with s(t) going from 0 to 1, from rest to rest.

    By the chain rule, qd = q' sd and qdd = q'' sd^2 + q' sdd.

    Example:

    .. code-block:: python

        motion = time_path(path, spec.limits, speed=0.5)
        motion.duration
        q, qd, qdd = motion.sample(0.2)
        qs, qds, qdds = motion.sample_many(motion.times(0.002))
    """

    def __init__(self, path: CubicJointPath, timing: ruckig.Trajectory):
        self.path = path
        self._timing = timing
        self.duration = float(timing.duration)
        profile = timing.profiles[0][0]
        plain = profile.brake.duration == 0.0 and profile.accel.duration == 0.0
        self._phases = phases_of(profile) if plain else None  # read once (a profile read copies)

    @property
    def q_end(self) -> np.ndarray:
        return self.path.q_end

    def timing(self, times: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """s, sd and sdd at ``times`` (clamped to [0, duration])."""
        ts = np.clip(np.asarray(times, dtype=float), 0.0, self.duration)
        if self._phases is not None:
            s, sd, sdd = evaluate_phases(self._phases, ts)
        else:  # a profile with a pre-phase: ruckig's own evaluation, one time at a time
            at_time = self._timing.at_time
            states = np.array([at_time(t) for t in ts.tolist()])[:, :, 0]
            s, sd, sdd = states[:, 0], states[:, 1], states[:, 2]
        end = ts >= self.duration
        s[end], sd[end], sdd[end] = 1.0, 0.0, 0.0
        return s, sd, sdd

    def sample(self, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        q, qd, qdd = self.sample_many([t])
        return q[0], qd[0], qdd[0]

    def sample_many(self, times: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        s, sd, sdd = self.timing(times)
        q, dq, ddq, _ = self.path.evaluate(s)
        return q, dq * sd[:, None], ddq * (sd**2)[:, None] + dq * sdd[:, None]


def _profile(vs: float, as_: float, js: float) -> ruckig.Trajectory:
    inp = ruckig.InputParameter(1)
    inp.current_position, inp.current_velocity, inp.current_acceleration = [0.0], [0.0], [0.0]
    inp.target_position, inp.target_velocity, inp.target_acceleration = [1.0], [0.0], [0.0]
    inp.max_velocity, inp.max_acceleration, inp.max_jerk = [vs], [as_], [js]
    trajectory = ruckig.Trajectory(1)
    try:
        result = ruckig.Ruckig(1).calculate(inp, trajectory)
    except ruckig.RuckigError as exc:
        raise PlanningError(f"ruckig refused the path timing: {str(exc).strip().splitlines()[0]}") from None
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise PlanningError(f"ruckig could not time the path: {result}")
    return trajectory


def limit_ratios(motion: Trajectory, limits: Limits, dt: float = CHECK_DT) -> tuple[float, float, float]:
    """Largest ratios of joint velocity, acceleration and jerk to their limits, on samples every
    ``dt`` (jerk by finite differences of the acceleration)."""
    _, qd, qdd = motion.sample_many(motion.times(dt))
    jerk = np.diff(qdd, axis=0) / dt
    return (
        float(np.max(np.abs(qd) / limits.velocity)),
        float(np.max(np.abs(qdd) / limits.acceleration)),
        float(np.max(np.abs(jerk) / limits.jerk)) if len(jerk) else 0.0,
    )


def time_path(path: CubicJointPath, limits: Limits, speed: float = 1.0, max_retimes: int = 4) -> PathMotion:
    """Time ``path`` from rest to rest within ``limits`` scaled by ``speed``.

    The 1-DoF limits of s(t) come from the largest path derivative |q'| of each joint; the
    result is sampled, and when a joint exceeds a limit the profile is slowed by the factor
    ``k`` that brings it back (limits k, k^2, k^3 slow a time-optimal profile exactly by 1/k, and
    with it the joint velocity, acceleration and jerk by k, k^2 and k^3), a bounded number of times.

    Raises:
        PlanningError: The joints still exceed a limit after ``max_retimes`` re-timings.
        ValueError: ``speed`` is outside (0, 1].
    """
    joint_limits = limits.scaled(check_speed(speed))
    s = np.linspace(0.0, 1.0, SAMPLES_PER_INTERVAL * (len(path.knots) - 1) + 1)
    _, dq, _, _ = path.evaluate(s)
    d1 = np.maximum(np.abs(dq).max(axis=0), 1e-9)
    vs = float(np.min(joint_limits.velocity / d1))
    as_ = float(np.min(joint_limits.acceleration / d1))
    js = float(np.min(joint_limits.jerk / d1))
    for _ in range(max_retimes + 1):
        motion = PathMotion(path, _profile(vs, as_, js))
        rv, ra, rj = limit_ratios(motion, joint_limits)
        if max(rv, ra, rj) <= 1.0:
            return motion
        k = SAFETY / max(rv, np.sqrt(ra), np.cbrt(rj))
        vs, as_, js = vs * k, as_ * k**2, js * k**3
    raise PlanningError(
        f"the path could not be timed within the joint limits: velocity x{rv:.3f}, "
        f"acceleration x{ra:.3f}, jerk x{rj:.3f} of the limits after {max_retimes} re-timings"
    )
