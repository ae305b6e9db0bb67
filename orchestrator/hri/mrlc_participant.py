"""The person of MRLC's Jenga collaboration (papers/004): they mean an intention, express it in
three modalities by their own habits, and say what they think of what the robot then did.

A profile (``orchestrator/hri/profiles/<name>.yaml``, ``model: mrlc``)::

    model: mrlc
    name: user01
    intentions:                  # what they mean, and when it makes sense (Table 2's six)
      stop: {weight: 0.05}
      give_block: {weight: 1.0, when: {robot_holding: false, person_holding: false}}
      put_on_tower: {weight: 1.0, when: {robot_holding: true}}
    habits:                      # per intention, how they express it (the paper's Table 3, Fig. 8)
      stop:
        say: {"stop": 0.8, "wait a second": 0.2}    # utterances and their chances
        body: {1: 0.9, 0: 0.1}                      # body gesture (Fig. 3, 1-4; 0: none) -> chance
        hand: {3: 1.0}                              # hand gesture (Fig. 4, 1-5; 0: none)
    recognition:                 # how often the sub-classifiers read their gestures right
      body: {accuracy: 0.9}      # Kinect's body gestures
      hand: {accuracy: 0.85, confusion: {4: {4: 0.7, 1: 0.3}}}   # the hand-gesture network's
    feedback:
      silent_when_right: 0.3     # "no feedback" is tacit approval (Eq. 2)
      silent_when_wrong: 0.05
      positive: ["good job", "thanks, perfect"]
      negative: ["no, that is wrong", "not what I meant"]

The person's true intention is what the measures judge against; the robot sees only what the
sub-classifiers and the keyword classifier make of the expression (:mod:`.perception`). Body
and hand classes number 1..n as in the paper's figures; 0 means the person makes no gesture in
that modality (and the classifiers read nothing). Docs: ``docs/participants.md``::

    person = open_participant("user01")
    person.reset(seed=3)
    meant = person.intend({"robot_holding": False, "person_holding": False})   # e.g. 'give_block'
    shown = person.express(meant)     # {'utterance': 'hand me the block', 'body': 2, 'hand': 4}
    person.feedback(meant, meant)     # e.g. 'good job', or None (silence)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, Location, TreeError, is_finite, shown
from hrc.source import YMap

from .participant import Participant, profile_name
from .recognisers import read_recogniser

#: Gesture classes per modality (the paper's Fig. 3: four body gestures; Fig. 4: five hand gestures).
GESTURE_CLASSES = {"body": 4, "hand": 5}


@dataclass(frozen=True)
class Habit:
    """How a person expresses one intention: chances of utterances and of gesture classes."""

    say: dict[str, float]
    body: dict[int, float]
    hand: dict[int, float]


@dataclass(frozen=True)
class MrlcProfile:
    """A person of the Jenga collaboration (see the module docstring for each field)."""

    name: str
    weights: dict[str, float]
    when: dict[str, dict[str, Any]]
    habits: dict[str, Habit]
    confusion: dict[str, np.ndarray]  # modality -> (n + 1) x (n + 1) row-stochastic matrix, row 0 = none
    silent_when_right: float
    silent_when_wrong: float
    positive: tuple[str, ...]
    negative: tuple[str, ...]
    extra: dict[str, Any] = field(default_factory=dict)


def _probability(value: Any, where: Location, what: str, problems: list[Diagnostic]) -> float:
    ok = isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)
    if not ok or not 0.0 <= value <= 1.0:
        problems.append(
            Diagnostic(where, f"{what} must be a number between 0 and 1, got {shown(repr(value))}")
        )
        return 0.0
    return float(value)


def _chances(
    doc: Any, where: Location, what: str, problems: list[Diagnostic], keys: type, top: int | None = None
) -> dict[Any, float]:
    """A mapping of outcomes to chances that add up to 1 (within 1e-6)."""
    if not isinstance(doc, YMap) or not doc:
        problems.append(
            Diagnostic(where, f"{what} must map outcomes to their chances, e.g. {{1: 0.8, 2: 0.2}}")
        )
        return {}
    out: dict[Any, float] = {}
    for key, value in doc.items():
        here = doc.where(key)
        if keys is int:
            if isinstance(key, bool) or not isinstance(key, int) or not 0 <= key <= (top or 0):
                problems.append(Diagnostic(here, f"{what}: {shown(repr(key))} is not a class 0..{top}"))
                continue
        elif not isinstance(key, str) or not key.strip():
            problems.append(Diagnostic(here, f"{what}: {shown(repr(key))} is not an utterance"))
            continue
        out[key] = _probability(value, here, f"{what}.{key}", problems)
    if out and abs(sum(out.values()) - 1.0) > 1e-6:
        problems.append(Diagnostic(where, f"{what}: the chances add up to {sum(out.values()):g}, not 1"))
    return out


def _phrases(doc: Any, where: Location, what: str, problems: list[Diagnostic]) -> tuple[str, ...]:
    if not isinstance(doc, list) or not doc or not all(isinstance(p, str) and p.strip() for p in doc):
        problems.append(Diagnostic(where, f"{what} must be a list of sentences"))
        return ()
    return tuple(doc)


def read_profile(doc: YMap, file: str) -> MrlcProfile:
    """Check and read an MRLC profile; raises TreeError naming the file, line and bad value."""
    problems: list[Diagnostic] = []
    intentions = doc.get("intentions")
    weights: dict[str, float] = {}
    when: dict[str, dict[str, Any]] = {}
    if not isinstance(intentions, YMap) or not intentions:
        problems.append(
            Diagnostic(doc.where("intentions"), "an mrlc profile needs 'intentions: {name: {weight: w}}'")
        )
        intentions = YMap.empty(doc.where("intentions"))
    for name, entry in intentions.items():
        here = intentions.where(name)
        if not isinstance(entry, YMap):
            problems.append(Diagnostic(here, f"intentions.{name} must be a mapping like {{weight: 1.0}}"))
            continue
        weight = entry.get("weight")
        if (
            isinstance(weight, bool)
            or not isinstance(weight, int | float)
            or not is_finite(weight)
            or weight < 0
        ):
            problems.append(
                Diagnostic(
                    entry.where("weight"),
                    f"intentions.{name}.weight must be a number >= 0, got {shown(repr(weight))}",
                )
            )
            weight = 0.0
        condition = entry.get("when") or YMap.empty(entry.where("when"))
        if not isinstance(condition, YMap):
            problems.append(
                Diagnostic(entry.where("when"), f"intentions.{name}.when must map situation keys to values")
            )
            condition = YMap.empty(entry.where("when"))
        weights[str(name)], when[str(name)] = float(weight), dict(condition)
    if weights and sum(weights.values()) <= 0:
        problems.append(Diagnostic(doc.where("intentions"), "at least one intention needs a weight > 0"))
    habits_doc = doc.get("habits")
    habits: dict[str, Habit] = {}
    if not isinstance(habits_doc, YMap):
        problems.append(
            Diagnostic(doc.where("habits"), "an mrlc profile needs 'habits: {intention: {say, body, hand}}'")
        )
        habits_doc = YMap.empty(doc.where("habits"))
    for name in weights:
        entry = habits_doc.get(name)
        if not isinstance(entry, YMap):
            problems.append(
                Diagnostic(
                    habits_doc.where(name) if name in habits_doc else habits_doc.loc,
                    f"habits.{name}: how they express '{name}' is missing",
                )
            )
            continue
        habits[name] = Habit(
            say=_chances(entry.get("say"), entry.where("say"), f"habits.{name}.say", problems, str),
            body=_chances(
                entry.get("body"),
                entry.where("body"),
                f"habits.{name}.body",
                problems,
                int,
                GESTURE_CLASSES["body"],
            ),
            hand=_chances(
                entry.get("hand"),
                entry.where("hand"),
                f"habits.{name}.hand",
                problems,
                int,
                GESTURE_CLASSES["hand"],
            ),
        )
    for name in habits_doc:
        if name not in weights:
            problems.append(
                Diagnostic(
                    habits_doc.where(name), f"habits.{name}: not one of the intentions ({', '.join(weights)})"
                )
            )
    recognition = doc.get("recognition")
    confusion: dict[str, np.ndarray] = {}
    if not isinstance(recognition, YMap):
        problems.append(
            Diagnostic(
                doc.where("recognition"),
                "an mrlc profile needs 'recognition: {body: {accuracy: A}, hand: {accuracy: A}}'",
            )
        )
        recognition = YMap.empty(doc.where("recognition"))
    for modality, n in GESTURE_CLASSES.items():
        if modality not in recognition:
            problems.append(
                Diagnostic(recognition.loc, f"recognition.{modality} is missing, e.g. {{accuracy: 0.9}}")
            )
            continue
        rows = read_recogniser(
            recognition[modality],
            recognition.where(modality),
            f"recognition.{modality}",
            list(range(n + 1)),
            None,
            problems,
            exact=(0,),  # no gesture is read as none, and nothing is read as none
        )
        confusion[modality] = np.array(rows)
    feedback = doc.get("feedback")
    if not isinstance(feedback, YMap):
        problems.append(
            Diagnostic(
                doc.where("feedback"), "an mrlc profile needs 'feedback: {positive: [...], negative: [...]}'"
            )
        )
        feedback = YMap.empty(doc.where("feedback"))
    silent_right = _probability(
        feedback.get("silent_when_right", 0.0),
        feedback.where("silent_when_right"),
        "feedback.silent_when_right",
        problems,
    )
    silent_wrong = _probability(
        feedback.get("silent_when_wrong", 0.0),
        feedback.where("silent_when_wrong"),
        "feedback.silent_when_wrong",
        problems,
    )
    positive = _phrases(feedback.get("positive"), feedback.where("positive"), "feedback.positive", problems)
    negative = _phrases(feedback.get("negative"), feedback.where("negative"), "feedback.negative", problems)
    if problems:
        raise TreeError(problems)
    return MrlcProfile(
        name=profile_name(doc, file),
        weights=weights,
        when=when,
        habits=habits,
        confusion=confusion,
        silent_when_right=silent_right,
        silent_when_wrong=silent_wrong,
        positive=positive,
        negative=negative,
    )


class MrlcParticipant(Participant):
    """A person who means intentions and expresses them by habit (see the module docstring)."""

    def __init__(self, profile: MrlcProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> MrlcParticipant:
        return cls(read_profile(doc, file))

    def reset(self, seed: int) -> None:
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 17]))

    def intend(self, situation: Mapping[str, Any]) -> str:
        """The intention they mean now: one of those whose ``when`` holds in ``situation``, by weight
        (none holds: any of them, by weight)."""
        p = self.profile
        fitting = [i for i in p.weights if all(_holds(situation.get(k), v) for k, v in p.when[i].items())]
        names = [i for i in (fitting or list(p.weights)) if p.weights[i] > 0] or list(p.weights)
        w = np.array([p.weights[i] for i in names], dtype=float)
        w = w / w.sum() if w.sum() > 0 else np.full(len(names), 1.0 / len(names))
        return names[int(self.rng.choice(len(names), p=w))]

    def express(self, intention: str) -> dict[str, Any]:
        """What they say and the gestures they make for ``intention`` (before any classifier)."""
        habit = self.profile.habits[intention]
        return {
            "utterance": self._draw(habit.say),
            "body": int(self._draw(habit.body)),
            "hand": int(self._draw(habit.hand)),
        }

    def recognised(self, modality: str, true_class: int) -> int:
        """What the modality's sub-classifier reads of ``true_class`` (a draw from the confusion row)."""
        row = self.profile.confusion[modality][true_class]
        return int(self.rng.choice(len(row), p=row))

    def feedback(self, meant: str, done: str) -> str | None:
        """The sentence they say after the robot acted on ``done`` when they meant ``meant``, or
        None when they stay silent."""
        p = self.profile
        right = done == meant
        if self.rng.random() < (p.silent_when_right if right else p.silent_when_wrong):
            return None
        bank = p.positive if right else p.negative
        return bank[int(self.rng.integers(len(bank)))]

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "mrlc"}

    def _draw(self, chances: Mapping[Any, float]) -> Any:
        keys = list(chances)
        return keys[int(self.rng.choice(len(keys), p=np.array([chances[k] for k in keys])))]


def _holds(value: Any, wanted: Any) -> bool:
    """Whether a situation value fits a profile's ``when`` value: a boolean asks whether the value
    is there at all (``robot_holding: true`` fits a block's name, ``false`` fits null), anything
    else must be equal."""
    if isinstance(wanted, bool):
        return bool(value) == wanted
    return bool(value == wanted)


def check_intentions(profile: MrlcProfile, intentions: Sequence[str]) -> list[str]:
    """The profile's intentions that are not among ``intentions`` (a tree's branches)."""
    return [i for i in profile.weights if i not in intentions]
