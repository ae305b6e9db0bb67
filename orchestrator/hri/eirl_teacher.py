"""The teaching participant of the eIRL box assembly: a user who knows how they want deviations
handled, chooses that when asked, and likes the robot's handling when it is what they would have
chosen — with a configurable rate of mistakes.

A profile (``orchestrator/hri/profiles/alex.yaml``)::

    model: eirl
    name: alex
    mistake_rate: 0.0          # chance of a wrong card, and of a flipped like / dislike
    choice_time_s: 4.0         # simulated seconds to read the cards and pick one
    judge_time_s: 1.5          # ... to press like or dislike
    handling:                  # per step (its target): the actions they prefer, best first
      heater: [retry, pick_place tray, giveup]
    by_deviation:              # optional: per step and deviation, another order
      heater: {unreachable: [pick_place tray, pick_place ring, giveup]}

Of the actions proposed, the user wants the first of their list that is among them (none of
their list proposed: the first proposed). Docs: ``docs/participants.md``.

    >>> from hrc.orchestrator.hri.participant import open_participant
    >>> alex = open_participant("alex")
    >>> alex.choose({"step": "heater", "deviation": "grasp_missed", "state": ["base"]},
    ...             ["retry", "pick_place tray", "giveup"])
    'retry'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, TreeError, is_finite
from hrc.source import YMap

from .participant import Participant


@dataclass(frozen=True)
class TeacherProfile:
    """What a teaching user prefers and how reliably they say so."""

    name: str
    handling: dict[str, list[str]]
    by_deviation: dict[str, dict[str, list[str]]] = field(default_factory=dict)
    mistake_rate: float = 0.0
    choice_time_s: float = 4.0
    judge_time_s: float = 1.5

    def ranking(self, step: str, deviation: str) -> list[str]:
        """The user's handling actions for a deviation at a step, best first."""
        return self.by_deviation.get(step, {}).get(deviation) or self.handling.get(step, [])

    def preferred(self, step: str, deviation: str, options: Sequence[str]) -> str:
        """The action the user wants among ``options``."""
        for action in self.ranking(step, deviation):
            if action in options:
                return action
        return options[0]


def _actions(value: Any, where: Any, what: str, problems: list[Diagnostic]) -> list[str]:
    if not isinstance(value, list) or not value or not all(isinstance(a, str) and a for a in value):
        problems.append(Diagnostic(where, f"{what} must be a list of handling actions, got {value!r}"))
        return []
    return list(value)


def read_teacher(doc: YMap, file: str) -> TeacherProfile:
    """Check and read a teaching profile; raises TreeError naming the file, line and bad value."""
    problems: list[Diagnostic] = []
    numbers: dict[str, float] = {}
    for key, default, top in (
        ("mistake_rate", 0.0, 1.0),
        ("choice_time_s", 4.0, None),
        ("judge_time_s", 1.5, None),
    ):
        value = doc.get(key, default)
        ok = (
            isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value) and value >= 0
        )
        if not ok or (top is not None and value > top):
            bound = f"between 0 and {top}" if top is not None else ">= 0"
            problems.append(Diagnostic(doc.where(key), f"'{key}' must be a number {bound}, got {value!r}"))
            value = default
        numbers[key] = float(value)
    handling = doc.get("handling")
    steps: dict[str, list[str]] = {}
    if not isinstance(handling, YMap) or not handling:
        problems.append(
            Diagnostic(doc.where("handling"), "an eirl profile needs 'handling: {step: [actions]}'")
        )
    else:
        for step, actions in handling.items():
            steps[str(step)] = _actions(actions, handling.where(step), f"handling.{step}", problems)
    by_deviation: dict[str, dict[str, list[str]]] = {}
    overrides = doc.get("by_deviation") or YMap()
    if not isinstance(overrides, YMap):
        problems.append(
            Diagnostic(doc.where("by_deviation"), "'by_deviation' must map steps to {deviation: [actions]}")
        )
        overrides = YMap()
    for step, table in overrides.items():
        if not isinstance(table, YMap):
            problems.append(
                Diagnostic(overrides.where(step), f"by_deviation.{step} must map deviations to actions")
            )
            continue
        by_deviation[str(step)] = {
            str(d): _actions(a, table.where(d), f"by_deviation.{step}.{d}", problems)
            for d, a in table.items()
        }
    if problems:
        raise TreeError(problems)
    return TeacherProfile(str(doc.get("name") or file), steps, by_deviation, **numbers)


class TeachingParticipant(Participant):
    """A simulated user who teaches the robot how to handle deviations (see the module docstring)."""

    def __init__(self, profile: TeacherProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> TeachingParticipant:
        return cls(read_teacher(doc, file))

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 13]))

    def _mistake(self) -> bool:
        return self.profile.mistake_rate > 0.0 and bool(self.rng.random() < self.profile.mistake_rate)

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        wanted = self.profile.preferred(situation["step"], situation["deviation"], options)
        others = [o for o in options if o != wanted]
        if others and self._mistake():  # a wrong card
            return others[int(self.rng.integers(len(others)))]
        return wanted

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        options = situation.get("options") or [done]
        liked = done == self.profile.preferred(situation["step"], situation["deviation"], options)
        return (not liked) if self._mistake() else liked

    def response_time_s(self, question: str) -> float:
        return {"choose": self.profile.choice_time_s, "judge": self.profile.judge_time_s}.get(question, 0.0)

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "eirl"}
