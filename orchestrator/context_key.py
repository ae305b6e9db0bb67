"""Typed names for what a tree-file section shares with the nodes of an episode.

A section's run-time part puts a value into the episode's :class:`~hrc.orchestrator.node.Context`
under a key, and the node types that need it get it back with its type::

    PARTICIPANT: ContextKey[Participant] = ContextKey("participant")

    context.put(PARTICIPANT, person)         # the participant section, as an episode starts
    person = context.get(PARTICIPANT)        # a node: Participant | None

The core defines no keys: the modules that own a section define theirs.
"""

from __future__ import annotations

from typing import Generic, TypeVar

T = TypeVar("T")


class ContextKey(Generic[T]):
    """The name of a value of type ``T`` in an episode's context (compared by identity)."""

    __slots__ = ("name",)

    def __init__(self, name: str):
        self.name = name

    def __repr__(self) -> str:
        return f"ContextKey({self.name!r})"
