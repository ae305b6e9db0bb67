"""``model: scripted``: a participant whose profile says, in plain terms, what they do.

The simplest simulated person: no emotion model, no learning, no noise — they ask for the parts
the profile lists, in its order, take only what it says they take, pick the card it names, and
show the emotion it gives (fixed, or by a rule over the handover's measurements). Every field
is optional; without one, they do what the table in docs/participants.md ("A scripted
participant") states::

    # people/ordered.yaml
    model: scripted
    asks_for: [block_red, block_blue]   # in this order; then nothing more
    accepts: requested                  # they refuse any part but the one they asked for
    emotion:
      rules:
        - {when: {peak_tool_speed: {above: 0.5}}, feel: fear}
        - {when: {right_part: false}, feel: surprise}
      otherwise: happiness

    person = open_participant("people/ordered.yaml")
    person.request(["block_blue", "block_red"])        # 'block_red'
    person.accept("block_blue", "block_red")           # False: the world's person refuses it
    person.react({"peak_tool_speed": 0.7})             # 'fear'

The fields, their defaults and what reads them (the node that asks):

=============  ======================================  ==========================================
field          default                                 read by
=============  ======================================  ==========================================
asks_for       every part offered, in the tree's order  ``request_part``
accepts        ``requested``: only the part asked for   ``handover`` (the world's person refuses)
picks          the first card offered                   ``recover`` (choose)
likes          ``all``                                  ``recover`` (judge)
emotion        ``neutral``                              ``react``
means          ``[give_block]``, in turn                ``perceive`` (intend)
says           the intention's words ("give block")     ``perceive`` (express)
feedback       silence                                  ``spoken_feedback``
answers_in_s   0 s                                      every question: the robot waits that long
body           the world's default hand                 the world's person (as every profile)
=============  ======================================  ==========================================
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

from hrc.errors import Diagnostic, Location, TreeError, did_you_mean, is_finite, shown
from hrc.source import YMap, YSeq

from .participant import EMOTIONS, INTENTIONS, Participant, profile_name

#: The measurements of a handover a rule may test (``handover``'s ``experience`` output).
MEASUREMENTS = (
    "peak_tool_speed",
    "reach_m",
    "waited_s",
    "right_part",
    "release_distance_m",
    "halt_s",
    "delay_s",
    "speed",
    "drop_off_distance",
)
#: How a rule compares a measurement: ``{above: 0.5}``, ``{below: 2}``, ``{is: false}``.
COMPARISONS = ("above", "below", "is")
FIELDS = (
    "model",
    "name",
    "asks_for",
    "accepts",
    "picks",
    "likes",
    "emotion",
    "means",
    "says",
    "feedback",
    "answers_in_s",
    "body",
)
BODY_FIELDS = ("reach_speed", "retract_speed", "reaction_time_s")


@dataclass(frozen=True)
class Rule:
    """``{when: {measurement: {comparison: value}, ...}, feel: emotion}``: every test must hold."""

    tests: tuple[tuple[str, str, Any], ...]
    feel: str

    def holds(self, experience: Mapping[str, Any]) -> bool:
        for name, comparison, value in self.tests:
            measured = experience.get(name)
            if comparison == "is":
                if measured != value:
                    return False
            elif not isinstance(measured, int | float) or isinstance(measured, bool):
                return False  # not measured (e.g. no release after a refusal): the rule does not hold
            elif comparison == "above" and not measured > value:
                return False
            elif comparison == "below" and not measured < value:
                return False
        return True


@dataclass(frozen=True)
class ScriptedProfile:
    """A scripted person's profile, read and checked (see the module docstring)."""

    name: str
    asks_for: tuple[str, ...] | None = None  # None: every part offered, in order
    accepts: str | tuple[str, ...] = "requested"  # 'requested', 'any', or parts they take unasked
    picks: Mapping[str, str] = field(default_factory=dict)  # step or deviation (or 'default') -> card
    likes: str | tuple[str, ...] = "all"  # 'all', 'none', or the cards they like
    rules: tuple[Rule, ...] = ()
    otherwise: str = "neutral"
    means: tuple[str, ...] = ("give_block",)
    says: Mapping[str, str] = field(default_factory=dict)
    feedback: Mapping[str, str] = field(default_factory=dict)  # 'right' / 'wrong' -> sentence
    answers_in_s: float = 0.0
    body: Mapping[str, float] = field(default_factory=dict)


class _Reader:
    """Reads one profile, collecting every problem at its line before raising them together."""

    def __init__(self, doc: YMap, file: str):
        self.doc, self.file = doc, file
        self.problems: list[Diagnostic] = []

    def error(self, loc: Location, message: str, hint: str | None = None) -> None:
        self.problems.append(Diagnostic(loc, message, hint))

    def names(self, key: str, what: str) -> tuple[str, ...] | None:
        value = self.doc.get(key)
        if value is None:
            return None
        if isinstance(value, str):
            value = [value]
        if not isinstance(value, list) or not all(isinstance(v, str) and v for v in value):
            self.error(self.doc.where(key), f"'{key}' must be a list of {what}, got {shown(repr(value))}")
            return None
        return tuple(value)

    def choice_or_names(self, key: str, words: tuple[str, ...], default: str) -> str | tuple[str, ...]:
        value = self.doc.get(key, default)
        if isinstance(value, str) and value in words:
            return value
        if isinstance(value, list) and all(isinstance(v, str) and v for v in value):
            return tuple(value)
        self.error(
            self.doc.where(key),
            f"'{key}' must be {' or '.join(repr(w) for w in words)} or a list of names, "
            f"got {shown(repr(value))}",
        )
        return default

    def sentences(self, key: str, allowed: tuple[str, ...] | None) -> dict[str, str]:
        value = self.doc.get(key)
        if value is None:
            return {}
        if not isinstance(value, YMap):
            self.error(self.doc.where(key), f"'{key}' must be a mapping, got {shown(repr(value))}")
            return {}
        found: dict[str, str] = {}
        for name, text in value.items():
            if allowed is not None and name not in allowed:
                self.unknown(value.where(name), key, str(name), allowed)
            elif not isinstance(text, str):
                self.error(value.where(name), f"'{key}.{name}' must be text, got {shown(repr(text))}")
            else:
                found[str(name)] = text
        return found

    def unknown(self, loc: Location, where: str, name: str, known: Sequence[str]) -> None:
        guess = did_you_mean(name, known)
        self.error(
            loc,
            f"unknown {where} {shown(repr(name))}",
            (f"{guess} " if guess else "") + "expected one of " + ", ".join(known),
        )

    def emotion(self) -> tuple[tuple[Rule, ...], str]:
        value, loc = self.doc.get("emotion", "neutral"), self.doc.where("emotion")
        if isinstance(value, str):
            return (), self.feeling(value, loc, "emotion")
        if not isinstance(value, YMap):
            self.error(
                loc,
                f"'emotion' must be an emotion or {{rules: [...], otherwise: E}}, got {shown(repr(value))}",
            )
            return (), "neutral"
        for key in value:
            if key not in ("rules", "otherwise"):
                self.unknown(value.where(key), "key of 'emotion'", str(key), ("rules", "otherwise"))
        otherwise = self.feeling(
            value.get("otherwise", "neutral"), value.where("otherwise"), "emotion.otherwise"
        )
        rules_doc = value.get("rules") or []
        if not isinstance(rules_doc, list):
            self.error(value.where("rules"), "'emotion.rules' must be a list of {when: {...}, feel: E}")
            return (), otherwise
        rules = [self.rule(item, rules_doc, i) for i, item in enumerate(rules_doc)]
        return tuple(r for r in rules if r is not None), otherwise

    def rule(self, item: Any, seq: list, i: int) -> Rule | None:
        loc = seq.where(i) if isinstance(seq, YSeq) else self.doc.where("emotion")
        if not isinstance(item, YMap) or set(item) != {"when", "feel"} or not isinstance(item["when"], YMap):
            self.error(
                loc,
                "a rule is {when: {measurement: {above|below|is: value}}, feel: EMOTION}, "
                f"got {shown(repr(item))}",
                "e.g. {when: {peak_tool_speed: {above: 0.5}}, feel: fear}",
            )
            return None
        tests = []
        for name, test in item["when"].items():
            where = item["when"].where(name)
            if name not in MEASUREMENTS:
                self.unknown(where, "measurement", str(name), MEASUREMENTS)
                continue
            if not isinstance(test, YMap):  # {right_part: false} is {right_part: {is: false}}
                test = {"is": test}
            for comparison, bound in test.items():
                if comparison not in COMPARISONS:
                    self.unknown(where, f"comparison of '{name}'", str(comparison), COMPARISONS)
                elif comparison != "is" and not _number(bound):
                    self.error(
                        where, f"'{name}: {{{comparison}: ...}}' needs a number, got {shown(repr(bound))}"
                    )
                else:
                    tests.append((str(name), str(comparison), bound))
        return Rule(tuple(tests), self.feeling(item["feel"], item.where("feel"), "feel"))

    def feeling(self, value: Any, loc: Location, key: str) -> str:
        if value in EMOTIONS:
            return str(value)
        self.unknown(loc, f"'{key}' emotion", str(value), EMOTIONS)
        return "neutral"

    def intentions(self) -> tuple[str, ...]:
        means = self.names("means", "intentions")
        if means is None:
            return ScriptedProfile.means
        for i, intention in enumerate(means):
            if intention not in INTENTIONS:
                seq = self.doc.get("means")
                where = seq.where(i) if isinstance(seq, YSeq) else self.doc.where("means")
                self.unknown(where, "intention", intention, INTENTIONS)
        return means

    def seconds(self) -> float:
        value = self.doc.get("answers_in_s", 0.0)
        if not _number(value) or value < 0:
            self.error(
                self.doc.where("answers_in_s"),
                f"'answers_in_s' must be a number >= 0, got {shown(repr(value))}",
            )
            return 0.0
        return float(value)

    def body(self) -> dict[str, float]:
        doc = self.doc.get("body")
        if doc is None:
            return {}
        if not isinstance(doc, YMap):
            self.error(self.doc.where("body"), "'body' must be a mapping like {reach_speed: 0.25}")
            return {}
        body = {}
        for k, value in doc.items():
            if k not in BODY_FIELDS:
                self.unknown(doc.where(k), "key of 'body'", str(k), BODY_FIELDS)
            elif not _number(value) or value < 0:
                self.error(doc.where(k), f"'body.{k}' must be a number >= 0, got {shown(repr(value))}")
            else:
                body[str(k)] = float(value)
        return body


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)


def read_profile(doc: YMap, file: str) -> ScriptedProfile:
    """Check and read a scripted profile; raises :class:`TreeError` with every problem at its line."""
    r = _Reader(doc, file)
    for key in doc:
        if key not in FIELDS:
            r.unknown(doc.where(key), "field", str(key), FIELDS)
    picks_doc = doc.get("picks")
    picks = {"default": picks_doc} if isinstance(picks_doc, str) else r.sentences("picks", None)
    rules, otherwise = r.emotion()
    profile = ScriptedProfile(
        name=profile_name(doc, file),
        asks_for=r.names("asks_for", "part names"),
        accepts=r.choice_or_names("accepts", ("requested", "any"), "requested"),
        picks=picks,
        likes=r.choice_or_names("likes", ("all", "none"), "all"),
        rules=rules,
        otherwise=otherwise,
        means=r.intentions(),
        says=r.sentences("says", INTENTIONS),
        feedback=r.sentences("feedback", ("right", "wrong")),
        answers_in_s=r.seconds(),
        body=r.body(),
    )
    if r.problems:
        raise TreeError(r.problems)
    return profile


class ScriptedParticipant(Participant):
    """A person who does what their profile says: see the module docstring."""

    def __init__(self, profile: ScriptedProfile):
        self.profile = profile
        self.name = profile.name
        self._meant = 0  # how many intentions they have meant this episode

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> ScriptedParticipant:
        return cls(read_profile(doc, file))

    def reset(self, seed: int) -> None:
        self._meant = 0

    def request(self, parts: Sequence[str]) -> str | None:
        """The first part of ``asks_for`` still among ``parts``; without ``asks_for``, the first of
        ``parts``; None once none is left."""
        if self.profile.asks_for is None:
            return parts[0] if parts else None
        return next((p for p in self.profile.asks_for if p in parts), None)

    def accept(self, part: str, requested: str | None) -> bool:
        accepts = self.profile.accepts
        if accepts == "any" or part == requested or (requested is None and accepts == "requested"):
            return True
        return isinstance(accepts, tuple) and part in accepts

    def hand_accepts(self) -> Callable[[str, str | None], bool] | None:
        return self.accept

    def react(self, experience: Mapping[str, Any]) -> str:
        """The ``feel`` of the first rule whose tests all hold, else ``otherwise``."""
        return next((r.feel for r in self.profile.rules if r.holds(experience)), self.profile.otherwise)

    def choose(self, situation: Mapping[str, Any], options: Sequence[str]) -> str:
        """The card ``picks`` names for the situation's step, else for its deviation, else its
        ``default``, when that card is offered; otherwise the first card offered."""
        picks = self.profile.picks
        for key in (situation.get("step"), situation.get("deviation"), "default"):
            card = picks.get(key) if isinstance(key, str) else None
            if card in options:
                return str(card)
        return options[0]

    def judge(self, situation: Mapping[str, Any], done: str) -> bool:
        likes = self.profile.likes
        return likes == "all" or (isinstance(likes, tuple) and done in likes)

    def response_time_s(self, question: str) -> float:
        return self.profile.answers_in_s

    def intend(self, situation: Mapping[str, Any]) -> str:
        means = self.profile.means
        intention = means[self._meant % len(means)]
        self._meant += 1
        return intention

    def express(self, intention: str) -> dict[str, Any]:
        """The sentence ``says`` gives for the intention (else its words); no gesture (class 0)."""
        return {
            "utterance": self.profile.says.get(intention, intention.replace("_", " ")),
            "body": 0,
            "hand": 0,
        }

    def recognised(self, modality: str, true_class: int) -> int:
        return true_class  # scripted: what they show is read as it is

    def feedback(self, meant: str, done: str) -> str | None:
        return self.profile.feedback.get("right" if meant == done else "wrong")

    def body(self) -> Mapping[str, float]:
        return self.profile.body

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "scripted"}
