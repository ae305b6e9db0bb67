"""Tree-file sections: top-level keys of a tree file owned by the module that registers them.

The core reads its own keys (:data:`CORE_SECTIONS`: ``version``, ``name``, ``root``, ...). Every
other top-level key is a :class:`Section`, registered in the
:class:`~hrc.orchestrator.registry.Registry` as node types are: the core's own (``carry``) in
``registry.BUILTINS``, a package's through the entry-point group ``hrc_orchestrator.sections``::

    [project.entry-points."hrc_orchestrator.sections"]
    goals = "my_package.goals:GoalsSection"

A section says, in one class, how its value is read from the located YAML (:meth:`Section.read`),
how it is checked against the registry and the rest of the tree (:meth:`Section.check`), its
JSON-schema fragment for ``hrc schema`` (:meth:`Section.schema`), and what it does while a tree
runs (:meth:`Section.open`, which returns a :class:`Session` whose hooks the runner calls)::

    class GoalsSection(Section[list[str]]):
        key = "goals"
        doc = "what the episode should achieve"

        def read(self, value, loc, tree, report):
            if not isinstance(value, list):
                report.error(loc, "'goals' must be a list of text")
                return None
            return [str(v) for v in value]

    goals = GoalsSection.of(tree)            # the parsed value of a loaded tree, or None

docs/extending.md walks through a complete one.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, ClassVar, Generic, Protocol, TypeVar, cast

from hrc.errors import Location

from .context_key import ContextKey
from .spec import TreeSpec

if TYPE_CHECKING:
    from .node import Context
    from .registry import Registry
    from .world import World

T = TypeVar("T")
V = TypeVar("V")

#: The keys the core reads itself, in the order a file lists them; registered sections come
#: between the first five and the last three (see :func:`top_level_keys`).
CORE_SECTIONS = ("version", "name", "description", "scene", "blackboard", "include", "subtrees", "root")
_BEFORE_SECTIONS = 5


def top_level_keys(section_keys: list[str]) -> tuple[str, ...]:
    """Every top-level key a tree file may have, the registered sections' among the core's."""
    head, tail = CORE_SECTIONS[:_BEFORE_SECTIONS], CORE_SECTIONS[_BEFORE_SECTIONS:]
    return (*head, *section_keys, *tail)


class Reporter(Protocol):
    """Where a section's reader and checks report problems (each becomes ``FILE:LINE:COL: error``)."""

    def error(self, loc: Location, message: str, hint: str | None = None) -> None: ...


@dataclass(frozen=True)
class RunSetup:
    """What a section's run-time part is opened with, when a runner is made for a tree."""

    tree: TreeSpec
    world: World
    profile_dir: Path | None = None  # a folder where learned state is kept across runs
    provided: Mapping[ContextKey[Any], object] = dataclasses.field(default_factory=dict)

    def given(self, key: ContextKey[V]) -> V | None:
        """What the caller provided under ``key`` (``Runner(provide={KEY: value})``), or None."""
        return cast("V | None", self.provided.get(key))


class Session:
    """A section's part of one runner: the hooks the runner calls, in this order.

    ``start_run`` at the start of every ``Runner.run``; ``start_episode`` once the episode's
    context exists and before its tree is built; ``end_episode`` after the episode's tree has
    finished or been halted, before its result is made (the context's ``record`` is its entry in
    the report); ``end_run`` after the world is closed. Every hook is optional.
    """

    def start_run(self, seed: int) -> None:
        """A run seeded with ``seed`` begins (episodes follow)."""

    def start_episode(self, context: Context, seed: int) -> None:
        """An episode seeded with ``seed`` begins: share values with its nodes (``context.put``)."""

    def end_episode(self, context: Context) -> None:
        """The episode has ended: record what happened (``context.record``), keep what carries on."""

    def end_run(self) -> dict[str, Any]:
        """The run has ended; returns entries for the report's description of the ``world``."""
        return {}


class Section(Generic[T]):
    """A top-level key of tree files whose value, once read, is a ``T`` (see the module docstring).

    Subclasses set ``key`` and ``doc`` and implement :meth:`read`; the other methods have
    defaults (no check, a schema of the doc alone, nothing at run time). A section of an included
    file is read (and its problems reported) but only the including file's value counts. A key
    given no value (``goals:`` alone) is as if absent.
    """

    key: ClassVar[str] = ""
    doc: ClassVar[str] = ""

    def read(self, value: object, loc: Location, tree: TreeSpec, report: Reporter) -> T | None:
        """The section's value from the located YAML ``value`` (a ``YMap``, ``YSeq`` or scalar of
        :mod:`hrc.source`, whose ``where(key)`` gives locations) found at ``loc``.

        ``tree`` is the file read so far: its name, scene and blackboard (sections are read after
        the blackboard and before includes, subtrees and root). Report each problem and return
        what could be read, or None to drop the section.
        """
        raise NotImplementedError(f"section '{self.key}' does not implement read()")

    def check(self, value: T, tree: TreeSpec, registry: Registry, report: Reporter) -> None:
        """Check the value against the whole tree (its subtrees and root are read) and the node
        types of ``registry``; runs when the tree is validated."""

    def scene_names(self, value: T) -> Iterable[tuple[str, str, Location]]:
        """The scene names the value uses, as ``(kind, name, where)`` (kind: part, place, frame or
        camera); they are checked against the tree's scene as a port's literals are
        (:mod:`hrc.orchestrator.scene_check`)."""
        return ()

    def schema(self) -> dict[str, Any]:
        """The JSON-schema fragment of the section's value, for ``hrc schema`` (draft-07)."""
        return {"description": self.doc}

    def open(self, value: T | None, setup: RunSetup) -> Session | None:
        """The section's part of a runner of ``setup.tree`` (``value`` is None when the tree does
        not have the section), or None when it has nothing to do at run time. Raise an
        :class:`~hrc.errors.InputError` here for a problem found before anything runs."""
        return None

    @classmethod
    def of(cls, tree: TreeSpec) -> T | None:
        """The section's value in ``tree``, or None when the tree does not have it."""
        return cast("T | None", tree.sections.get(cls.key))

    @classmethod
    def replaced(cls, tree: TreeSpec, value: T) -> TreeSpec:
        """A copy of ``tree`` whose section has ``value`` (e.g. an experiment's other policy)."""
        return dataclasses.replace(tree, sections={**tree.sections, cls.key: value})
