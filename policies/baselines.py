"""Baselines that learn nothing: a fixed choice and a uniformly random one.

They are what a learner is compared with (e.g. ERAO against a non-adaptive default policy)::

    policies:
      default: {kind: fixed, option: default}
      coin: {kind: uniform}
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from .policy import Decision, Param, Policy, PolicyError


class Fixed(Policy):
    """Always the same option (by name), or the first one."""

    kind = "fixed"
    params = (Param("option", str, "", "the option to choose (empty: the first)"),)

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        wanted = self.config["option"] or options[0]
        if wanted not in options:
            raise PolicyError(f"fixed policy: option '{wanted}' is not one of {', '.join(options)}")
        return Decision(wanted, tuple(options), dict(observation))

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict:
        return {}


class Uniform(Policy):
    """A uniformly random option, from the run's seeded generator."""

    kind = "uniform"

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        option = options[int(self.rng.integers(len(options)))]
        p = 1.0 / len(options)
        return Decision(option, tuple(options), dict(observation), {o: p for o in options}, explored=True)

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict:
        return {}
