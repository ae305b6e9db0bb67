"""Checking a tree's scene names against its scene, before anything runs.

A port that takes a scene name declares its kind (``Input("part", str, names="part")``; see
:class:`~hrc.orchestrator.ports.Port`). Every literal value of such a port is checked against the
names of the tree's ``scene:`` (:mod:`hrc.orchestrator.scene_names`), and so is the scene's name
itself::

    trees/t.yaml:5:18: error: no part 'rnig' in scene 'box_assembly'
      hint: did you mean 'ring'?

The registered sections name theirs too (``Section.scene_names``: the ``knowledge:`` section's
targets are parts and their places places). A ``{key}`` value cannot be known before the tree
runs, but two kinds of literal reach such a port through a key and are checked too: the starting
value of a key under ``blackboard:``, and the literal a subtree instance gives a subtree port that
feeds such a port inside the subtree (directly or through further subtrees; also a subtree
port's default). Of a list, each item is checked; of a mapping, each key. Values given at run
time (``--set``, ``run(blackboard=...)``) and values written by nodes are checked by the nodes
that use them, when they run.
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


@dataclass(frozen=True)
class _Use:
    """A kind of scene name a value must be (a port's ``names`` and ``keywords``)."""

    kind: str
    keywords: tuple[str, ...] = ()

    @staticmethod
    def of(port: Port) -> _Use | None:
        return _Use(port.names, port.keywords) if port.names is not None else None


class SceneCheck:
    """One pass over a tree (main root and subtrees) checking scene names; see the module docstring."""

    def __init__(self, tree: TreeSpec, registry: Registry, lookup: SceneLookup, report: Reporter):
        self.tree, self.registry, self.lookup, self.report = tree, registry, lookup, report
        self.scene = tree.scene or ""
        #: subtree -> its ports that feed a port of a scene-name kind, and that kind
        self.subtree_uses: dict[str, dict[str, _Use]] = {name: {} for name in tree.subtrees}

    def run(self) -> None:
        if not self.check_scene():
            return
        self.infer_subtree_uses()
        for subtree in self.tree.subtrees.values():
            for pname, use in self.subtree_uses[subtree.name].items():
                port = subtree.ports.get(pname)
                if port is not None and isinstance(port.default, str | list | dict):
                    self.check_value(port.default, use, port.loc)
            if subtree.root is not None:
                self.check_written(subtree.root, self.check_nodes(subtree.root))
        for section in self.registry.sections():
            if section.key in self.tree.sections:
                for kind, name, loc in section.scene_names(self.tree.sections[section.key]):
                    self.check_name(name, _Use(kind), loc)
        if self.tree.root is not None:
            fed = self.check_written(self.tree.root, self.check_nodes(self.tree.root))
            for key, use in fed.items():
                if key in self.tree.blackboard:
                    loc = self.tree.blackboard_value_locs.get(key) or self.tree.blackboard_locs[key]
                    self.check_value(self.tree.blackboard[key], use, loc)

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

    # -- what subtree ports feed ---------------------------------------------------------------
    def infer_subtree_uses(self) -> None:
        """Which subtree ports reach a scene-name port, through any depth of subtrees (a fixpoint)."""
        changed = True
        while changed:
            changed = False
            for subtree in self.tree.subtrees.values():
                if subtree.root is None:
                    continue
                uses = self.subtree_uses[subtree.name]
                for node in subtree.root.walk():
                    for pname, use in self.port_uses(node):
                        key = parse_ref(node.params.get(pname))
                        if key and key in subtree.ports and key not in uses:
                            uses[key] = use
                            changed = True

    def port_uses(self, node: NodeSpec) -> Iterator[tuple[str, _Use]]:
        """The node's given ports of a scene-name kind, with that kind."""
        node_type = self.registry.get(node.type)
        if node_type is not None:
            for pname in node.params:
                port = node_type.port(pname)
                use = _Use.of(port) if port is not None else None
                if use is not None:
                    yield pname, use
            return
        subtree: SubtreeDef | None = self.tree.subtrees.get(node.type)
        if subtree is not None:
            uses = self.subtree_uses[subtree.name]
            for pname in node.params:
                if pname in uses:
                    yield pname, uses[pname]

    # -- the literals ----------------------------------------------------------------------------
    def check_nodes(self, root: NodeSpec) -> list[tuple[str, _Use]]:
        """Check every literal of a scene-name port below ``root``; the keys such ports read."""
        fed: list[tuple[str, _Use]] = []
        for node in root.walk():
            for pname, use in self.port_uses(node):
                value = node.params[pname]
                ref = parse_ref(value)
                if ref:
                    fed.append((ref, use))
                elif ref is None:
                    self.check_value(value, use, node.param_locs.get(pname, node.loc))
        return fed

    def check_written(self, root: NodeSpec, reads: list[tuple[str, _Use]]) -> dict[str, _Use]:
        """Check the literals that ports with ``names_as`` write to a key that a scene-name port
        reads (``set: {key: k, value: heater}``, ``for_each: {items: [heater], as: k}``, then
        ``pick: {part: "{k}"}``); returns each key such ports read, with its kind."""
        fed: dict[str, _Use] = {}
        for key, use in reads:
            fed.setdefault(key, use)
        for node in root.walk():
            node_type = self.registry.get(node.type)
            if node_type is None:
                continue
            for port in node_type.ports:
                if port.names_as is None or port.name not in node.params:
                    continue
                written = node.params.get(port.names_as)
                target = parse_key(written) if isinstance(written, str) else None
                value = node.params[port.name]
                if target is not None and target in fed and parse_ref(value) is None:
                    self.check_value(value, fed[target], node.param_locs.get(port.name, node.loc))
        return fed

    def check_value(self, value: Any, use: _Use, loc: Location) -> None:
        """A name, each item of a list, each key of a mapping; other values are the type check's."""
        if isinstance(value, str):
            self.check_name(value, use, loc)
        elif isinstance(value, list):
            for i, item in enumerate(value):
                if isinstance(item, str):
                    self.check_name(item, use, value.where(i) if isinstance(value, YSeq) else loc)
        elif isinstance(value, dict):
            key_locs = value.key_locs if isinstance(value, YMap) else {}
            for key in value:
                if isinstance(key, str):
                    self.check_name(key, use, key_locs.get(key, loc))

    def check_name(self, name: str, use: _Use, loc: Location) -> None:
        known = self.lookup.of(use.kind)
        if name in known or name in use.keywords or parse_ref(name) is not None:
            return
        candidates = [*known, *(k for k in use.keywords if k)]
        hint = did_you_mean(name, candidates)
        if hint is None:
            listed = ", ".join(candidates[:12]) + (", ..." if len(candidates) > 12 else "")
            hint = f"the {_PLURAL[use.kind]} of '{self.scene}': {listed or 'none'}"
        self.report.error(loc, f"no {use.kind} '{shown(name)}' in scene '{self.scene}'", hint)


def check_scene(tree: TreeSpec, registry: Registry, report: Reporter, lookup: SceneLookup | None) -> None:
    """Check ``tree`` against its scene (nothing when it has none, or no plug-in describes it)."""
    if tree.scene is None or lookup is None:
        return
    SceneCheck(tree, registry, lookup, report).run()
