"""Nodes that reach the participant: they ask for a part, and they react to what the robot did.

::

    - request_part: {parts: "{remaining}", part: requested}      # who asks for what next
    - react: {experience: "{experience}", emotion: emotion}        # how the handover felt

The run's participant is a simulated model from a profile (``--participant cautious``) or a real
person at the terminal (``--participant interactive``); see :mod:`hrc.orchestrator.hri.participant`.
"""

from __future__ import annotations

from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Node, PortError
from ..ports import REQUIRED, Input, Key, Output, Port
from ..tree_node import TreeNode
from .participant import PARTICIPANT, Participant


def participant_of(node: TreeNode) -> Participant:
    person = node.context.get(PARTICIPANT)
    if person is None:
        raise PortError(f"{node.path}: '{node.type_name}' needs a participant (hrc run --participant NAME)")
    return person


class RequestPart(Node):
    """The participant asks for the next part, among ``parts``; fails (``no_request``) when they want none."""

    type_name = "request_part"
    ports = (
        Input("parts", list, doc="the parts they may ask for (a list or a {key})", names="part"),
        Input("done", list, [], "parts already handed over, which they do not ask for again", names="part"),
        Port("part", Key, REQUIRED, "the key that receives the requested part", "out"),
        Output("other", "the key that receives another part still to hand over (the requested one if none)"),
    )

    def update(self) -> Status:
        done = set(self.input("done") or [])
        remaining = [p for p in self.input("parts") if p not in done]
        part = participant_of(self).request(remaining)
        if part is None:
            return self.fail(FailureReason.NO_REQUEST, "the participant asks for nothing more")
        self.output("part", part)
        # a wrong part to fetch must be one still on the table; with none left, it is the right one
        others = [p for p in remaining if p != part]
        self.output("other", others[0] if others else part)
        self.context.emit({"event": "participant", "action": "request", "part": part})
        self.feedback_message = f"asks for {part}"
        return Status.SUCCESS


class React(Node):
    """The participant reacts to what the robot did (a handover's measured ``experience``) with an
    emotion: ``emotion`` receives the one the robot perceives (recognised); the event log and the
    episode's record keep it (``emotions``) and, when the participant knows it, the one truly felt
    (``felt``)."""

    type_name = "react"
    ports = (
        Input("experience", dict, doc="what the robot did, as measured (a handover's experience output)"),
        Output("emotion", "the key that receives the emotion"),
    )

    def update(self) -> Status:
        experience = self.input("experience")
        person = participant_of(self)
        emotion = person.react(experience)
        felt = person.felt()
        felt = emotion if felt is None else felt
        self.output("emotion", emotion)
        self.context.emit(
            {
                "event": "participant",
                "action": "react",
                "emotion": emotion,
                "felt": felt,
                "experience": experience,
            }
        )
        self.context.record.setdefault("emotions", []).append(emotion)
        self.context.record.setdefault("felt", []).append(felt)
        self.feedback_message = f"feels {felt}" + ("" if felt == emotion else f", seen as {emotion}")
        return Status.SUCCESS
