"""The task's knowledge (the eIRL paper's Sect. 3): the ``knowledge:`` section of a tree file.

::

    knowledge:
      relations:                          # <Agent, Property, Target>, in the optimal order
        - [person, pick_place, base]
        - [robot, pick_place, heater]
      places: {base: place_box, heater: place_heater}

A robot relation's property is a node type or subtree of the file that takes ``part`` and
``place``: the ``recover`` node runs it for another target as a handling action. While a tree
runs, its nodes find the knowledge in their context: ``context.get(KNOWLEDGE)``.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from hrc.errors import Location, did_you_mean
from hrc.source import YMap, YSeq

from ..context_key import ContextKey
from ..node import Context
from ..registry import Registry
from ..section import Reporter, RunSetup, Section, Session
from ..spec import TreeSpec

AGENTS = ("robot", "person")


@dataclass(frozen=True)
class Relation:
    """One ``<Agent, Property, Target>`` triple of the task's knowledge (the eIRL paper's Sect. 3):
    ``agent`` (robot or person) can and should do ``property`` (a node type or subtree of the
    file, e.g. ``pick_place``) on ``target`` (a part)."""

    agent: str
    property: str
    target: str
    loc: Location


@dataclass
class Knowledge:
    """The task's knowledge: its relations, in the order of the known optimal sequence, and where
    each target goes (``places``), so that a step's expected state can be observed."""

    relations: list[Relation] = field(default_factory=list)
    places: dict[str, str] = field(default_factory=dict)
    loc: Location | None = None
    place_locs: dict[str, Location] = field(default_factory=dict)  # where each target's place is

    def relation(self, target: str) -> Relation | None:
        """The step whose target is ``target``."""
        return next((r for r in self.relations if r.target == target), None)


#: The tree's knowledge, shared with the nodes of every episode.
KNOWLEDGE: ContextKey[Knowledge] = ContextKey("knowledge")

_EXAMPLE = "e.g. {relations: [[robot, pick_place, heater]], places: {heater: place_heater}}"


class _Share(Session):
    def __init__(self, knowledge: Knowledge):
        self.knowledge = knowledge

    def start_episode(self, context: Context, seed: int) -> None:
        context.put(KNOWLEDGE, self.knowledge)


class KnowledgeSection(Section[Knowledge]):
    """``knowledge: {relations: [[agent, property, target], ...], places: {target: place}}``."""

    key = "knowledge"
    doc = "the task's <Agent, Property, Target> relations, in the optimal order, and places"

    def read(self, value: object, loc: Location, tree: TreeSpec, report: Reporter) -> Knowledge | None:
        if not isinstance(value, YMap):
            report.error(loc, "'knowledge' must be a mapping with 'relations' and 'places'", _EXAMPLE)
            return None
        for key in value:
            if key not in ("relations", "places"):
                report.error(
                    value.key_locs[key], f"unknown key '{key}' in 'knowledge'", "expected relations, places"
                )
        knowledge = Knowledge(loc=loc)
        relations = value.get("relations")
        if not isinstance(relations, YSeq) or not relations:
            report.error(
                value.where("relations"),
                "'knowledge.relations' must be a list of [agent, property, target]",
                _EXAMPLE,
            )
            relations = YSeq()
        for i, item in enumerate(relations):
            where = relations.where(i)
            if not (
                isinstance(item, list) and len(item) == 3 and all(isinstance(x, str) and x for x in item)
            ):
                report.error(
                    where,
                    f"a relation is [agent, property, target], got {item!r}",
                    "e.g. [robot, pick_place, heater]",
                )
                continue
            agent, prop, target = item
            if agent not in AGENTS:
                report.error(
                    where,
                    f"unknown agent {agent!r}",
                    did_you_mean(agent, AGENTS) or "agents are robot and person",
                )
                continue
            if knowledge.relation(target) is not None:
                report.error(where, f"target {target!r} has a relation already", "one step per target")
                continue
            knowledge.relations.append(Relation(agent, prop, target, where))
        places = value.get("places")
        if places is None:  # every target is then reported without a place, below
            places = YMap()
        elif not isinstance(places, YMap):
            report.error(
                value.where("places"), "'knowledge.places' must map each target to its place", _EXAMPLE
            )
            places = YMap()
        for target, place in places.items():
            if not isinstance(place, str) or knowledge.relation(str(target)) is None:
                hint = did_you_mean(str(target), [r.target for r in knowledge.relations])
                report.error(
                    places.where(target), f"place of {target!r}: {place!r} is not the place of a target", hint
                )
                continue
            knowledge.places[str(target)] = place
            knowledge.place_locs[str(target)] = places.where(target)
        for relation in knowledge.relations:
            if relation.target not in knowledge.places:
                report.error(
                    relation.loc,
                    f"no place for target {relation.target!r}",
                    "add it under 'knowledge.places'",
                )
        return knowledge

    def scene_names(self, value: Knowledge) -> Iterator[tuple[str, str, Location]]:
        """Every target is a part of the scene, and its place a place."""
        for relation in value.relations:
            yield "part", relation.target, relation.loc
        for target, place in value.places.items():
            where = value.place_locs.get(target, value.loc)
            if where is not None:
                yield "place", place, where

    def check(self, value: Knowledge, tree: TreeSpec, registry: Registry, report: Reporter) -> None:
        """Each robot relation's property is a node type or subtree that takes ``part`` and ``place``
        (the recover node runs it for another target as a handling action)."""
        for relation in value.relations:
            if relation.agent != "robot":
                continue
            prop = relation.property
            subtree = tree.subtrees.get(prop)
            node_type = registry.get(prop)
            if subtree is not None:
                ports = set(subtree.ports)
            elif node_type is not None:
                ports = {p.name for p in node_type.ports}
            else:
                candidates = [*tree.subtrees, *registry.names()]
                hint = did_you_mean(prop, candidates) or "define a subtree with ports 'part' and 'place'"
                report.error(relation.loc, f"property '{prop}' is neither a subtree nor a node type", hint)
                continue
            missing = [p for p in ("part", "place") if p not in ports]
            if missing:
                report.error(
                    relation.loc,
                    f"property '{prop}' has no port {' or '.join(repr(m) for m in missing)}",
                    "the robot does a relation by running it with part: TARGET, place: its place",
                )

    def schema(self) -> dict[str, Any]:
        return {
            "description": self.doc,
            "type": "object",
            "properties": {
                "relations": {
                    "type": "array",
                    "items": {
                        "type": "array",
                        "items": [  # draft-07 tuple form: agent, property, target
                            {"enum": list(AGENTS)},
                            {"type": "string", "minLength": 1},
                            {"type": "string", "minLength": 1},
                        ],
                        "minItems": 3,
                        "maxItems": 3,
                    },
                },
                "places": {"type": "object", "additionalProperties": {"type": "string"}},
            },
            "additionalProperties": False,
        }

    def open(self, value: Knowledge | None, setup: RunSetup) -> Session | None:
        return _Share(value) if value is not None else None


def knowledge_of(tree: TreeSpec) -> Knowledge:
    """The tree's knowledge (empty when it has no ``knowledge:`` section)."""
    return KnowledgeSection.of(tree) or Knowledge()
