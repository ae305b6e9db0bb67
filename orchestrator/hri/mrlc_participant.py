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
from hrc.policies.ddqn import feedback_reward
from hrc.source import YMap, YSeq

from .participant import Participant, profile_name
from .perception import keyword_class, sentiment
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
    #: Where each feedback sentence is written: (bank, index) -> its location in the profile.
    phrase_locs: dict[tuple[str, int], Location] = field(default_factory=dict, compare=False)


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


def _phrases(
    doc: Any, where: Location, what: str, problems: list[Diagnostic], locs: dict[tuple[str, int], Location]
) -> tuple[str, ...]:
    if not isinstance(doc, list) or not doc or not all(isinstance(p, str) and p.strip() for p in doc):
        problems.append(Diagnostic(where, f"{what} must be a list of sentences"))
        return ()
    bank = what.rsplit(".", 1)[-1]
    for k in range(len(doc)):
        locs[(bank, k)] = doc.where(k) if isinstance(doc, YSeq) else where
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
    locs: dict[tuple[str, int], Location] = {}
    positive = _phrases(
        feedback.get("positive"), feedback.where("positive"), "feedback.positive", problems, locs
    )
    negative = _phrases(
        feedback.get("negative"), feedback.where("negative"), "feedback.negative", problems, locs
    )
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
        phrase_locs=locs,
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

    def calibration(self) -> list[Diagnostic]:
        """A warning at each feedback sentence the shipped sentiment reader takes otherwise than
        it is meant under Eq. 2 (praise read as disapproval, or a complaint as approval)."""
        return misread_phrases(self.profile)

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


def reads_as_meant(profile: MrlcProfile, neutral: str = "positive") -> dict[str, float]:
    """How often Eq. 2 reads the person's spoken feedback as it is meant, when they speak: the
    share of their ``positive`` sentences read as +10 (``right``: P(+10 | right intention,
    spoken)) and of their ``negative`` ones read as -10 (``wrong``), each sentence drawn equally
    often (as :meth:`MrlcParticipant.feedback` draws them), with the shipped VADER.

    >>> p = MrlcProfile("x", {}, {}, {}, {}, 0.0, 0.0, ("good job", "that's it"), ("wrong", "no no"))
    >>> reads_as_meant(p)   # "no no" reads as praise to VADER
    {'right': 1.0, 'wrong': 0.5}
    """

    def share(bank: Sequence[str], sign: float) -> float:
        return float(np.mean([feedback_reward(sentiment(s), 1.0, neutral) == sign for s in bank]))

    return {"right": share(profile.positive, 1.0), "wrong": share(profile.negative, -1.0)}


def misread_phrases(profile: MrlcProfile, neutral: str = "positive") -> list[Diagnostic]:
    """A warning at each of the profile's feedback sentences Eq. 2 reads against its meaning."""
    out = []
    for bank, phrases, meant in (("positive", profile.positive, 1.0), ("negative", profile.negative, -1.0)):
        for k, phrase in enumerate(phrases):
            score = sentiment(phrase)
            if feedback_reward(score, 1.0, neutral) != meant:
                where = profile.phrase_locs.get((bank, k), Location(profile.name, 1, 1))
                read = "disapproval (-10)" if meant > 0 else "approval (+10)"
                out.append(
                    Diagnostic(
                        where,
                        f"feedback.{bank}: VADER scores {shown(repr(phrase))} {score:.3f}, which Eq. 2 "
                        f"reads as {read}; this person's feedback departs from the calibration",
                        "write sentences the sentiment reader takes as they are meant "
                        "(docs/participants.md#the-mrlc-participant-model-mrlc)",
                        severity="warning",
                    )
                )
    return out


def modality_chances(
    profile: MrlcProfile, intention: str, keywords: Mapping[str, int]
) -> dict[str, dict[int, float]]:
    """What the robot perceives of ``intention`` expressed by this person, per modality: the
    chance of each speech keyword class (their utterances through the keyword table) and of each
    body and hand class as the classifiers read it (their gestures through the confusion rows).

    >>> habit = Habit({"go now": 0.5, "hm": 0.5}, {1: 1.0}, {2: 1.0})
    >>> hand = np.array([[1, 0, 0], [0, 1, 0], [0, 0.5, 0.5]])
    >>> conf = {"body": np.array([[1, 0], [0.2, 0.8]]), "hand": hand}
    >>> p = MrlcProfile("x", {"go": 1.0}, {"go": {}}, {"go": habit}, conf, 0, 0, ("ok",), ("no",))
    >>> modality_chances(p, "go", {"go now": 3})
    {'speech': {3: 0.5, 0: 0.5}, 'body': {0: 0.2, 1: 0.8}, 'hand': {1: 0.5, 2: 0.5}}
    """
    habit = profile.habits[intention]
    speech: dict[int, float] = {}
    for utterance, chance in habit.say.items():
        c = keyword_class(utterance, keywords)
        speech[c] = speech.get(c, 0.0) + chance
    out: dict[str, dict[int, float]] = {"speech": speech}
    for modality, shown_chances in (("body", habit.body), ("hand", habit.hand)):
        read = np.zeros(profile.confusion[modality].shape[1])
        for shown_class, chance in shown_chances.items():
            read += chance * profile.confusion[modality][shown_class]
        out[modality] = {int(c): float(v) for c, v in enumerate(read) if v > 0}
    return out


def bayes_ceiling(profile: MrlcProfile, keywords: Mapping[str, int], prior: Mapping[str, float]) -> float:
    """The best test success any learner that sees only s = [m1, m2, m3] can have with this
    person: sum over s of max_i P(i) P(s | i), with ``prior`` the intentions they meant (counts or
    chances; normalised here) and P(s | i) the product of :func:`modality_chances` (the modalities
    are drawn independently given the intention). A learner that acted on the most probable
    intention for every s would reach it.

    Two intentions, told apart only by the hand gesture, read right 0.8 of the time:

    >>> h = lambda c: Habit({"hi": 1.0}, {0: 1.0}, {c: 1.0})
    >>> conf = {"body": np.eye(2), "hand": np.array([[1, 0, 0], [0, 0.8, 0.2], [0, 0.2, 0.8]])}
    >>> habits = {"a": h(1), "b": h(2)}
    >>> p = MrlcProfile("x", {"a": 1, "b": 1}, {"a": {}, "b": {}}, habits, conf, 0, 0, ("ok",), ("no",))
    >>> round(bayes_ceiling(p, {}, {"a": 50, "b": 50}), 6), round(bayes_ceiling(p, {}, {"a": 90, "b": 10}), 6)
    (0.8, 0.9)
    """
    names = [i for i, n in prior.items() if n > 0]
    total = float(sum(prior[i] for i in names))
    if not names or total <= 0:
        raise ValueError("bayes_ceiling needs the intentions meant, with a count > 0")
    joint: dict[tuple[int, int, int], dict[str, float]] = {}
    for i in names:
        ch = modality_chances(profile, i, keywords)
        for m1, p1 in ch["speech"].items():
            for m2, p2 in ch["body"].items():
                for m3, p3 in ch["hand"].items():
                    cell = joint.setdefault((m1, m2, m3), {})
                    cell[i] = cell.get(i, 0.0) + prior[i] / total * p1 * p2 * p3
    return float(sum(max(cell.values()) for cell in joint.values()))


def questionnaire(profile: MrlcProfile, keywords: Mapping[str, int]) -> list[tuple[dict[str, int], str]]:
    """The person's answers to the paper's questionnaire (Sec. 4.3.1, Table 3: for each intention,
    the keyword, body gesture and hand gesture they use): per intention, their most frequent
    utterance's keyword class and their most frequent gesture of each modality, as shown (a
    questionnaire is not read by the classifiers), as (observation, intention) pairs.

    >>> habit = Habit({"go now": 0.7, "hm": 0.3}, {1: 0.6, 2: 0.4}, {0: 1.0})
    >>> p = MrlcProfile("x", {"go": 1.0}, {"go": {}}, {"go": habit}, {}, 0, 0, ("ok",), ("no",))
    >>> questionnaire(p, {"go now": 3})
    [({'speech': 3, 'body': 1, 'hand': 0}, 'go')]
    """
    out = []
    for intention, habit in profile.habits.items():

        def mode(chances: Mapping[Any, float]) -> Any:
            return max(chances, key=lambda k: chances[k])  # the first of the most frequent

        observation = {
            "speech": keyword_class(mode(habit.say), keywords),
            "body": int(mode(habit.body)),
            "hand": int(mode(habit.hand)),
        }
        out.append((observation, intention))
    return out


def check_intentions(profile: MrlcProfile, intentions: Sequence[str]) -> list[str]:
    """The profile's intentions that are not among ``intentions`` (a tree's branches)."""
    return [i for i in profile.weights if i not in intentions]
