"""Playing a joint trajectory slower, or stopping it on its path, within the robot's limits.

A trajectory q(τ), planned in its own time τ, played at a rate s = dτ/dt in [0, 1] keeps its
path (a straight tool line stays straight) and only changes its timing. Its derivatives in
time are, by the chain rule (' is d/dτ, a dot d/dt)::

    q̇ = q' s
    q̈ = q'' s² + q' ṡ                                   (1)
    q⃛ = q''' s³ + 3 q'' s ṡ + q' s̈                      (2)

With the trajectory's peaks |q'| ≤ V', |q''| ≤ A', |q'''| ≤ J' per joint (it was planned within
the robot's limits at its own speed) and s ≤ 1, every joint stays within its acceleration and
jerk limits A and J whenever the rate moves within

    A' + V' |ṡ| ≤ A    and    J' + 3 A' |ṡ| + V' |s̈| ≤ J.      (3), (4)

:func:`rate_bounds` picks bounds on |ṡ| and |s̈| that keep (3) and (4) for every joint and
stop quickly from s = 1 (with the peaks from where the change starts on, :class:`PeakTable`);
:class:`PlaybackClock` moves s towards a target within those bounds
(ruckig's velocity interface on τ: s is τ's velocity, ṡ its acceleration, s̈ its jerk), and
:meth:`RateLimits.stop` says how long a stop to s = 0 takes and how far τ goes meanwhile.

Example:

.. code-block:: python

    q, qd, qdd = motion.sample_many(motion.times(0.002))
    limits = PeakTable(qd, qdd, 0.002).rate_limits(0.0, spec.limits)
    clock = PlaybackClock(0.002)
    clock.restart(moving_start=False)
    clock.limit(limits)
    clock.target = 0.0                 # stop on the path
    clock.step()                       # one physics step: clock.tau, clock.rate, clock.rate_dot
    limits.stop(clock.rate, clock.rate_dot)   # (seconds to stop, advance of tau meanwhile)
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
import ruckig

from .exceptions import PlanningError
from .robot_spec import Limits

#: Bounds of the rate where the motion barely moves (a hold: nothing to limit): a ramp of the
#: rate from 1 to 0 then takes at least 0.04 s, 20 physics steps of 2 ms.
MAX_RATE = 50.0  # 1/s, |ds/dt|
MAX_RATE_CHANGE = 2500.0  # 1/s², |d²s/dt²|
#: Bounds of the rate for a motion planned at the robot's full limits, which leaves no room in
#: (3) or (4): a stop from s = 1 then takes 1.1 s, and the joint jerk may exceed its limit by at
#: most 3 A' + 10 V' (for the Panda about 1 % of its jerk limit).
FLOOR_RATE = 1.0
FLOOR_RATE_CHANGE = 10.0


@dataclass(frozen=True)
class Peaks:
    """A trajectory's largest |q'|, |q''| and |q'''| per joint, in its own time (rad/s, rad/s², rad/s³)."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray


class PeakTable:
    """A trajectory's :class:`Peaks` from each of its samples to its end, from the trajectory
    sampled every ``dt`` (arrays (n, dof) of velocity and acceleration; the jerk is the
    acceleration's change over a sample, exact for ruckig's piecewise-constant jerk, whose
    phases are longer than ``dt``). A change of the rate that starts at τ only meets the rest
    of the trajectory, so its bounds need only the peaks from τ on::

        table = PeakTable(qd, qdd, 0.002)
        table.peaks(0)                                # the whole trajectory's
        table.rate_limits(0.5, spec.limits)           # the bounds for a change from τ = 0.5 s
    """

    def __init__(self, qd: npt.ArrayLike, qdd: npt.ArrayLike, dt: float):
        qd, qdd = np.atleast_2d(np.asarray(qd, dtype=float)), np.atleast_2d(np.asarray(qdd, dtype=float))
        n, dof = qd.shape
        self.dt, self.dof = float(dt), dof
        # one contiguous (3 dof, n) block, worked along its long rows (numpy is many times quicker
        # along a long contiguous axis than along the short one of an (n, dof) table)
        block = np.zeros((3 * dof, n))
        block[:dof] = qd.T
        block[dof : 2 * dof] = qdd.T
        if n > 1:
            np.subtract(qdd[1:].T, qdd[:-1].T, out=block[2 * dof :, 1:])
            block[2 * dof :] /= dt
        np.abs(block, out=block)
        #: The peaks from each sample on: (3 dof, n), the velocity, acceleration and jerk rows.
        self.suffix = np.maximum.accumulate(block[:, ::-1], axis=1)[:, ::-1]

    def rows(self, tau: npt.ArrayLike) -> np.ndarray:
        """The samples at the trajectory's own times ``tau`` (s)."""
        last = self.suffix.shape[1] - 1
        return np.clip((np.asarray(tau, dtype=float) / self.dt).astype(int), 0, last)

    def peaks(self, row: int) -> Peaks:
        column, dof = self.suffix[:, row], self.dof
        return Peaks(column[:dof], column[dof : 2 * dof], column[2 * dof :])

    def rate_limits(self, tau: float, limits: Limits) -> RateLimits:
        """The bounds for a change of the rate from the trajectory's own time ``tau`` on."""
        rate, change, within = self.rate_bounds(self.rows([tau]), limits)
        return RateLimits(float(rate[0]), float(change[0]), bool(within[0]))

    def rate_bounds(self, rows: np.ndarray, limits: Limits) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """:func:`rate_bounds` for changes from each of ``rows``."""
        return rate_bounds(self.suffix[:, rows].T, limits)


def rate_bounds(peaks: np.ndarray, limits: Limits) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The bounds on |ds/dt| and |d²s/dt²| that keep every joint within ``limits`` (the
    robot's full acceleration and jerk limits) by (3) and (4) of the module docstring, for
    trajectories of peaks ``peaks`` ((m, 3 dof): each row the joints' velocity, acceleration and
    jerk peaks); and whether they keep them (False: no room left, the floor bounds).

    |ds/dt| takes what (3) allows, but at most what leaves half of each joint's jerk room
    J - J' to |d²s/dt²| in (4), which takes the rest: a stop from s = 1 then lasts
    1/rate + rate/rate_change, close to the quickest split of the room.
    """
    peaks = np.atleast_2d(peaks)
    dof = peaks.shape[1] // 3
    v, a, j = peaks[:, :dof], peaks[:, dof : 2 * dof], peaks[:, 2 * dof :]
    moving = v > 1e-9
    room_a = np.asarray(limits.acceleration, dtype=float) - a
    room_j = np.asarray(limits.jerk, dtype=float) - j
    within = ~(moving & ((room_a <= 0.0) | (room_j <= 0.0))).any(axis=1)
    safe_v = np.where(moving, v, 1.0)
    by_acceleration = np.where(moving, room_a / safe_v, np.inf)  # (3)
    by_jerk = np.where(moving & (a > 0.0), room_j / np.where(a > 0.0, 6.0 * a, 1.0), np.inf)  # half (4)
    rate = np.minimum(MAX_RATE, np.minimum(by_acceleration, by_jerk).min(axis=1))
    change = np.where(moving, (room_j - 3.0 * a * rate[:, None]) / safe_v, np.inf).min(axis=1)  # (4)
    change = np.minimum(MAX_RATE_CHANGE, change)
    return np.where(within, rate, FLOOR_RATE), np.where(within, change, FLOOR_RATE_CHANGE), within


def rate_limits(peaks: Peaks, limits: Limits) -> RateLimits:
    """:func:`rate_bounds` of one trajectory's :class:`Peaks`.

    >>> spec_limits = Limits(np.array([2.0]), np.array([15.0]), np.array([7500.0]), np.array([87.0]))
    >>> half = Peaks(np.array([1.0]), np.array([3.75]), np.array([937.5]))   # planned at speed 0.5
    >>> bounds = rate_limits(half, spec_limits)
    >>> bounds.rate, bounds.rate_change         # (3): 3.75 + 1.0 x 11.25 = 15; (4) capped
    (11.25, 2500.0)
    """
    # rate_bounds for one trajectory, in plain floats (quicker than numpy's calls on a few joints)
    joints = [
        (v, a, amax - a, jmax - j)
        for v, a, j, amax, jmax in zip(
            peaks.velocity.tolist(),
            peaks.acceleration.tolist(),
            peaks.jerk.tolist(),
            np.asarray(limits.acceleration, dtype=float).tolist(),
            np.asarray(limits.jerk, dtype=float).tolist(),
            strict=True,
        )
        if v > 1e-9
    ]
    if not joints:
        return RateLimits()
    if any(room_a <= 0.0 or room_j <= 0.0 for _, _, room_a, room_j in joints):
        return RateLimits(FLOOR_RATE, FLOOR_RATE_CHANGE, within_limits=False)
    rate = MAX_RATE
    for v, a, room_a, room_j in joints:
        rate = min(rate, room_a / v, room_j / (6.0 * a) if a > 0.0 else rate)  # (3), half of (4)
    change = min([MAX_RATE_CHANGE] + [(room_j - 3.0 * a * rate) / v for v, a, _, room_j in joints])  # (4)
    return RateLimits(rate, change)


@dataclass(frozen=True)
class RateLimits:
    """Bounds of the playback rate: ``rate`` on |ds/dt| (1/s), ``rate_change`` on |d²s/dt²|
    (1/s²); ``within_limits`` is False where the floor bounds had to be used (see
    :data:`FLOOR_RATE`)."""

    rate: float = MAX_RATE
    rate_change: float = MAX_RATE_CHANGE
    within_limits: bool = True

    def stop(self, s: float, sd: float) -> tuple[float, float]:
        """The quickest stop of the rate from ``s`` (changing at ``sd`` = ds/dt) to 0 within
        these bounds: its duration (s) and how far the trajectory's own time τ advances
        meanwhile (see :func:`rate_stops`).

        >>> RateLimits(10.0, 1000.0).stop(1.0, 0.0)   # 0.01 s ramp, 0.09 s at 10/s², 0.01 s ramp
        (0.11, 0.055)
        """
        # rate_stops for one rate, in plain floats (quicker than numpy's calls on one element)
        amax, jmax = self.rate, self.rate_change
        a0 = min(max(sd, -amax), amax)
        if s <= 0.0 and a0 <= 0.0:
            return 0.0, 0.0
        if a0 < 0.0 and s <= a0 * a0 / (2.0 * jmax):  # already braking hard enough: ease off
            t = -a0 / jmax
            return round(t, 12), round(max(0.0, s * t + a0 * t * t / 2.0 + jmax * t**3 / 6.0), 12)
        peak = min(amax, math.sqrt(max(jmax * s + a0 * a0 / 2.0, 0.0)))
        t1 = (a0 + peak) / jmax
        t2 = max(0.0, (s + a0 * a0 / (2.0 * jmax) - peak * peak / jmax) / peak) if peak > 0.0 else 0.0
        t3 = peak / jmax
        x1 = s * t1 + a0 * t1 * t1 / 2.0 - jmax * t1**3 / 6.0
        v1 = s + a0 * t1 - jmax * t1 * t1 / 2.0
        x2 = v1 * t2 - peak * t2 * t2 / 2.0
        v2 = v1 - peak * t2
        x3 = v2 * t3 - peak * t3 * t3 / 2.0 + jmax * t3**3 / 6.0
        return round(t1 + t2 + t3, 12), round(max(0.0, x1 + x2 + x3), 12)


def rate_stops(
    s: np.ndarray, sd: np.ndarray, rate: np.ndarray, rate_change: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The quickest stops of rates ``s`` (changing at ``sd``) to 0 with |ds/dt| ≤ ``rate`` and
    |d²s/dt²| ≤ ``rate_change`` (arrays of one shape): each stop's duration (s) and the advance
    of τ = ∫ s dt meanwhile.

    The rate's deceleration ramps to its peak at ``rate_change``, holds at ``rate`` if it gets
    there, and ramps back to 0 as the rate reaches 0: a jerk-limited velocity change of τ, the
    profile ruckig's velocity interface follows (:class:`PlaybackClock`). A rate already at 0
    and not rising takes no time.
    """
    amax, jmax = rate, rate_change
    a0 = np.clip(sd, -amax, amax)
    # already braking hard enough to overshoot 0: only the deceleration's ramp back to 0 is left
    easing = (a0 < 0.0) & (s <= a0 * a0 / (2.0 * jmax))
    te = -a0 / jmax
    xe = s * te + a0 * te * te / 2.0 + jmax * te**3 / 6.0
    peak = np.minimum(amax, np.sqrt(np.maximum(jmax * s + a0 * a0 / 2.0, 0.0)))
    safe = np.where(peak > 0.0, peak, 1.0)
    t1 = (a0 + peak) / jmax
    t2 = np.maximum(0.0, (s + a0 * a0 / (2.0 * jmax) - peak * peak / jmax) / safe)
    t3 = peak / jmax
    x1 = s * t1 + a0 * t1 * t1 / 2.0 - jmax * t1**3 / 6.0
    v1 = s + a0 * t1 - jmax * t1 * t1 / 2.0
    x2 = v1 * t2 - peak * t2 * t2 / 2.0
    v2 = v1 - peak * t2
    x3 = v2 * t3 - peak * t3 * t3 / 2.0 + jmax * t3**3 / 6.0
    times = np.where(easing, te, t1 + t2 + t3)
    advances = np.maximum(0.0, np.where(easing, xe, x1 + x2 + x3))
    still = (s <= 0.0) & (a0 <= 0.0)
    return np.where(still, 0.0, times), np.where(still, 0.0, advances)


class PlaybackClock:
    """A trajectory's own time ``tau``, advancing at ``rate`` s in [0, 1] that follows
    ``target`` within :class:`RateLimits`, one physics step ``dt`` at a time.

    At rate 1 and target 1 it only counts time; when the target differs, ruckig's online
    velocity interface moves the rate (ds/dt within ``rate``, d²s/dt² within ``rate_change``),
    so a slowdown or a stop of the trajectory it times is smooth in acceleration and bounded
    in jerk (see the module docstring). See the module docstring for an example.
    """

    def __init__(self, dt: float):
        if not dt > 0.0:
            raise ValueError(f"dt must be positive, got {dt!r}")
        self.dt = float(dt)
        self._otg = ruckig.Ruckig(1, self.dt)
        self._inp = ruckig.InputParameter(1)
        self._out = ruckig.OutputParameter(1)
        self._inp.control_interface = ruckig.ControlInterface.Velocity
        self._inp.max_velocity = [1.0]  # not used by the velocity interface, but must be valid
        self._inp.target_acceleration = [0.0]
        self.limits = RateLimits()
        self.reset()

    def reset(self) -> None:
        """Time zero at full rate, target full rate."""
        self.tau, self.rate, self.rate_dot, self.target = 0.0, 1.0, 0.0, 1.0

    @property
    def engaged(self) -> bool:
        """The rate is, or is about to be, other than 1."""
        return self.rate != 1.0 or self.rate_dot != 0.0 or self.target != 1.0

    def restart(self, moving_start: bool) -> None:
        """Time zero for a new trajectory (give its bounds with :meth:`limit`).

        A trajectory that starts moving was planned from the commanded state, the rate included
        (a brake): it plays from rate 1. One that starts at rest keeps the rate.
        """
        self.tau = 0.0
        if moving_start:
            self.rate, self.rate_dot = 1.0, 0.0

    def limit(self, limits: RateLimits) -> None:
        """Move the rate within ``limits`` from now on. A change of the rate beyond them is cut to
        them: done at the start of a trajectory from rest, it is invisible in the joints, whose q'
        and q'' are 0 there, by (1) and (2)."""
        self.limits = limits
        self.rate_dot = min(max(self.rate_dot, -limits.rate), limits.rate)

    def step(self) -> None:
        """Advance one physics step."""
        if self.rate == self.target and self.rate_dot == 0.0:
            self.tau += self.rate * self.dt
            return
        inp, out = self._inp, self._out
        inp.current_position = [self.tau]
        inp.current_velocity = [self.rate]
        inp.current_acceleration = [self.rate_dot]
        inp.target_velocity = [self.target]
        inp.max_acceleration = [self.limits.rate]
        inp.max_jerk = [self.limits.rate_change]
        result = self._otg.update(inp, out)
        if result not in (ruckig.Result.Working, ruckig.Result.Finished):
            raise PlanningError(f"ruckig could not change the playback rate: {result}")
        self.tau = float(out.new_position[0])
        self.rate = min(1.0, max(0.0, float(out.new_velocity[0])))
        self.rate_dot = float(out.new_acceleration[0])
        if result == ruckig.Result.Finished or (
            abs(self.rate - self.target) < 1e-12 and abs(self.rate_dot) < 1e-9
        ):
            self.rate, self.rate_dot = self.target, 0.0
