"""The robot's trajectory controller: the joint trajectory the arm follows, sampled at every
physics step, and the commanded state a new motion or a brake starts from.

The position actuators track the reference with its velocity fed forward,
``ctrl = q_ref + kv/kp · qd_ref``, which turns them into a PD tracker of the reference. The
table of commands is computed once per trajectory (:meth:`TrajectoryController.follow`), so that
the control loop only looks them up.

A speed override (:meth:`TrajectoryController.set_speed`, what a scene's speed-and-separation
rule commands) plays the trajectory slower, or stops it on its path, by moving the rate of its
own clock within the robot's acceleration and jerk limits
(:mod:`hrc.skills.motion.time_scaling`); while it is at work the commands are interpolated in
the table at the trajectory's own time.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from hrc.skills.motion.time_scaling import PeakTable, PlaybackClock, RateLimits

from .robot_index import RobotIndex

JointState = tuple[np.ndarray, np.ndarray, np.ndarray]


class JointTrajectory(Protocol):
    """What the controller follows: a duration (s) and the state at a time from its start."""

    @property
    def duration(self) -> float: ...

    def sample(self, t: float) -> JointState: ...


@dataclass
class Hold:
    """A trajectory that holds a joint configuration (what the arm does between motions)."""

    q: np.ndarray
    duration: float = 0.0

    def sample(self, t: float) -> JointState:
        zero = np.zeros_like(self.q)
        return self.q, zero, zero

    @property
    def q_end(self) -> np.ndarray:
        return self.q


class TrajectoryController:
    """Follows one joint trajectory at a time on the simulation's clock::

    controller.follow(plan.trajectory)      # from now
    controller.reference_state()            # (q, qd, qdd) commanded now
    controller.motion_done()
    controller.set_speed(0.3)               # play it at 30 % (smoothly), 0: stop on the path
    """

    def __init__(self, model: mujoco.MjModel, data: mujoco.MjData, robot: RobotIndex):
        self.model, self.data = model, data
        self.kv_over_kp = robot.kv_over_kp
        self.limits = robot.spec.limits
        self.trajectory: JointTrajectory = Hold(robot.spec.home.copy())
        self.t0 = 0.0
        #: The actuator command at every physics step of the trajectory, and the next step's row.
        self.ref_ctrl = np.atleast_2d(robot.spec.home.copy())
        self.ref_step = 0
        # the reference's q, qd and qdd at every physics step
        self._q = self.ref_ctrl
        self._qd = self._qdd = np.zeros_like(self.ref_ctrl)
        #: The trajectory's own clock while the speed override is at work (else the world's).
        self.clock = PlaybackClock(model.opt.timestep)
        #: The clock is in charge: set once the override acts on the trajectory, until the next one.
        self.scaled = False
        self._peaks: PeakTable | None = None

    def follow(self, trajectory: JointTrajectory) -> None:
        """Start following a joint trajectory (anything with ``duration`` and ``sample(t)``) now.

        The trajectory is sampled once here at every physics step (vectorised where it offers
        ``sample_many``), so the control loop only looks commands up.
        """
        self.trajectory = trajectory
        self.t0 = float(self.data.time)
        dt = self.model.opt.timestep
        n = int(np.ceil(trajectory.duration / dt - 1e-9)) + 1
        times = np.minimum(np.arange(n) * dt, trajectory.duration)
        sample_many = getattr(trajectory, "sample_many", None)
        if sample_many is not None:
            q, qd, qdd = sample_many(times)
        else:
            samples = [trajectory.sample(float(t)) for t in times]
            q, qd, qdd = (np.array([x[i] for x in samples]) for i in range(3))
        q, qd, qdd = np.atleast_2d(q), np.atleast_2d(qd), np.atleast_2d(qdd)
        # ctrl = q_ref + kv/kp * qd_ref makes the position actuators a PD tracker of the reference
        self.ref_ctrl = q + self.kv_over_kp * qd
        self.ref_step = 0
        self._q, self._qd, self._qdd = q, qd, qdd
        self._peaks = None  # worked out when first needed (peak_table)
        moving_start = bool(np.any(qd[0] != 0.0) or np.any(qdd[0] != 0.0))
        self.clock.restart(moving_start)
        self.scaled = self.clock.engaged
        if self.scaled:
            self.clock.limit(self.rate_limits)

    # -- the speed override --------------------------------------------------------------------
    @property
    def peak_table(self) -> PeakTable:
        """The trajectory's peaks from each physics step on, worked out from its table the first
        time they are asked for."""
        if self._peaks is None:
            self._peaks = PeakTable(self._qd, self._qdd, self.model.opt.timestep)
        return self._peaks

    @property
    def rate_limits(self) -> RateLimits:
        """How fast the override may change the rate from now on, within the robot's acceleration
        and jerk limits (:func:`~hrc.skills.motion.time_scaling.rate_bounds`)."""
        return self.peak_table.rate_limits(self.playback_time(), self.limits)

    def set_speed(self, scale: float) -> None:
        """Play the trajectories at ``scale`` in [0, 1] of their speed from now on (1: as planned,
        0: stopped on the path), reached smoothly within the robot's limits."""
        scale = min(1.0, max(0.0, float(scale)))
        if scale == self.clock.target:
            return
        if not self.scaled:  # the clock takes over from the world's time
            self.clock.tau = float(self.data.time) - self.t0
            self.scaled = True
        # the bounds for the rest of the trajectory from here on; the one on |ds/dt| only widens
        # as the trajectory goes (its peaks ahead only fall), so the rate's change is never cut
        self.clock.limit(self.rate_limits)
        self.clock.target = scale

    def reset_speed(self) -> None:
        """Full speed at once, no override (a new episode)."""
        self.clock.reset()
        self.scaled = False

    @property
    def speed(self) -> float:
        """The rate the trajectory plays at now (1: as planned)."""
        return self.clock.rate if self.scaled else 1.0

    @property
    def speed_change(self) -> float:
        """How fast that rate changes now (1/s)."""
        return self.clock.rate_dot if self.scaled else 0.0

    def scaled_rows(self, n: int) -> np.ndarray:
        """The actuator commands of the next ``n`` physics steps at the override's rate, the
        clock advanced past them (linear interpolation in the table: 7.5e-6 rad at most for
        15 rad/s² and 2 ms steps)."""
        clock, dt, last = self.clock, self.model.opt.timestep, len(self._q) - 1
        taus, rates = np.empty(n), np.empty(n)
        for k in range(n):
            taus[k], rates[k] = clock.tau, clock.rate
            clock.step()
        x = np.clip(taus / dt, 0.0, last)
        i0 = np.minimum(x.astype(int), last)
        i1 = np.minimum(i0 + 1, last)
        w = (x - i0)[:, None]
        q = self._q[i0] * (1.0 - w) + self._q[i1] * w
        qd = self._qd[i0] * (1.0 - w) + self._qd[i1] * w
        self.ref_step = int(x[-1])
        return q + self.kv_over_kp * qd * rates[:, None]

    def advance_clock(self, n: int) -> None:
        """Advance the override's clock ``n`` physics steps (the kinematic backend)."""
        for _ in range(n):
            self.clock.step()

    # -- what is commanded ---------------------------------------------------------------------
    def playback_time(self) -> float:
        """The trajectory's own time now: the world's since :meth:`follow`, or the override's clock."""
        return self.clock.tau if self.scaled else float(self.data.time) - self.t0

    def reference_state(self) -> JointState:
        """The commanded (q, qd, qdd) now: where a new motion or a brake must start from."""
        q, qd, qdd = self.trajectory.sample(self.playback_time())
        q, qd, qdd = np.array(q, dtype=float), np.array(qd, dtype=float), np.array(qdd, dtype=float)
        if self.scaled:  # time_scaling (1): the chain rule of the rate
            s, sd = self.clock.rate, self.clock.rate_dot
            qd, qdd = qd * s, qdd * s * s + qd * sd
        return q, qd, qdd

    def hold(self) -> None:
        """Hold the current commanded configuration."""
        q, _, _ = self.reference_state()
        self.follow(Hold(q))

    def motion_done(self) -> bool:
        return bool(self.playback_time() >= self.trajectory.duration - 1e-9)

    def motion_time_left(self) -> float:
        """Of the trajectory's own time (longer in the world's while the override slows it)."""
        return max(0.0, self.trajectory.duration - self.playback_time())
