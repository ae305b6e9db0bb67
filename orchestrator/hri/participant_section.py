"""The ``participant:`` section: the run's participant, unless the caller gives one.

::

    participant: cautious          # a shipped profile, a profile file, or 'interactive'
    participant: people/alice.yaml # a file: found beside the tree file that names it

``hrc run --participant NAME`` (``Runner(provide={PARTICIPANT: person})`` from Python) replaces it.
Before anything runs, the participant is checked against what the tree's nodes ask of it, and
the world is told of it (how fast the simulated hand moves). Every episode resets it with the
episode's seed and gives it to the nodes (``context.get(PARTICIPANT)``); the report's ``world``
says who it was.
"""

from __future__ import annotations

from typing import Any

from hrc.errors import Location, shown
from hrc.files import beside

from ..node import Context
from ..runner import tree_node_types
from ..section import Reporter, RunSetup, Section, Session
from ..spec import TreeSpec
from .participant import (
    PARTICIPANT,
    Participant,
    PersonAcceptWorld,
    PersonBodyWorld,
    check_participant,
    open_participant,
    shipped_profiles,
)


def _names_a_file(value: str) -> bool:
    """``participant:`` names a profile file (not a shipped profile) when it has a YAML suffix or a
    folder in it."""
    return value.endswith((".yaml", ".yml")) or "/" in value or "\\" in value


class ParticipantRun(Session):
    """The participant of one runner."""

    def __init__(self, participant: Participant):
        self.participant = participant

    def start_episode(self, context: Context, seed: int) -> None:
        context.put(PARTICIPANT, self.participant)
        self.participant.reset(seed)

    def end_run(self) -> dict[str, Any]:
        return self.participant.describe()


class ParticipantSection(Section[str]):
    """``participant: NAME_OR_FILE``: the participant the tree runs with by default."""

    key = "participant"
    doc = "the participant model of the scene"

    def read(self, value: object, loc: Location, tree: TreeSpec, report: Reporter) -> str | None:
        if not isinstance(value, str):
            report.error(loc, f"'participant' must be text, got {value!r}")
            return None
        if value in ("interactive", *shipped_profiles()) and not _names_a_file(value):
            return value
        if not _names_a_file(value):
            report.error(
                loc,
                f"unknown participant {shown(repr(value))}",
                f"a shipped profile ({', '.join(shipped_profiles())}), 'interactive', or a profile "
                "file (.yaml) beside the tree, e.g. participant: people/alice.yaml",
            )
            return None
        path = beside(loc.file, value)
        if not path.is_file():
            report.error(
                loc,
                f"participant profile {shown(repr(value))} not found: tried {shown(str(path), 400)}",
                "a profile file is found beside the tree file that names it",
            )
            return None
        return str(path)

    def schema(self) -> dict[str, Any]:
        return {"description": self.doc, "type": ["string", "null"]}

    def open(self, value: str | None, setup: RunSetup) -> Session | None:
        participant = setup.given(PARTICIPANT)
        if participant is None and value:  # the tree's own participant profile
            participant = open_participant(value)
        if participant is None:
            return None
        check_participant(participant, tree_node_types(setup.tree))  # one that cannot answer: say so now
        body = participant.body()
        if body and isinstance(setup.world, PersonBodyWorld):
            setup.world.set_person_body(body)  # e.g. how fast the simulated hand moves
        if isinstance(setup.world, PersonAcceptWorld):  # what they take at a handover
            setup.world.set_person_accepts(participant.hand_accepts())
        return ParticipantRun(participant)
