"""The safety figures of an episode, as a collaborative-robot engineer reads them, and the
scene's speed-and-separation rule (:mod:`hrc.scenes.ssm`) applied every control period.

Every control period :meth:`SafetyMonitor.measure` keeps a sample: the poses of the robot's and
the person's geoms (:mod:`hrc.scenes.separation`), the tool's speed and the controller's
playback rate. The figures are worked out from the samples in batches of
:data:`BATCH` periods, vectorised: the geoms' bounding spheres bound every pair's distance in
every period at once, and exact distances (``mj_geomDistance``, on a scratch copy of the poses)
are measured only in the periods and for the pairs that can change a figure. Each period's
figures are exact; only when they are worked out differs. A scene with a rule is measured live
as well, since the rule acts on the separation now::

    safety = SafetyMonitor(scene, controller, monitor, period_s=0.02, params=SsmParams())
    safety.reset()            # a new episode (after the world's reset)
    safety.measure()          # after every control period
    safety.report()           # the report's "safety" section (see docs/safety.md)

What the figures mean, and the formula of the protective separation distance: docs/safety.md.
"""

from __future__ import annotations

import math
from typing import Any

import mujoco
import numpy as np

from hrc.skills.motion.time_scaling import PeakTable, rate_stops

from .controller import TrajectoryController
from .monitor import ArmMonitor
from .scene_model import SceneModel
from .separation import Separation
from .ssm import SsmParams

#: Control periods kept before their figures are worked out: 10.24 s at 20 ms, whole episodes of
#: the shipped trees' length, whose nearest moments then prune the rest (1.9 MB of poses).
BATCH = 512
#: The tool this close to any part of the person (m) counts as near for ``peak_tool_speed_near_person``.
NEAR_M = 0.5
#: Farther than any two geoms of a workcell can be (m): the cap of an exact distance.
FAR_M = 100.0


def _rounded(value: float | None, digits: int = 4) -> float | None:
    return None if value is None or not math.isfinite(value) else round(float(value), digits)


class SafetyMonitor:
    """The episode's safety figures (see the module docstring and docs/safety.md)."""

    def __init__(
        self,
        scene: SceneModel,
        controller: TrajectoryController,
        monitor: ArmMonitor,
        period_s: float,
        params: SsmParams,
    ):
        self.model, self.data = scene.model, scene.data
        self.controller, self.monitor, self.period_s, self.params = controller, monitor, period_s, params
        self.separation = Separation(scene.model, scene.robot)
        self.scratch = mujoco.MjData(scene.model)  # the poses of a past period, for exact distances
        n = len(self.separation.geoms)
        self._pos = np.empty((BATCH, n, 3))
        self._mat = np.empty((BATCH, n, 9))
        self._batch = (self._pos, self._mat)  # the kept poses being worked out
        self._known: dict[int, tuple[float, int, bool]] = {}  # their period -> (distance, pair, exact)
        self.reset()

    # -- every period ------------------------------------------------------------------------
    def reset(self) -> None:
        """A new episode: no figures yet, the robot at full speed, the first sample taken."""
        self.controller.reset_speed()
        self._k = 0
        #: Per kept period: (t, tool speed, rate, its change, the trajectory's own time, time left).
        self._samples: list[tuple[float, float, float, float, float, float]] = []
        self._tables: list[PeakTable | None] = []  # and the peaks of its trajectory (moving)
        self.min_separation = math.inf
        self.min_separation_at: tuple[float, int] | None = None  # (t, pair)
        self.min_margin = math.inf
        self.at_min_margin: dict[str, float] = {}
        self.peak_near: float | None = None
        self.overlapping = False
        self.contacts = 0
        self.contact_s = 0.0
        self.peak_force: float | None = None
        self.slowed_s = self.stopped_s = 0.0
        self.stopped = False
        #: The separation now (m), measured live when the scene has a rule, up to its slow distance.
        self.live_separation: float | None = None
        self.measure()

    def measure(self) -> None:
        """Keep this period's sample; apply the scene's rule."""
        separation, controller = self.separation, self.controller
        if separation.present:
            d, k, geoms = self.data, self._k, separation.geoms
            np.take(d.geom_xpos, geoms, axis=0, out=self._pos[k])
            np.take(d.geom_xmat, geoms, axis=0, out=self._mat[k])
            tau = controller.playback_time()
            left = controller.trajectory.duration - tau
            if left > 0.0:
                sample = (
                    d.time,
                    self.monitor.tool_speed,
                    controller.speed,
                    controller.speed_change,
                    tau,
                    left,
                )
                self._tables.append(controller.peak_table)
            else:  # at rest: nothing to stop
                sample = (d.time, self.monitor.tool_speed, 0.0, 0.0, 0.0, 0.0)
                self._tables.append(None)
            self._samples.append(sample)
            if separation.person_colliding:
                self._contact_forces()
            self._k = k + 1
            if self._k == BATCH:
                self._work_out()
            if self.params.has_rule:
                self._apply_rule()
        if controller.scaled:
            self._count_speed()

    def _apply_rule(self) -> None:
        params = self.params
        assert params.slow_m is not None
        watch = max(params.slow_m, params.resume_at)
        separation, _ = self.separation.distance(self.data, below=watch)
        self.live_separation = separation
        target = params.target_speed(separation, self.stopped)
        self.stopped = target == 0.0
        self.controller.set_speed(target)

    def _count_speed(self) -> None:
        controller = self.controller
        if not controller.motion_done():
            rate = controller.speed
            if rate <= 0.0:
                self.stopped_s += self.period_s
            elif rate < 1.0:
                self.slowed_s += self.period_s

    def _contact_forces(self) -> None:
        """Contacts of the robot with the person's (colliding) geoms, and their normal force."""
        m, d = self.model, self.data
        if d.ncon == 0:
            return
        geoms = d.contact.geom
        robot = np.isin(geoms, self.separation.robot)
        person = np.isin(geoms, self.separation.person)
        between = np.flatnonzero((robot[:, 0] & person[:, 1]) | (robot[:, 1] & person[:, 0]))
        if not len(between):
            return
        force = np.zeros(6)
        total = 0.0
        for i in between.tolist():
            mujoco.mj_contactForce(m, d, i, force)
            total += abs(float(force[0]))  # the normal force, in the contact frame's first axis
        self.peak_force = max(self.peak_force or 0.0, total)

    # -- the figures -------------------------------------------------------------------------
    def _work_out(self) -> None:
        """The figures of the kept samples (see the module docstring), then forget them."""
        n = self._k
        if n == 0:
            return
        sep = self.separation
        self._batch = (self._pos[:n], self._mat[:n])
        bounds = sep.bounds_many(self._pos[:n])  # (n, robot, person)
        flat = bounds.reshape(n, -1)
        lowest = flat.min(axis=1)
        tool_lowest = flat[:, sep.tool_from * len(sep.person) :].min(axis=1)
        samples = np.array(self._samples).T
        t, speed, tau = samples[0], samples[1], samples[4]
        rate_max, change_max = self._rate_bounds(tau)
        required, stop_s, stop_m = self._required(samples, rate_max, change_max)
        self._known = {}
        # the separation and the overlaps, nearest bound first: the first exact distances make
        # the minimum that every later bound must beat
        overlapping = np.zeros(n, dtype=bool)
        for k in np.argsort(lowest, kind="stable").tolist():
            below = max(self.min_separation, 0.0)
            if lowest[k] >= below:
                break
            distance, pair = self._distance(k, bounds[k], below)
            overlapping[k] = distance < 0.0
            if distance < self.min_separation:
                self.min_separation, self.min_separation_at = distance, (float(t[k]), pair)
        # the margin (separation - S_p), smallest bound of it first
        margin_bound = lowest - required
        for k in np.argsort(margin_bound, kind="stable").tolist():
            if margin_bound[k] >= self.min_margin:
                break
            needed = float(required[k])
            distance, _ = self._distance(k, bounds[k], self.min_margin + needed)
            if distance - needed < self.min_margin:
                self.min_margin = distance - needed
                self.at_min_margin = {
                    "t_s": float(t[k]),
                    "separation_m": distance,
                    "required_m": needed,
                    "tool_speed_mps": float(speed[k]),
                    "stop_time_s": float(stop_s[k]),
                    "stop_distance_m": float(stop_m[k]),
                }
        self._count_overlaps(overlapping)
        self._peak_near(speed, tool_lowest, bounds)
        self._k = 0
        self._samples.clear()
        self._tables.clear()

    def _required(
        self, samples: np.ndarray, rate_max: np.ndarray, change_max: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """S_p (ISO/TS 15066:2016, 5.5.4.2.3) of kept periods (``samples``: the fields of
        :attr:`_samples` as rows) whose rate stops within these bounds (the controller's, for
        the rest of each trajectory: :attr:`TrajectoryController.rate_limits`): S_p, T_s and S_s."""
        params, period = self.params, self.period_s
        _, speed, rate, rate_dot, _, left = samples
        stop_s, advance = rate_stops(rate, rate_dot, rate_max, change_max)
        # a motion that ends sooner than the rate stops is at rest at its end
        moving = rate > 1e-9
        per_rate = np.where(moving, rate, 1.0)
        stop_s = np.where(moving, np.minimum(stop_s, left / per_rate), stop_s)
        advance = np.minimum(advance, left)
        # the tool's speed falls with the rate: over the stop it covers speed x advance / rate
        stop_m = np.where(moving, speed * advance / per_rate, 0.0)
        t_r = params.reaction_time(period)
        required = params.human_speed_mps * (t_r + stop_s) + speed * t_r + stop_m
        required += params.intrusion_m + params.human_uncertainty_m + params.robot_uncertainty_m
        return required, stop_s, stop_m

    def _rate_bounds(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The bounds of the rate of each kept period's trajectory from where it was on (1 at rest)."""
        rate_max, change_max = np.ones(len(tau)), np.ones(len(tau))
        numbers: dict[int, int] = {}
        tables: list[PeakTable] = []
        labels = []
        for table in self._tables:  # each trajectory's periods, by a number of the trajectory
            if table is None:
                labels.append(-1)
                continue
            number = numbers.setdefault(id(table), len(tables))
            if number == len(tables):
                tables.append(table)
            labels.append(number)
        of = np.array(labels)
        for number, table in enumerate(tables):
            which = np.flatnonzero(of == number)
            rate, change, _ = table.rate_bounds(table.rows(tau[which]), self.controller.limits)
            rate_max[which], change_max[which] = rate, change
        return rate_max, change_max

    def _distance(self, k: int, bounds: np.ndarray, below: float) -> tuple[float, int]:
        """Period ``k``'s separation, exact when nearer than ``below`` (else ``below``, -1),
        measured once per batch where it can."""
        known = self._known.get(k)
        if known is not None and (known[2] or known[0] >= below):
            return (known[0], known[1]) if known[2] else (below, -1)
        self._load(k)
        below = min(below, FAR_M)
        distance, pair = self.separation.exact(self.scratch, bounds, below)
        self._known[k] = (distance, pair, distance < below)
        return distance, pair

    def _load(self, k: int) -> None:
        """Period ``k``'s poses into the scratch data, where exact distances are measured."""
        geoms, (pos, mat) = self.separation.geoms, self._batch
        self.scratch.geom_xpos[geoms] = pos[k]
        self.scratch.geom_xmat[geoms] = mat[k]

    def _count_overlaps(self, overlapping: np.ndarray) -> None:
        """Overlaps of robot and person geoms (distance < 0), as contacts: their onsets and time."""
        before = np.concatenate([[self.overlapping], overlapping[:-1]])
        self.contacts += int((overlapping & ~before).sum())
        self.contact_s += float(overlapping.sum()) * self.period_s
        self.overlapping = bool(overlapping[-1])

    def _peak_near(self, speed: np.ndarray, tool_lowest: np.ndarray, bounds: np.ndarray) -> None:
        """The fastest tool speed of the periods in which the tool is within :data:`NEAR_M`."""
        floor = -1.0 if self.peak_near is None else self.peak_near
        candidates = np.flatnonzero((tool_lowest < NEAR_M) & (speed > floor))
        for k in candidates[np.argsort(-speed[candidates], kind="stable")].tolist():
            self._load(k)
            distance, _ = self.separation.exact(self.scratch, bounds[k], NEAR_M, tool_only=True)
            if distance < NEAR_M:  # the fastest near period of these: none after it is faster
                self.peak_near = float(speed[k])
                return

    def report(self) -> dict[str, Any]:
        """The episode's ``safety`` section (keys and units: docs/safety.md)."""
        self._work_out()
        present = self.separation.present
        between = None
        if self.min_separation_at is not None:
            robot, person = self.separation.names(self.min_separation_at[1])
            between = {"robot": robot, "person": person, "t_s": round(self.min_separation_at[0], 6)}
        at = {key: _rounded(value, 6 if key == "t_s" else 4) for key, value in self.at_min_margin.items()}
        return {
            "min_separation_m": _rounded(self.min_separation) if present else None,
            "min_separation_between": between,
            "peak_tool_speed_near_person": _rounded(self.peak_near),
            "protective_separation_m": at.get("required_m"),
            "protective_separation_kept": bool(self.min_margin >= 0.0) if present else None,
            "protective_separation_at": at or None,
            "joint_limit_margin_rad": _rounded(self.monitor.min_limit_margin),
            "contacts_with_person": {
                "count": self.contacts,
                "duration_s": round(self.contact_s, 6),
                "peak_force_n": _rounded(self.peak_force, 3),
                "measured": "contact_force" if self.separation.person_colliding else "overlap",
            }
            if present
            else None,
            "slowed_s": round(self.slowed_s, 6),
            "stopped_s": round(self.stopped_s, 6),
            "parameters": self.params.report(self.period_s),
        }
