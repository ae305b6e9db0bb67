"""Perceiving the person as MRLC does (papers/004, Sec. 3.3-3.4): speech keywords, gesture
classifiers, and the sentiment of spoken feedback.

::

    blackboard:
      keywords: {"stop": 1, "take a block": 2, "put the block on": 3, "hand me the block": 4,
                 "take the block": 5, "put the block aside": 6, "there is your block": 7}  # Table 1
    ...
    - perceive:
        situation: {robot_holding: "{holding}", person_holding: "{in_hand}"}
        keywords: "{keywords}"
        speech: speech            # the keyword class of what they said (0: no keyword)
        body: body                # the body gesture as the classifier read it
        hand: hand                # the hand gesture as the classifier read it
    - choose: {policy: intent, observe: {speech: speech, body: body, hand: hand}, decision: done, ...}
    - spoken_feedback: {done: "{done}", reward: r}       # Eq. 2 from what they say
    - reward: {value: "{r}"}

The person's true intention never reaches the blackboard: ``perceive`` writes what the robot
perceives, and the truth goes to the event log and the episode's record (``intentions``), where
the experiments judge against it.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from functools import cache
from typing import Any, Protocol, runtime_checkable

from py_trees.common import Status
from vaderSentiment.vaderSentiment import SentimentIntensityAnalyzer  # type: ignore[import-untyped]

from hrc.policies.ddqn import NEUTRAL_READINGS, feedback_reward

from ..node import Node, PortError
from ..ports import REQUIRED, Input, Key, KeyMap, Output, Port
from .assignment import ASSIGNMENT
from .participant import PARTICIPANT

_WORDS = re.compile(r"[a-z0-9']+")


def normalise(text: str) -> str:
    """Lower case, words only, single spaces: what the keyword table is matched against.

    >>> normalise("  Hand me THE block, please!")
    'hand me the block please'
    """
    return " ".join(_WORDS.findall(text.lower()))


def keyword_class(utterance: str | None, keywords: Mapping[str, int]) -> int:
    """The category number of the keyword an utterance contains (Table 1), 0 for none.

    A keyword matches as whole words; when several do, the longest wins (``put the block aside``
    over a shorter one it contains), then the one said first.

    >>> table = {"stop": 1, "take a block": 2, "put the block on": 3, "put the block aside": 6}
    >>> keyword_class("Please put the block aside", table), keyword_class("hello", table)
    (6, 0)
    """
    if not utterance:
        return 0
    text = f" {normalise(utterance)} "
    best: tuple[int, int, int] | None = None  # (-length, position, class)
    for phrase, number in keywords.items():
        key = normalise(phrase)
        at = text.find(f" {key} ") if key else -1
        if at >= 0:
            candidate = (-len(key), at, int(number))
            best = candidate if best is None or candidate < best else best
    return 0 if best is None else best[2]


def own_motions(assignment: Any, intention: str) -> list[str]:
    """The motions a person who means ``intention`` does themselves first: the leading motions of
    its Motion whose names start with ``user `` (none without an assignment, or for an intention
    it does not list).

    >>> from hrc.orchestrator.hri.assignment import Assignment
    >>> a = Assignment({"take": ("get",)}, {"get": ("user picks up a block", "robot grabs it")})
    >>> own_motions(a, "take"), own_motions(a, "stop"), own_motions(None, "take")
    (['user picks up a block'], [], [])
    """
    if assignment is None or intention not in assignment.intentions:
        return []
    out = []
    for motion in assignment.motion(intention):
        if not motion.startswith("user "):
            break
        out.append(motion)
    return out


@cache
def _analyser() -> Any:
    return SentimentIntensityAnalyzer()  # reads its lexicon: once, when feedback is first scored


def sentiment(sentence: str) -> float:
    """The sentiment of a sentence in [0, 1] (0.5 neutral): VADER's compound score in [-1, 1]
    mapped linearly, as snownlp's in the paper is a probability of positive in [0, 1].

    >>> sentiment("good job") > 0.5, sentiment("that is wrong") < 0.5, sentiment("the tower")
    (True, True, 0.5)
    """
    compound = float(_analyser().polarity_scores(sentence)["compound"])
    return (compound + 1.0) / 2.0


@runtime_checkable
class ExpressiveParticipant(Protocol):
    """A participant who means intentions, expresses them, and gives spoken feedback."""

    def intend(self, situation: Mapping[str, Any]) -> str: ...

    def express(self, intention: str) -> dict[str, Any]: ...

    def recognised(self, modality: str, true_class: int) -> int: ...

    def feedback(self, meant: str, done: str) -> str | None: ...


def _person(node: Node) -> ExpressiveParticipant:
    person = node.context.get(PARTICIPANT)
    if person is None:
        raise PortError(f"{node.path}: '{node.type_name}' needs a participant (hrc run --participant NAME)")
    if not isinstance(person, ExpressiveParticipant):
        raise PortError(
            f"{node.path}: participant '{getattr(person, 'name', '?')}' does not express intentions; "
            f"'{node.type_name}' needs a participant of model mrlc"
        )
    return person


#: The intention the person means now, kept between ``perceive`` and ``spoken_feedback`` (never on
#: the blackboard).
_MEANT = "mrlc_meant"


class Perceive(Node):
    """The person means an intention and expresses it; write what the robot perceives of it."""

    type_name = "perceive"
    ports = (
        Input("situation", KeyMap, {}, "what the person sees of the task: names mapped to blackboard keys"),
        Input("keywords", dict, doc="the keyword table: phrase -> category number (Table 1)"),
        Port("speech", Key, REQUIRED, "the key that receives the keyword class (0: none)", "out"),
        Port("body", Key, REQUIRED, "the key that receives the body gesture read (0: none)", "out"),
        Port("hand", Key, REQUIRED, "the key that receives the hand gesture read (0: none)", "out"),
        Output("utterance", "the key that receives what they said (text)"),
        Output(
            "user_motions",
            "the key that receives the motions the person does themselves before the robot acts: "
            "those of their intention's Motion (the tree's 'assignment:') that start with 'user ', "
            "up to its first robot motion",
        ),
    )

    def update(self) -> Status:
        person = _person(self)
        data = self.context.blackboard.data
        situation = {name: data.get(key) for name, key in self.input("situation").items()}
        keywords = self.input("keywords")
        for phrase, number in keywords.items():
            if (
                not isinstance(phrase, str)
                or isinstance(number, bool)
                or not isinstance(number, int)
                or number < 1
            ):
                raise PortError(
                    f"{self.path}: keywords must map phrases to category numbers >= 1, "
                    f"got {phrase!r}: {number!r}"
                )
        meant = person.intend(situation)
        shown = person.express(meant)
        speech = keyword_class(shown["utterance"], keywords)
        body = person.recognised("body", shown["body"])
        hand = person.recognised("hand", shown["hand"])
        self.output("speech", speech)
        self.output("body", body)
        self.output("hand", hand)
        self.output("utterance", shown["utterance"])
        self.output("user_motions", own_motions(self.context.get(ASSIGNMENT), meant))
        self.context.record[_MEANT] = meant
        entry = {
            "meant": meant,
            "utterance": shown["utterance"],
            "speech": speech,
            "body_shown": shown["body"],
            "body": body,
            "hand_shown": shown["hand"],
            "hand": hand,
        }
        self.context.record.setdefault("intentions", []).append(entry)
        self.context.emit({"event": "participant", "action": "express", **entry})
        self.feedback_message = f"says {shown['utterance']!r}: speech {speech}, body {body}, hand {hand}"
        return Status.SUCCESS


class SpokenFeedback(Node):
    """The person says what they think of what the robot did (or stays silent); Eq. 2's reward."""

    type_name = "spoken_feedback"
    ports = (
        Input("done", str, doc="the intention the robot acted on (the choose node's decision)"),
        Input("magnitude", float, 10.0, "Eq. 2's reward for approval (and its negative for disapproval)"),
        Input(
            "neutral",
            str,
            "positive",
            "Eq. 2's reading of a sentence of sentiment exactly 0.5: 'positive' (Fig. 7 reads 'That is "
            "it' as positive) or 'negative'",
            choices=NEUTRAL_READINGS,
        ),
        Output("reward", "the key that receives Eq. 2's reward"),
        Output("sentence", "the key that receives what they said (null: silence)"),
        Output("sentiment", "the key that receives the sentence's sentiment in [0, 1] (null: silence)"),
    )

    def update(self) -> Status:
        person = _person(self)
        meant = self.context.record.get(_MEANT)
        if meant is None:
            raise PortError(f"{self.path}: no intention perceived yet; a 'perceive' node must run first")
        done = self.input("done")
        sentence = person.feedback(meant, done)
        score = None if sentence is None else sentiment(sentence)
        reward = feedback_reward(score, self.input("magnitude"), self.input("neutral"))  # Eq. 2
        self.output("reward", reward)
        self.output("sentence", sentence)
        self.output("sentiment", score)
        entry = {
            "meant": meant,
            "done": done,
            "right": meant == done,
            "sentence": sentence,
            "sentiment": score,
            "reward": reward,
        }
        self.context.record.setdefault("feedback", []).append(entry)
        self.context.emit({"event": "participant", "action": "feedback", **entry})
        said = "nothing" if sentence is None else repr(sentence)
        self.feedback_message = f"says {said}: reward {reward:g}"
        return Status.SUCCESS
