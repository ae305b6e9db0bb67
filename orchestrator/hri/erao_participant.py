"""Simulated participants: principled models of a person, with their parameters in profile files.

:class:`EraoParticipant` is the person of the ERAO birdhouse task: they ask for parts one at a
time and, after each handover, feel one of the seven emotions according to what the robot
*measurably* did — its peak tool speed near them, how far they had to reach for the part, how
long they waited, whether it was the part they asked for — compared with their own preferences
and tolerances, plus what is left of the discomfort of the handovers before (it fades by the
profile's ``carry_over`` per handover). The robot does not see that emotion: it sees what an
emotion recogniser reports, drawn from the profile's confusion matrix (``recogniser:``). The
model and its equations are written down in ``docs/participants.md``::

    person = open_participant("cautious")         # orchestrator/hri/profiles/cautious.yaml
    person.reset(seed=3)
    person.request(["base", "roof_left"])          # 'base'
    person.react({"peak_tool_speed": 0.9, "reach_m": 0.04, "waited_s": 2.0,
                  "right_part": True})             # what the recogniser reports, e.g. 'fear'
    person.felt()                                  # what they truly felt: 'fear'

The recogniser's default accuracy: the paper reads the emotion from face and voice with the
recogniser of its refs. [6]-[7] (Murphy et al.'s lightweight CNN) and reports no accuracy for
it; the default :data:`DEFAULT_ACCURACY` is 0.751, the seven-class (six basic emotions and
neutral) accuracy of a CNN ensemble on FER-2013 (Dalyan et al., "Acknowledge of Emotions for
Improving Student-Robot Interaction", Intelligent Automation & Soft Computing 37(1), 2023,
doi:10.32604/iasc.2023.030674), with its errors spread evenly over the other six emotions.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, TreeError, is_finite, shown
from hrc.source import YMap

from .participant import EMOTIONS, Participant, profile_name
from .recognisers import read_recogniser

#: The four kinds of discomfort the model tells apart, each felt as an emotion of the profile's.
DISCOMFORTS = ("speed", "reach", "wait", "part")
#: P(recognised = felt) of the default recogniser (see the module docstring for its source).
DEFAULT_ACCURACY = 0.751
#: How much of a handover's discomfort is left at the next one, when the profile does not say.
DEFAULT_CARRY_OVER = 0.5


@dataclass(frozen=True)
class EraoProfile:
    """A person's preferences and tolerances (see docs/participants.md for each symbol)."""

    name: str
    comfort_speed: float  # v_c, m/s: tool speeds near them up to this are comfortable
    speed_tolerance: float  # sigma_v, m/s
    preferred_reach: float  # r*, m: how far from their palm they like to take a part
    reach_tolerance: float  # sigma_r, m
    patience_s: float  # T_p, s: waiting up to this is fine
    wait_tolerance_s: float  # sigma_T, s
    wrong_part: float  # D_part when handed a part they did not ask for
    noise: float  # sigma_n: day-to-day variability of their reactions
    happy_below: float  # theta_h
    negative_above: float  # theta_n
    emotions: dict[str, str] = field(default_factory=dict)  # discomfort -> emotion it is felt as
    order: tuple[str, ...] = ()  # the order in which they ask for parts (empty: as offered)
    #: How their hand moves, as the profile gives it (``reach_speed``, ``retract_speed``,
    #: ``reaction_time_s``): the world's person takes these over its defaults.
    body: dict[str, float] = field(default_factory=dict)
    carry_over: float = DEFAULT_CARRY_OVER  # kappa of Eq. P8: the share of discomfort left per handover
    #: The recogniser's confusion matrix, P(recognised | felt): rows and columns EMOTIONS (Eq. P9).
    confusion: tuple[tuple[float, ...], ...] = ()


_NUMBERS = (
    "comfort_speed",
    "speed_tolerance",
    "preferred_reach",
    "reach_tolerance",
    "patience_s",
    "wait_tolerance_s",
    "wrong_part",
    "noise",
    "happy_below",
    "negative_above",
)


def read_profile(doc: YMap, file: str) -> EraoProfile:
    """Check and read an ERAO profile; raises TreeError naming the file, line and bad value."""
    problems: list[Diagnostic] = []
    values: dict[str, Any] = {}
    prefs = doc.get("preferences")
    if not isinstance(prefs, YMap):
        raise TreeError(
            [Diagnostic(doc.where("preferences"), "an erao profile needs a 'preferences' mapping")]
        )
    for key in _NUMBERS:
        value = prefs.get(key)
        if not isinstance(value, int | float) or isinstance(value, bool) or not is_finite(value) or value < 0:
            problems.append(
                Diagnostic(prefs.where(key), f"'{key}' must be a number >= 0, got {shown(repr(value))}")
            )
            value = 0.0
        values[key] = float(value)
    for key in ("speed_tolerance", "reach_tolerance", "wait_tolerance_s"):
        if values[key] == 0.0:
            problems.append(Diagnostic(prefs.where(key), f"'{key}' must be > 0"))
    emotions = doc.get("emotions") or YMap.empty(doc.where("emotions"))
    if not isinstance(emotions, YMap):
        problems.append(Diagnostic(doc.where("emotions"), "'emotions' must map discomforts to emotions"))
        emotions = YMap.empty(doc.where("emotions"))
    for discomfort in DISCOMFORTS:
        if emotions.get(discomfort) not in EMOTIONS:
            where = emotions.where(discomfort) if isinstance(emotions, YMap) else doc.loc
            problems.append(
                Diagnostic(
                    where,
                    f"emotions.{discomfort} must be one of {', '.join(EMOTIONS)}, got "
                    f"{shown(repr(emotions.get(discomfort)))}",
                )
            )
    body_doc = doc.get("body") or YMap.empty(doc.where("body"))
    body: dict[str, float] = {}
    if not isinstance(body_doc, YMap):
        problems.append(Diagnostic(doc.where("body"), "'body' must be a mapping like {reach_speed: 0.25}"))
        body_doc = YMap.empty(doc.where("body"))
    for k in ("reach_speed", "retract_speed", "reaction_time_s"):
        if k not in body_doc:
            continue
        value = body_doc[k]
        if not isinstance(value, int | float) or isinstance(value, bool) or not is_finite(value) or value < 0:
            problems.append(
                Diagnostic(body_doc.where(k), f"'body.{k}' must be a number >= 0, got {shown(repr(value))}")
            )
        else:
            body[k] = float(value)
    order_doc = doc.get("order") or ()
    if not isinstance(order_doc, list | tuple) or not all(isinstance(part, str) for part in order_doc):
        problems.append(Diagnostic(doc.where("order"), "'order' must be a list of part names"))
        order_doc = ()
    order = tuple(order_doc)
    carry_over = doc.get("carry_over", DEFAULT_CARRY_OVER)
    if not _number(carry_over) or not 0.0 <= carry_over < 1.0:
        problems.append(
            Diagnostic(
                doc.where("carry_over"),
                f"'carry_over' must be a number from 0 to below 1 (the share of a handover's "
                f"discomfort left at the next one), got {shown(repr(carry_over))}",
            )
        )
        carry_over = DEFAULT_CARRY_OVER
    confusion = _read_recogniser(doc, problems)
    if problems:
        raise TreeError(problems)
    return EraoProfile(
        name=profile_name(doc, file),
        emotions=dict(emotions),
        order=order,
        body=body,
        carry_over=float(carry_over),
        confusion=confusion,
        **values,
    )


def _number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)


def _read_recogniser(doc: YMap, problems: list[Diagnostic]) -> tuple[tuple[float, ...], ...]:
    """The confusion matrix of ``recogniser: {accuracy: A, confusion: {felt: {recognised: p}}}``:
    every row is A on the diagonal and (1 - A) / 6 elsewhere, except the rows ``confusion`` gives."""
    value, where = doc.get("recogniser"), doc.where("recogniser")
    return read_recogniser(value, where, "recogniser", EMOTIONS, DEFAULT_ACCURACY, problems)


class EraoParticipant(Participant):
    """A person who feels the robot's handovers: see the module docstring and docs/participants.md."""

    def __init__(self, profile: EraoProfile):
        self.profile = profile
        self.name = profile.name
        self.rng = np.random.default_rng(0)
        self.carried = dict.fromkeys(DISCOMFORTS, 0.0)  # D_k of the last handover (Eq. P8)
        self.last_felt = "neutral"
        self.last_emotion = "neutral"  # the last recognised one

    @classmethod
    def from_profile(cls, doc: YMap, file: str) -> EraoParticipant:
        return cls(read_profile(doc, file))

    def body(self) -> Mapping[str, float]:
        return self.profile.body

    def reset(self, seed: int) -> None:
        """A new birdhouse: a new seed. What is left of their discomfort stays with them, as the
        robot's settings and the emotion it saw stay with the tree (``carry:``)."""
        self.rng = np.random.default_rng(np.random.SeedSequence([seed, 11]))

    def request(self, parts: Sequence[str]) -> str | None:
        remaining = list(parts)
        if not remaining:
            return None
        for part in self.profile.order:
            if part in remaining:
                return part
        return remaining[0]

    def discomfort(self, experience: Mapping[str, Any]) -> dict[str, float]:
        """The four discomfort terms of a handover (docs/participants.md, Eq. P1-P4)."""
        p = self.profile
        speed = float(experience.get("peak_tool_speed") or 0.0)
        reach = float(experience.get("reach_m") or 0.0)
        waited = float(experience.get("waited_s") or 0.0)
        right = experience.get("right_part", True)
        return {
            "speed": max(0.0, speed - p.comfort_speed) / p.speed_tolerance,  # Eq. P1
            "reach": abs(reach - p.preferred_reach) / p.reach_tolerance,  # Eq. P2
            "wait": max(0.0, waited - p.patience_s) / p.wait_tolerance_s,  # Eq. P3
            "part": 0.0 if right else p.wrong_part,  # Eq. P4
        }

    def feel(self, experience: Mapping[str, Any]) -> str:
        """The emotion they truly feel after this handover (Eqs. P1-P8); updates what is carried."""
        p = self.profile
        fresh = self.discomfort(experience)
        # Eq. P8: what is left of the last handover's discomfort, unless this one's is larger
        terms = {k: max(fresh[k], p.carry_over * self.carried[k]) for k in DISCOMFORTS}
        self.carried = terms
        total = sum(terms.values()) + float(self.rng.normal(0.0, p.noise))  # Eq. P5
        if total < p.happy_below:  # Eq. P6
            emotion = "happiness"
        elif total < p.negative_above:
            emotion = "neutral"
        elif max(terms.values()) == 0.0:  # only a bad day: nothing the robot did
            emotion = "neutral"
        else:  # the strongest discomfort is what they feel (Eq. P7)
            emotion = p.emotions[max(DISCOMFORTS, key=lambda k: terms[k])]
        self.last_felt = emotion
        return emotion

    def recognise(self, emotion: str) -> str:
        """What the robot's emotion recogniser reports for a felt ``emotion`` (Eq. P9)."""
        row = self.profile.confusion[EMOTIONS.index(emotion)] if self.profile.confusion else None
        if row is None:
            return emotion
        return EMOTIONS[int(self.rng.choice(len(EMOTIONS), p=np.asarray(row)))]

    def react(self, experience: Mapping[str, Any]) -> str:
        """The recognised emotion after this handover (the true one: :meth:`felt`)."""
        self.last_emotion = self.recognise(self.feel(experience))
        return self.last_emotion

    def felt(self) -> str | None:
        return self.last_felt

    def assume(self, emotion: str) -> None:
        """Put the person in ``emotion`` now, as if the last handover had left them there (the
        experiments' test phase re-injects every emotion state this way).

        An emotion the profile feels from discomforts (``emotions:``) leaves those discomforts at
        the least level felt as a negative emotion, theta_n, shared evenly between them; one it
        cannot attribute to a handover — happiness, neutral, or an emotion none of their
        discomforts is felt as — leaves none."""
        if emotion not in EMOTIONS:
            raise ValueError(f"unknown emotion {emotion!r}; expected one of {', '.join(EMOTIONS)}")
        causes = [k for k in DISCOMFORTS if self.profile.emotions.get(k) == emotion]
        level = self.profile.negative_above / len(causes) if causes else 0.0
        self.carried = {k: (level if k in causes else 0.0) for k in DISCOMFORTS}
        self.last_felt = self.last_emotion = emotion

    def describe(self) -> dict[str, Any]:
        return {"participant": self.name, "model": "erao"}
