"""Speed and separation monitoring (SSM) after ISO/TS 15066:2016, clause 5.5.4: the protective
separation distance, its parameters, and a scene's rule that slows or stops the robot.

The protective separation distance (ISO/TS 15066:2016, 5.5.4.2.3: the sum, with the speeds
taken constant over the reaction and the stop) is::

    S_p = S_h + S_r + S_s + C + Z_d + Z_r
    S_h = v_h (T_r + T_s)      the person's approach while the robot reacts and stops
    S_r = v_r T_r              the robot's travel while it reacts
    S_s                        the robot's stopping distance

with v_h the person's speed (1.6 m/s where it is not monitored: the approach speed of the whole
body of ISO 13855:2010, K = 1 600 mm/s, which ISO/TS 15066 5.5.4.2.3 refers to), v_r the robot's speed towards
the person, T_r the robot's reaction time, T_s its stopping time, C the intrusion distance
(ISO 13855) and Z_d, Z_r the uncertainties of the person's and the robot's positions.

A scene sets the parameters, and optionally a rule, with MJCF numerics (all optional)::

    <custom>
      <numeric name="hrc_ssm_slow_m" data="0.5"/>   <!-- the rule: slow down below 0.5 m -->
      <numeric name="hrc_ssm_stop_m" data="0.2"/>   <!-- stop below 0.2 m -->
    </custom>

    params = SsmParams.from_model(model, control_period_s=0.02)
    params.protective_separation(v_r=0.5, t_s=0.1, s_s=0.025)   # metres
    params.target_speed(0.35, stopped=False)                     # the rule's speed scale
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import mujoco

from hrc.errors import SceneError, did_you_mean

#: The prefix of the MJCF numerics that set :class:`SsmParams`: ``hrc_ssm_<field>``.
NUMERIC_PREFIX = "hrc_ssm_"
#: v_h where the person's speed is not monitored: ISO 13855:2010's approach speed of the body,
#: K = 1 600 mm/s, the value ISO/TS 15066:2016, 5.5.4.2.3 points to.
ISO_HUMAN_SPEED_MPS = 1.6


def protective_separation(
    v_h: float, v_r: float, t_r: float, t_s: float, s_s: float, c: float, z_d: float, z_r: float
) -> float:
    """ISO/TS 15066:2016, 5.5.4.2.3, with the speeds constant over T_r + T_s:
    S_p = v_h (T_r + T_s) + v_r T_r + S_s + C + Z_d + Z_r, in m from m/s, s and m.

    >>> round(protective_separation(1.6, 0.5, 0.1, 0.2, 0.03, 0.0, 0.0, 0.0), 6)   # 0.48 + 0.05 + 0.03
    0.56
    """
    return v_h * (t_r + t_s) + v_r * t_r + s_s + c + z_d + z_r


@dataclass(frozen=True)
class SsmParams:
    """The SSM parameters of a scene (see the module docstring), each settable by the MJCF
    numeric ``hrc_ssm_<field>``. ``slow_m`` and ``stop_m`` together make the rule (both or
    neither); without them the robot is never slowed, and S_p is only reported."""

    #: v_h, m/s: ISO 13855:2010's K (the person's speed is not monitored).
    human_speed_mps: float = ISO_HUMAN_SPEED_MPS
    #: T_r, s: None is one control period — the world measures the separation once a period and
    #: the controller acts on it from the next physics step, so a period is its sampling delay.
    reaction_time_s: float | None = None
    #: C, m: 0 — the simulation knows every geom of the person, nothing intrudes unseen. A real
    #: sensor's C comes from its detection capability (ISO 13855).
    intrusion_m: float = 0.0
    #: Z_d, m: 0 — the person's geoms are where the simulation puts them (a sensor's accuracy).
    human_uncertainty_m: float = 0.0
    #: Z_r, m: 0 — the robot's geoms are where its joints put them (a real robot's encoders).
    robot_uncertainty_m: float = 0.0
    #: The rule: below this separation (m) the robot runs slower, from full speed at ``slow_m``
    #: down to ``slow_scale`` at ``stop_m``.
    slow_m: float | None = None
    #: The rule: at or below this separation (m) the robot stops on its path.
    stop_m: float | None = None
    #: The speed scale at ``stop_m`` (chosen: 0.25 of the planned speed).
    slow_scale: float = 0.25
    #: A stopped robot resumes once the separation is at least this (m); None: ``stop_m`` + 0.05
    #: (chosen: 5 cm of hysteresis, so a person at the boundary does not make it start and stop).
    resume_m: float | None = None

    @property
    def has_rule(self) -> bool:
        return self.slow_m is not None

    @property
    def resume_at(self) -> float:
        """The separation from which a stopped robot resumes (m)."""
        if self.resume_m is not None:
            return self.resume_m
        assert self.stop_m is not None and self.slow_m is not None
        return min(self.slow_m, self.stop_m + 0.05)

    def reaction_time(self, control_period_s: float) -> float:
        return control_period_s if self.reaction_time_s is None else self.reaction_time_s

    def protective_separation(
        self, v_r: float, t_s: float, s_s: float, control_period_s: float = 0.02
    ) -> float:
        """S_p (m) for the robot at ``v_r`` (m/s) stopping in ``t_s`` (s) over ``s_s`` (m)."""
        return protective_separation(
            self.human_speed_mps,
            v_r,
            self.reaction_time(control_period_s),
            t_s,
            s_s,
            self.intrusion_m,
            self.human_uncertainty_m,
            self.robot_uncertainty_m,
        )

    def target_speed(self, separation: float, stopped: bool) -> float:
        """The rule's speed scale for a separation (m): 1 from ``slow_m`` up, falling linearly to
        ``slow_scale`` at ``stop_m``, 0 at or below ``stop_m`` — and 0 while ``stopped`` until the
        separation reaches :attr:`resume_at`. Without a rule, 1."""
        if self.slow_m is None or self.stop_m is None:
            return 1.0
        if separation <= self.stop_m or (stopped and separation < self.resume_at):
            return 0.0
        if separation >= self.slow_m:
            return 1.0
        fraction = (separation - self.stop_m) / (self.slow_m - self.stop_m)
        return self.slow_scale + (1.0 - self.slow_scale) * fraction

    def report(self, control_period_s: float) -> dict[str, float | None]:
        """The parameters as a report writes them, T_r resolved."""
        out: dict[str, float | None] = dataclasses.asdict(self)
        out["reaction_time_s"] = self.reaction_time(control_period_s)
        if self.has_rule:
            out["resume_m"] = self.resume_at
        return {key: None if value is None else round(value, 9) for key, value in out.items()}

    @classmethod
    def from_model(cls, m: mujoco.MjModel, where: str = "the scene") -> SsmParams:
        """The parameters a compiled scene sets with its ``hrc_ssm_*`` numerics, checked: every
        value a finite number >= 0, the speeds' scale in (0, 1], ``stop_m`` < ``slow_m`` and the
        resume distance between them. Raises :class:`SceneError` naming the numeric."""
        fields = {f.name for f in dataclasses.fields(cls)}
        values: dict[str, float] = {}
        for i in range(m.nnumeric):
            name = m.numeric(i).name
            if not name.startswith(NUMERIC_PREFIX):
                continue
            key = name[len(NUMERIC_PREFIX) :]
            if key not in fields:
                known = sorted(NUMERIC_PREFIX + f for f in fields)
                hint = did_you_mean(name, known) or f"known: {', '.join(known)}"
                raise SceneError(f"{where}: unknown numeric '{name}'; {hint}")
            data = m.numeric(i).data
            value = float(data[0]) if len(data) == 1 else math.nan
            if not math.isfinite(value) or value < 0.0:
                raise SceneError(
                    f"{where}: numeric '{name}' must be one finite number >= 0, got {list(data)}"
                )
            values[key] = value
        params = cls(**values)
        params.check(where)
        return params

    def check(self, where: str = "the scene") -> None:
        """Raise :class:`SceneError` unless the rule's distances are consistent."""
        if not 0.0 < self.slow_scale <= 1.0:
            raise SceneError(f"{where}: {NUMERIC_PREFIX}slow_scale must be in (0, 1], got {self.slow_scale}")
        if (self.slow_m is None) != (self.stop_m is None):
            raise SceneError(
                f"{where}: {NUMERIC_PREFIX}slow_m and {NUMERIC_PREFIX}stop_m go together; set both"
            )
        if self.slow_m is not None and self.stop_m is not None:
            if not self.stop_m < self.slow_m:
                raise SceneError(
                    f"{where}: {NUMERIC_PREFIX}stop_m ({self.stop_m}) must be below "
                    f"{NUMERIC_PREFIX}slow_m ({self.slow_m})"
                )
            if not self.stop_m < self.resume_at <= self.slow_m:
                raise SceneError(
                    f"{where}: {NUMERIC_PREFIX}resume_m ({self.resume_at}) must be above stop_m "
                    f"({self.stop_m}) and at most slow_m ({self.slow_m})"
                )
