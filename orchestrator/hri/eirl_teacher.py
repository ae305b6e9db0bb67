"""The teaching participant of the eIRL box assembly: a user who knows how they want deviations
handled, chooses that when asked, and likes the robot's handling when it is what they want —
but who can press the wrong card, can dislike what they chose, and can change their mind.

A profile (``orchestrator/hri/profiles/alex.yaml``)::

    model: eirl
    name: alex
    mistake_rate: 0.03         # chance that a card they pick is not the one they meant (a slip)
    dislike_rate: 0.05         # chance that they dislike a handling that is what they wanted
    choice_time_s: 4.0         # simulated seconds to read the cards and pick one
    judge_time_s: 1.5          # ... to press like or dislike
    handling:                  # per step (its target): the actions they prefer, best first
      heater: [retry, pick_place tray, giveup]
    by_deviation:              # optional: per step and deviation kind, another order
      heater: {unreachable: [pick_place ring, giveup]}
    change:                    # optional: after N runs (episodes) they want something else
      after_runs: 3            # from the 4th run on ...
      handling: {tray: [giveup]}   # ... these steps' orders replace theirs

Of the actions proposed (only the feasible ones are: ``retry`` only while the part is there and
reachable), the user wants the first of their list that is among them; none of their list
proposed: the first proposed. Docs: ``docs/participants.md``.

How the three kinds of human error act (each drawn from the participant's generator, seeded
per episode by the run):

- ``mistake_rate``: when asked (Fig. 3, line 15), the card pressed is, with this chance, one of
  the other proposed cards at random — a slip, not a change of preference;
- ``dislike_rate``: when the robot did exactly what they want, they press dislike with this
  chance (the paper's way of re-teaching, Sect. 4: "the user dislikes the action performed by
  the robot which allows the robot to learn a new deviation action policy"); a handling that is
  not what they want is always disliked;
- ``change``: from run ``after_runs + 1`` on, the orders of ``change.handling`` replace theirs
  (Sect. 4: "it is possible that user might like to teach the robot a different action policy").

    >>> from hrc.orchestrator.hri.participant import open_participant
    >>> alex = open_participant("alex")
    >>> alex.wanted({"step": "heater", "deviation": "grasp_missed", "state": ["base"]},
    ...             ["retry", "pick_place tray", "giveup"])
    'retry'
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, TreeError, did_you_mean, is_finite
from hrc.source import YMap

from .participant import Participant, profile_name

KEYS = (
    "model",
    "name",
    "mistake_rate",
    "dislike_rate",
    "choice_time_s",
    "judge_time_s",
    "handling",
    "by_deviation",
    "change",
)


@dataclass(frozen=True)
class TeacherProfile:
    """What a teaching user prefers, how reliably they say so, and when they change their mind."""

    name: str
    handling: dict[str, list[str]]
    by_deviation: dict[str, dict[str, list[str]]] = field(default_factory=dict)
    mistake_rate: float = 0.0
    dislike_rate: float = 0.0
    choice_time_s: float = 4.0
    judge_time_s: float = 1.5
    change_after_runs: int | None = None  # None: they never change their mind
    changed_handling: dict[str, list[str]] = field(default_factory=dict)

    def ranking(self, step: str, deviation: str, runs: int = 0) -> list[str]:
        """The user's handling actions for a deviation at a step, best first, once ``runs`` runs
        are over (the change applies from run ``change_after_runs + 1`` on)."""
        if self.change_after_runs is not None and runs >= self.change_after_runs:
            if step in self.changed_handling:
                return self.changed_handling[step]
        return self.by_deviation.get(step, {}).get(deviation) or self.handling.get(step, [])

    def preferred(self, step: str, deviation: str, options: Sequence[str], runs: int = 0) -> str:
        """The action the user wants among ``options``."""
        for action in self.ranking(step, deviation, runs):
            if action in options:
                return action
        return options[0]


def _actions(value: Any, where: Any, what: str, problems: list[Diagnostic]) -> list[str]:
    if not isinstance(value, list) or not value or not all(isinstance(a, str) and a for a in value):
        problems.append(
            Diagnostic(
                where,
                f"{what} must be a list of handling actions, got {value!r}",
                "e.g. [retry, pick_place tray, giveup]",
            )
        )
        return []
    return list(value)


def _rate(doc: YMap, key: str, problems: list[Diagnostic]) -> float:
    value = doc.get(key, 0.0)
    ok = isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)
    if not ok or not 0.0 <= value <= 1.0:
        problems.append(
            Diagnostic(doc.where(key), f"'{key}' must be a probability between 0 and 1, got {value!r}")
        )
        return 0.0
    return float(value)


def _steps(table: Any, where: Any, what: str, problems: list[Diagnostic]) -> dict[str, list[str]]:
    if not isinstance(table, YMap) or not table:
        problems.append(
            Diagnostic(where, f"'{what}' must map steps to lists of actions", "e.g. {heater: [retry]}")
        )
        return {}
    return {str(s): _actions(a, table.where(s), f"{what}.{s}", problems) for s, a in table.items()}


#: The longest a teacher may take to answer (s): the robot waits that long for them, tick by tick.
MAX_ANSWER_S = 600.0


def read_teacher(doc: YMap, file: str) -> TeacherProfile:
    """Check and read a teaching profile; raises TreeError naming the file, line and bad value."""
    problems: list[Diagnostic] = []
    for key in doc:
        if key not in KEYS:
            hint = did_you_mean(str(key), KEYS) or "expected " + ", ".join(KEYS)
            problems.append(Diagnostic(doc.key_locs[key], f"unknown key '{key}' in an eirl profile", hint))
    rates = {key: _rate(doc, key, problems) for key in ("mistake_rate", "dislike_rate")}
    times: dict[str, float] = {}
    for key, default in (("choice_time_s", 4.0), ("judge_time_s", 1.5)):
        value = doc.get(key, default)
        ok = isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)
        if not ok or not 0 <= value <= MAX_ANSWER_S:  # a robot waits this long on the simulated clock
            problems.append(
                Diagnostic(
                    doc.where(key),
                    f"'{key}' must be a number of seconds from 0 to {MAX_ANSWER_S:g}, got {value!r}",
                )
            )
            value = default
        times[key] = float(value)
    steps = _steps(doc.get("handling"), doc.where("handling"), "handling", problems)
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
    after: int | None = None
    changed: dict[str, list[str]] = {}
    change = doc.get("change")
    if change is not None:
        if not isinstance(change, YMap):
            problems.append(
                Diagnostic(
                    doc.where("change"), "'change' must be {after_runs: N, handling: {step: [actions]}}"
                )
            )
        else:
            for key in change:
                if key not in ("after_runs", "handling"):
                    problems.append(
                        Diagnostic(
                            change.key_locs[key],
                            f"unknown key '{key}' in 'change'",
                            "expected after_runs, handling",
                        )
                    )
            n = change.get("after_runs")
            if isinstance(n, bool) or not isinstance(n, int) or n < 1:
                problems.append(
                    Diagnostic(
                        change.where("after_runs"),
                        f"'change.after_runs' must be a whole number >= 1, got {n!r}",
                    )
                )
            else:
                after = n
            changed = _steps(change.get("handling"), change.where("handling"), "change.handling", problems)
    if problems:
        raise TreeError(problems)
    return TeacherProfile(
        profile_name(doc, file),
        steps,
        by_deviation,
        rates["mistake_rate"],
        rates["dislike_rate"],
        times["choice_time_s"],
        times["judge_time_s"],
        after,
        changed,
    )


class TeachingParticipant(Participant):
    """A simulated user who teaches the robot how to handle deviations (see the module docstring)."""

    def __init__(self, profile: TeacherProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)
        self.runs = 0  # runs (episodes) over: the run in progress is run runs + 1
        self._started = False

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> TeachingParticipant:
        return cls(read_teacher(doc, file))

    def reset(self, seed: int) -> None:
        if self._started:
            self.runs += 1
        self._started = True
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 13]))

    def _chance(self, p: float) -> bool:
        return p > 0.0 and bool(self.rng.random() < p)

    def wanted(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        """What they want done among ``options`` in this run (their preference, no error)."""
        return self.profile.preferred(situation["step"], situation["deviation"], options, self.runs)

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        wanted = self.wanted(situation, options)
        others = [o for o in options if o != wanted]
        if others and self._chance(self.profile.mistake_rate):  # a wrong card
            return others[int(self.rng.integers(len(others)))]
        return wanted

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        options = situation.get("options") or [done]
        if done != self.wanted(situation, options):
            return False
        return not self._chance(self.profile.dislike_rate)

    def response_time_s(self, question: str) -> float:
        return {"choose": self.profile.choice_time_s, "judge": self.profile.judge_time_s}.get(question, 0.0)

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "eirl", "runs": self.runs + int(self._started)}
