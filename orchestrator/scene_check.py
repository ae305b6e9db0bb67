"""Checking a tree's scene names against its scene, before anything runs.

A port that takes a scene name declares its kind (``Input("part", str, names="part")``; see
:class:`~hrc.orchestrator.ports.Port`). Every literal value of such a port is checked against the
names of the tree's ``scene:`` (:mod:`hrc.orchestrator.scene_names`), and so is the scene's name
itself::

    trees/t.yaml:5:18: error: no part 'rnig' in scene 'box_assembly'
      hint: did you mean 'ring'?

The registered sections name theirs too (``Section.scene_names``: the ``knowledge:`` section's
targets are parts and their places places).

A ``{key}`` value cannot be known before the tree runs, but the literals that reach such a port
through the blackboard are checked at the line where they are written. This is a data flow over
the keys of each scope (the main tree, and each subtree definition, whose keys are its own): a
key *holds* names of a kind when a scene-name port reads it, and then so does every key whose
value flows into it, to a fixpoint:

- a port with ``names_as="q"`` holds what the key that port ``q`` names holds: ``set``'s and
  ``append``'s ``value`` (written to ``key``), ``for_each``'s ``items`` (to ``as``), ``loop``'s
  ``queue`` (to ``value``), ``pop``'s ``key`` (to ``value``), ``remove``'s and ``contains``'s
  ``value`` (compared with ``key``'s items). Its ``{L}`` makes key ``L`` hold the same; its
  literal is checked (of a list, each item at its own place; of a mapping, each key);
- a port with ``child_names`` receives the name of one of the node's children (``choose``'s
  ``decision``): each child's name is checked, at its ``name:``;
- a subtree port: an in-port that holds names inside makes the instance's ``{L}`` hold them
  (and its literal, and the port's default, are checked); an out-port remapped to a parent key
  that holds names makes the port hold them inside the subtree;
- a key of the main tree that holds names has its starting value under ``blackboard:`` checked.

A key that holds names of several kinds (a ``{target}`` read as a frame and as a place) takes a
name of any of them. Shapes are not tracked: a list's items, and nested lists', are each checked.
Values given at run time (``--set``, ``run(blackboard=...)``) and values computed by nodes are
checked by the nodes that use them, when they run.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from hrc.errors import Location, did_you_mean, shown
from hrc.source import YMap, YSeq

from .ports import Port, parse_key, parse_ref
from .registry import Registry
from .scene_names import SceneLookup
from .section import Reporter
from .spec import NodeSpec, SubtreeDef, TreeSpec

_PLURAL = {"part": "parts", "place": "places", "frame": "frames", "camera": "cameras"}

#: A key of a scope: (None for the main tree or a subtree's name, the key as written there).
_Slot = tuple[str | None, str]


@dataclass(frozen=True)
class _Use:
    """The kinds of scene name a value must be one of (ports' ``names``), and the keywords that
    are no scene names but are taken too (ports' ``keywords``)."""

    kinds: tuple[str, ...]
    keywords: tuple[str, ...] = ()

    @staticmethod
    def of(port: Port) -> _Use | None:
        return _Use((port.names,), port.keywords) if port.names is not None else None

    def __or__(self, other: _Use) -> _Use:
        return _Use(_union(self.kinds, other.kinds), _union(self.keywords, other.keywords))


def _union(a: tuple[str, ...], b: tuple[str, ...]) -> tuple[str, ...]:
    return a + tuple(x for x in b if x not in a)


#: What a value must be: a kind (a scene-name port's) or whatever a key holds.
_Target = _Use | _Slot


class SceneCheck:
    """One pass over a tree (main root and subtrees) checking scene names; see the module docstring."""

    def __init__(self, tree: TreeSpec, registry: Registry, lookup: SceneLookup, report: Reporter):
        self.tree, self.registry, self.lookup, self.report = tree, registry, lookup, report
        self.scene = tree.scene or ""
        #: what each key holds, once known
        self.holds: dict[_Slot, _Use] = {}
        #: (target, source): the key ``source`` holds whatever ``target`` is or holds
        self.flows: list[tuple[_Target, _Slot]] = []
        #: (target, literal, where it is written): checked once the flows are known
        self.literals: list[tuple[_Target, Any, Location]] = []

    def run(self) -> None:
        if not self.check_scene():
            return
        for subtree in self.tree.subtrees.values():
            self.subtree_defaults(subtree)
            if subtree.root is not None:
                self.collect(subtree.name, subtree.root)
        if self.tree.root is not None:
            self.collect(None, self.tree.root)
            for key, value in self.tree.blackboard.items():
                loc = self.tree.blackboard_value_locs.get(key) or self.tree.blackboard_locs[key]
                self.literals.append(((None, key), value, loc))
        self.propagate()
        errors: dict[tuple[Location, str], tuple[Location, str, str | None]] = {}
        for target, value, loc in self.literals:
            use = self.resolve(target)
            if use is not None:
                for name, where in _names(value, loc):
                    error = self.name_error(name, use)
                    if error is not None:
                        errors.setdefault((where, name), (where, *error))
        for section in self.registry.sections():
            if section.key in self.tree.sections:
                for kind, name, loc in section.scene_names(self.tree.sections[section.key]):
                    error = self.name_error(name, _Use((kind,)))
                    if error is not None:
                        errors.setdefault((loc, name), (loc, *error))
        for loc, message, hint in sorted(errors.values(), key=lambda e: (e[0].file, e[0].line, e[0].col)):
            self.report.error(loc, message, hint)

    def check_scene(self) -> bool:
        """Report a scene that cannot be described; True when its names are known."""
        lookup, scene = self.lookup, self.scene
        if lookup.names is not None:
            return True
        loc = self.tree.scene_loc or Location(self.tree.file, 1, 1)
        shipped = ", ".join(lookup.shipped) or "none"
        path_like = scene.endswith(".xml") or "/" in scene
        if not path_like and scene not in lookup.shipped:
            hint = did_you_mean(scene, lookup.shipped)
            self.report.error(
                loc,
                f"unknown scene '{shown(scene)}' (shipped scenes: {shipped})",
                hint or "give a shipped scene's name or the path of an MJCF file",
            )
        else:
            self.report.error(loc, f"cannot read scene '{shown(scene)}': {lookup.problem}")
        return False

    # -- the flows -------------------------------------------------------------------------------
    def subtree_defaults(self, subtree: SubtreeDef) -> None:
        for pname, port in subtree.ports.items():
            if port.direction == "in" and isinstance(port.default, str | list | dict):
                self.literals.append(((subtree.name, pname), port.default, port.loc))

    def collect(self, scope: str | None, root: NodeSpec) -> None:
        """The flows and literals of the nodes below ``root``, whose keys are ``scope``'s."""
        for node in root.walk():
            subtree = self.tree.subtrees.get(node.type)
            if self.registry.get(node.type) is None and subtree is not None:
                self.collect_instance(scope, node, subtree)
            else:
                self.collect_node(scope, node)

    def given(self, scope: str | None, node: NodeSpec, pname: str, target: _Target) -> None:
        """Port ``pname`` of ``node`` (a value port) is, or holds, ``target``."""
        value = node.params[pname]
        ref = parse_ref(value)
        if ref:
            self.flows.append((target, (scope, ref)))
        elif ref is None:
            self.literals.append((target, value, node.param_locs.get(pname, node.loc)))

    def collect_node(self, scope: str | None, node: NodeSpec) -> None:
        node_type = self.registry.get(node.type)
        if node_type is None:
            return
        for port in node_type.ports:
            if port.name not in node.params:
                continue
            use = _Use.of(port)
            if use is not None:
                self.given(scope, node, port.name, use)
            if port.child_names:
                key = self.key_of(node, port.name)
                if key is not None:
                    for child in node.children:
                        self.literals.append(((scope, key), child.label, child.name_loc or child.loc))
            if port.names_as is not None:
                into = self.key_of(node, port.names_as)
                if into is None:
                    continue
                if port.names_key:  # the port names a key (pop's list): that key holds the same
                    source = self.key_of(node, port.name)
                    if source is not None:
                        self.flows.append(((scope, into), (scope, source)))
                else:
                    self.given(scope, node, port.name, (scope, into))

    def collect_instance(self, scope: str | None, node: NodeSpec, subtree: SubtreeDef) -> None:
        for pname, port in subtree.ports.items():
            if pname not in node.params:
                continue
            if port.direction == "out":
                key = self.key_of(node, pname)
                if key is not None:
                    self.flows.append(((scope, key), (subtree.name, pname)))
            else:
                self.given(scope, node, pname, (subtree.name, pname))

    @staticmethod
    def key_of(node: NodeSpec, pname: str) -> str | None:
        """The key a key-naming port of ``node`` names (``k`` or ``{k}``), if given and well-formed."""
        value = node.params.get(pname)
        return parse_key(value) if isinstance(value, str) else None

    def resolve(self, target: _Target) -> _Use | None:
        return target if isinstance(target, _Use) else self.holds.get(target)

    def propagate(self) -> None:
        """Spread what keys hold along the flows, to a fixpoint (what a key holds only grows)."""
        changed = True
        while changed:
            changed = False
            for target, source in self.flows:
                use = self.resolve(target)
                if use is None:
                    continue
                before = self.holds.get(source)
                after = use if before is None else before | use
                if after != before:
                    self.holds[source] = after
                    changed = True

    # -- the names -------------------------------------------------------------------------------
    def name_error(self, name: str, use: _Use) -> tuple[str, str] | None:
        """The message and hint for a name that is none of ``use``'s kinds, or None."""
        known: tuple[str, ...] = ()
        for kind in use.kinds:
            known = _union(known, tuple(self.lookup.of(kind)))
        if name in known or name in use.keywords or parse_ref(name) is not None:
            return None
        candidates = [*known, *(k for k in use.keywords if k)]
        hint = did_you_mean(name, candidates)
        if hint is None:
            listed = ", ".join(candidates[:12]) + (", ..." if len(candidates) > 12 else "")
            plural = " and ".join(_PLURAL[kind] for kind in use.kinds)
            hint = f"the {plural} of '{self.scene}': {listed or 'none'}"
        kinds = " or ".join(use.kinds)
        return f"no {kinds} '{shown(name)}' in scene '{self.scene}'", hint


def _names(value: Any, loc: Location) -> Iterator[tuple[str, Location]]:
    """The names of a value, each with its place: a name; each item of a list (nested lists
    too); each key of a mapping. Other values are the type check's."""
    if isinstance(value, str):
        yield value, loc
    elif isinstance(value, list):
        for i, item in enumerate(value):
            if isinstance(item, str | list):
                yield from _names(item, value.where(i) if isinstance(value, YSeq) else loc)
    elif isinstance(value, dict):
        key_locs = value.key_locs if isinstance(value, YMap) else {}
        for key in value:
            if isinstance(key, str):
                yield key, key_locs.get(key, loc)


def check_scene(tree: TreeSpec, registry: Registry, report: Reporter, lookup: SceneLookup | None) -> None:
    """Check ``tree`` against its scene (nothing when it has none, or no plug-in describes it)."""
    if tree.scene is None or lookup is None:
        return
    SceneCheck(tree, registry, lookup, report).run()
