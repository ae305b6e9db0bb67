"""The parsed form of a tree file: what the YAML says, with where it says it.

A :class:`TreeSpec` is produced by :func:`hrc.orchestrator.treefile.load_tree` (which also
validates it) and consumed by the builder, the exporters and the runner. Specs are plain data:
building a tree for an episode never changes them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hrc.errors import Location

from .ports import REQUIRED

SUPPORTED_VERSIONS = (1,)


@dataclass
class NodeSpec:
    """One node of a tree file: its type (the YAML key), optional name, parameters, children."""

    type: str
    loc: Location
    name: str | None = None
    name_loc: Location | None = None  # where the file gives ``name:`` (None: it gives none)
    params: dict[str, Any] = field(default_factory=dict)
    param_locs: dict[str, Location] = field(default_factory=dict)
    param_key_locs: dict[str, Location] = field(default_factory=dict)
    children: list[NodeSpec] = field(default_factory=list)
    children_form: str | None = None  # "children", "child", "list" or None (none given)
    shorthand: tuple[Any, Location] | None = None  # `wait: 0.5` — a bare value for the one port
    broken_children: bool = False  # a child could not be read (already reported)

    @property
    def label(self) -> str:
        """The name shown in paths and logs: the explicit name, else the type."""
        return self.name or self.type

    def walk(self):  # -> Iterator[NodeSpec]
        """This node and all its descendants, depth first."""
        yield self
        for child in self.children:
            yield from child.walk()


@dataclass
class SubtreePort:
    """A declared port of a subtree definition."""

    name: str
    loc: Location
    direction: str = "in"
    default: Any = REQUIRED
    type: Any = object
    doc: str = ""

    @property
    def required(self) -> bool:
        return self.direction == "in" and self.default is REQUIRED


@dataclass
class SubtreeDef:
    """A subtree defined once under ``subtrees:`` and instantiated by name."""

    name: str
    loc: Location
    root: NodeSpec | None
    ports: dict[str, SubtreePort] = field(default_factory=dict)
    doc: str = ""


@dataclass
class TreeSpec:
    """A whole tree file, with the subtrees of the files it includes."""

    file: str
    name: str
    version: int
    root: NodeSpec | None
    description: str = ""
    scene: str | None = None
    scene_loc: Location | None = None  # where the file says 'scene:'
    blackboard: dict[str, Any] = field(default_factory=dict)
    blackboard_locs: dict[str, Location] = field(default_factory=dict)
    blackboard_value_locs: dict[str, Location] = field(default_factory=dict)
    subtrees: dict[str, SubtreeDef] = field(default_factory=dict)
    #: The values of the registered sections (``carry``, ``policies``, ...) by key; read one
    #: with its section's ``of(tree)`` (:class:`hrc.orchestrator.section.Section`).
    sections: dict[str, object] = field(default_factory=dict)
    #: Each section as the file wrote it (plain YAML data), for exporters that carry it along.
    section_sources: dict[str, Any] = field(default_factory=dict)
    includes: list[str] = field(default_factory=list)  # every file included, directly or not
    extra_keys: tuple[str, ...] = ()  # keys the caller promised to provide (`--set`, the API)

    @property
    def path(self) -> Path:
        return Path(self.file)
