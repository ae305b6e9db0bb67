"""Reading tree files (format version 1) into :class:`~hrc.orchestrator.spec.TreeSpec`.

:func:`load_tree` reads a file and the files it includes, then validates the whole tree
against the node registry (:mod:`hrc.orchestrator.validation`). Every problem found is collected
and raised together as one :class:`~hrc.orchestrator.errors.TreeError`::

    from hrc.orchestrator import load_tree
    tree = load_tree("trees/assembly_demo.yaml")   # raises TreeError listing every problem

The format is documented in ``docs/tree-format.md``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from hrc.errors import Diagnostic, Location, TreeError, did_you_mean

from .ports import KEY_PATTERN, REQUIRED, TYPE_NAMES, parse_key, type_matches
from .source import YMap, YSeq, load_yaml_file, load_yaml_text, location_of
from .spec import (
    AGENTS,
    SUPPORTED_VERSIONS,
    Knowledge,
    NodeSpec,
    PolicySpec,
    Relation,
    SubtreeDef,
    SubtreePort,
    TreeSpec,
)

TOP_LEVEL_KEYS = (
    "version",
    "name",
    "description",
    "scene",
    "participant",
    "blackboard",
    "carry",
    "knowledge",
    "include",
    "subtrees",
    "policies",
    "root",
)
_NODE_KEYS = ("name", "children", "child")
_SUBTREE_KEYS = ("doc", "ports", "root")
_SUBTREE_PORT_KEYS = ("doc", "default", "direction", "type")
_TYPES_BY_NAME = {name: t for t, name in TYPE_NAMES.items() if name != "key"}


def builtin_trees_dir() -> Path:
    """The folder of the trees shipped with the package (``trees/`` of the repository, ``hrc.trees``)."""
    return Path(__file__).resolve().parent.parent / "trees"


def find_tree(name_or_path: str) -> Path:
    """A tree file by path, or a shipped tree by name (``assembly_demo`` or ``assembly_demo.yaml``)."""
    path = Path(name_or_path)
    if path.exists() or (path.suffix in (".yaml", ".yml") and os.sep in name_or_path):
        return path
    shipped = builtin_trees_dir()
    for candidate in (shipped / name_or_path, shipped / f"{name_or_path}.yaml"):
        if candidate.is_file():
            return candidate
    return path  # let loading report "cannot read file" with the name the user gave


def shipped_trees() -> list[str]:
    """Names of the trees shipped with the package."""
    return sorted(p.stem for p in builtin_trees_dir().glob("*.yaml"))


class _Reader:
    """Reads one tree file and, recursively, the files it includes."""

    def __init__(self) -> None:
        self.diagnostics: list[Diagnostic] = []
        self.loaded: dict[str, TreeSpec] = {}  # real path -> spec, so a diamond include loads once

    def error(self, loc: Location, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(loc, message, hint))

    # -- files -----------------------------------------------------------------------------
    def read_file(self, path: Path, display: str, stack: list[str]) -> TreeSpec | None:
        real = os.path.realpath(path)
        if real in self.loaded:
            return self.loaded[real]
        try:
            doc = load_yaml_file(path, display)
        except TreeError as exc:
            self.diagnostics.extend(exc.diagnostics)
            return None
        spec = self.read_document(doc, display, path.parent, [*stack, real])
        if spec is not None:
            self.loaded[real] = spec
        return spec

    def read_document(self, doc: Any, display: str, base: Path, stack: list[str]) -> TreeSpec | None:
        top = Location(display, 1, 1)
        if doc is None:
            self.error(top, "the file is empty", "a tree file starts with 'version: 1'")
            return None
        if not isinstance(doc, YMap):
            self.error(
                location_of(doc, top), "a tree file is a mapping of sections (version, name, root, ...)"
            )
            return None
        for key in doc:
            if key not in TOP_LEVEL_KEYS:
                hint = did_you_mean(str(key), TOP_LEVEL_KEYS) or "sections are: " + ", ".join(TOP_LEVEL_KEYS)
                self.error(doc.key_locs[key], f"unknown section '{key}'", hint)
        version = doc.get("version")
        if "version" not in doc:
            self.error(top, "missing 'version'", "start the file with 'version: 1'")
            version = SUPPORTED_VERSIONS[-1]
        elif version not in SUPPORTED_VERSIONS or isinstance(version, bool):
            self.error(
                doc.where("version"),
                f"unsupported version {version!r}",
                "this hrc reads tree format version " + ", ".join(str(v) for v in SUPPORTED_VERSIONS),
            )
        name = self.string(doc, "name", default=Path(display).stem)
        spec = TreeSpec(
            file=display,
            name=name or Path(display).stem,
            version=version if isinstance(version, int) else SUPPORTED_VERSIONS[-1],
            root=None,
            description=self.string(doc, "description", default="") or "",
            scene=self.string(doc, "scene"),
            participant=self.string(doc, "participant"),
        )
        self.read_blackboard(doc, spec)
        self.read_carry(doc, spec)
        self.read_knowledge(doc, spec)
        self.read_includes(doc, spec, base, stack)
        self.read_subtrees(doc, spec)
        self.read_policies(doc, spec)
        if "root" in doc:
            spec.root = self.node(doc["root"], doc.where("root"))
        return spec

    def string(self, doc: YMap, key: str, default: str | None = None) -> str | None:
        if key not in doc or doc[key] is None:
            return default
        value = doc[key]
        if not isinstance(value, str):
            self.error(doc.where(key), f"'{key}' must be text, got {value!r}")
            return default
        return value

    def read_blackboard(self, doc: YMap, spec: TreeSpec) -> None:
        board = doc.get("blackboard")
        if board is None:
            return
        if not isinstance(board, YMap):
            self.error(doc.where("blackboard"), "'blackboard' must be a mapping of key: initial value")
            return
        for key, value in board.items():
            if not isinstance(key, str) or parse_key(key) != key:
                self.error(
                    board.key_locs[key],
                    f"bad blackboard key {key!r}",
                    f"keys are letters, digits, '_' and '.', matching {KEY_PATTERN}",
                )
                continue
            spec.blackboard[key] = value
            spec.blackboard_locs[key] = board.key_locs[key]

    def read_carry(self, doc: YMap, spec: TreeSpec) -> None:
        """``carry: [key, ...]``: blackboard keys whose value at the end of an episode is their
        initial value in the next episode of the same run (e.g. the robot's current settings)."""
        items = doc.get("carry")
        if items is None:
            return
        if not isinstance(items, YSeq):
            self.error(doc.where("carry"), "'carry' must be a list of blackboard keys, e.g. [speed, delay]")
            return
        for i, key in enumerate(items):
            if not isinstance(key, str) or key not in spec.blackboard:
                self.error(
                    items.where(i),
                    f"carry names {key!r}, which is not a key of this file's 'blackboard:' section",
                    did_you_mean(str(key), spec.blackboard)
                    or "a carried key needs an initial value for the first episode: add it to 'blackboard:'",
                )
            elif key in spec.carry:
                self.error(items.where(i), f"carry names {key!r} twice")
            else:
                spec.carry.append(key)

    def read_knowledge(self, doc: YMap, spec: TreeSpec) -> None:
        """``knowledge: {relations: [[agent, property, target], ...], places: {target: place}}``."""
        body = doc.get("knowledge")
        if body is None:
            return
        example = "e.g. {relations: [[robot, pick_place, heater]], places: {heater: place_heater}}"
        if not isinstance(body, YMap):
            self.error(
                doc.where("knowledge"), "'knowledge' must be a mapping with 'relations' and 'places'", example
            )
            return
        for key in body:
            if key not in ("relations", "places"):
                self.error(
                    body.key_locs[key], f"unknown key '{key}' in 'knowledge'", "expected relations, places"
                )
        knowledge = Knowledge(loc=doc.where("knowledge"))
        relations = body.get("relations")
        if not isinstance(relations, YSeq) or not relations:
            self.error(
                body.where("relations"),
                "'knowledge.relations' must be a list of [agent, property, target]",
                example,
            )
            relations = YSeq()
        for i, item in enumerate(relations):
            loc = relations.where(i)
            if not (
                isinstance(item, list) and len(item) == 3 and all(isinstance(x, str) and x for x in item)
            ):
                self.error(
                    loc,
                    f"a relation is [agent, property, target], got {item!r}",
                    "e.g. [robot, pick_place, heater]",
                )
                continue
            agent, prop, target = item
            if agent not in AGENTS:
                self.error(
                    loc,
                    f"unknown agent {agent!r}",
                    did_you_mean(agent, AGENTS) or "agents are robot and person",
                )
                continue
            if knowledge.relation(target) is not None:
                self.error(loc, f"target {target!r} has a relation already", "one step per target")
                continue
            knowledge.relations.append(Relation(agent, prop, target, loc))
        places = body.get("places")
        if places is None:  # every target is then reported without a place, below
            places = YMap()
        elif not isinstance(places, YMap):
            self.error(body.where("places"), "'knowledge.places' must map each target to its place", example)
            places = YMap()
        for target, place in places.items():
            if not isinstance(place, str) or knowledge.relation(str(target)) is None:
                hint = did_you_mean(str(target), [r.target for r in knowledge.relations])
                self.error(
                    places.where(target), f"place of {target!r}: {place!r} is not the place of a target", hint
                )
                continue
            knowledge.places[str(target)] = place
        for relation in knowledge.relations:
            if relation.target not in knowledge.places:
                self.error(
                    relation.loc,
                    f"no place for target {relation.target!r}",
                    "add it under 'knowledge.places'",
                )
        spec.knowledge = knowledge

    def read_includes(self, doc: YMap, spec: TreeSpec, base: Path, stack: list[str]) -> None:
        if "include" not in doc or doc["include"] is None:
            return
        items = doc["include"]
        if isinstance(items, str):
            items, locs = [items], [doc.where("include")]
        elif isinstance(items, YSeq):
            locs = items.item_locs
        else:
            self.error(doc.where("include"), "'include' must be a file path or a list of them")
            return
        for item, loc in zip(items, locs, strict=True):
            if not isinstance(item, str) or not item:
                self.error(loc, f"an include is a relative file path, got {item!r}")
                continue
            path = (base / item) if not os.path.isabs(item) else Path(item)
            real = os.path.realpath(path)
            if real in stack:
                chain = [*stack[stack.index(real) :], real]
                shown = " -> ".join(os.path.basename(p) for p in chain)
                self.error(loc, f"include cycle: {shown}", "a file cannot include itself, directly or not")
                continue
            if not path.is_file():
                self.error(loc, f"included file '{item}' not found (looked for {path})")
                continue
            included = self.read_file(path, _display(path), stack)
            if included is None:
                continue
            for extra in [included.file, *included.includes]:
                if extra not in spec.includes:
                    spec.includes.append(extra)
            for subtree in included.subtrees.values():
                self.add_subtree(spec, subtree)

    def add_subtree(self, spec: TreeSpec, subtree: SubtreeDef) -> None:
        existing = spec.subtrees.get(subtree.name)
        if existing is subtree:
            return
        if existing is not None:
            self.error(
                subtree.loc,
                f"subtree '{subtree.name}' is defined twice (also at {existing.loc})",
                "rename one of them",
            )
            return
        spec.subtrees[subtree.name] = subtree

    # -- policies --------------------------------------------------------------------------
    def read_policies(self, doc: YMap, spec: TreeSpec) -> None:
        policies = doc.get("policies")
        if policies is None:
            return
        if not isinstance(policies, YMap):
            self.error(doc.where("policies"), "'policies' must be a mapping of name: {kind: ..., parameters}")
            return
        for name, body in policies.items():
            loc = policies.key_locs[name]
            if not isinstance(name, str) or parse_key(name) != name:
                self.error(loc, f"bad policy name {name!r}", "use letters, digits, '_' and '.'")
                continue
            if not isinstance(body, YMap) or not isinstance(body.get("kind"), str):
                self.error(policies.where(name), f"policy '{name}' needs a 'kind', e.g. {{kind: erao, ...}}")
                continue
            params = {k: v for k, v in body.items() if k != "kind"}
            spec.policies[name] = PolicySpec(
                name, body["kind"], loc, body.where("kind"), params, {k: body.where(k) for k in params}
            )

    # -- subtrees --------------------------------------------------------------------------
    def read_subtrees(self, doc: YMap, spec: TreeSpec) -> None:
        subtrees = doc.get("subtrees")
        if subtrees is None:
            return
        if not isinstance(subtrees, YMap):
            self.error(doc.where("subtrees"), "'subtrees' must be a mapping of name: definition")
            return
        for name, body in subtrees.items():
            loc = subtrees.key_locs[name]
            if not isinstance(name, str) or parse_key(name) != name or "." in name:
                self.error(loc, f"bad subtree name {name!r}", "use letters, digits and '_'")
                continue
            if not isinstance(body, YMap):
                self.error(
                    subtrees.where(name), f"subtree '{name}' must be a mapping with 'root' (and 'ports')"
                )
                continue
            for key in body:
                if key not in _SUBTREE_KEYS:
                    hint = did_you_mean(str(key), _SUBTREE_KEYS) or "a subtree has: doc, ports, root"
                    self.error(body.key_locs[key], f"unknown key '{key}' in subtree '{name}'", hint)
            root = None
            if "root" not in body:
                self.error(loc, f"subtree '{name}' has no 'root'")
            else:
                root = self.node(body["root"], body.where("root"))
            doc_text = body.get("doc") if isinstance(body.get("doc"), str) else ""
            subtree = SubtreeDef(name=name, loc=loc, root=root, doc=doc_text)
            self.read_subtree_ports(body, subtree)
            self.add_subtree(spec, subtree)

    def read_subtree_ports(self, body: YMap, subtree: SubtreeDef) -> None:
        ports = body.get("ports")
        if ports is None:
            return
        if not isinstance(ports, YMap):
            self.error(
                body.where("ports"), "'ports' must be a mapping of port name: {doc, default, direction}"
            )
            return
        for pname, pbody in ports.items():
            loc = ports.key_locs[pname]
            if not isinstance(pname, str) or parse_key(pname) != pname:
                self.error(loc, f"bad port name {pname!r}")
                continue
            port = SubtreePort(name=pname, loc=loc)
            if pbody is not None and not isinstance(pbody, YMap):
                self.error(
                    ports.where(pname), f"port '{pname}' must be a mapping like {{doc: ..., default: ...}}"
                )
                continue
            for key, value in (pbody or {}).items():
                vloc = pbody.where(key)
                if key not in _SUBTREE_PORT_KEYS:
                    hint = (
                        did_you_mean(str(key), _SUBTREE_PORT_KEYS)
                        or "a port has: doc, default, direction, type"
                    )
                    self.error(pbody.key_locs[key], f"unknown key '{key}' in port '{pname}'", hint)
                elif key == "direction":
                    if value not in ("in", "out"):
                        self.error(vloc, f"direction must be 'in' or 'out', got {value!r}")
                    else:
                        port.direction = value
                elif key == "type":
                    if value not in _TYPES_BY_NAME:
                        hint = "types are: " + ", ".join(_TYPES_BY_NAME)
                        self.error(vloc, f"unknown port type {value!r}", hint)
                    else:
                        port.type = _TYPES_BY_NAME[value]
                elif key == "default":
                    port.default = value
                elif key == "doc":
                    port.doc = str(value)
            if port.direction == "out" and port.default is not REQUIRED:
                self.error(loc, f"output port '{pname}' cannot have a default")
            elif port.default not in (REQUIRED, None) and not type_matches(port.type, port.default):
                self.error(
                    pbody.where("default"),
                    f"default {port.default!r} of port '{pname}' is not of its type {TYPE_NAMES[port.type]}",
                )
            subtree.ports[pname] = port

    # -- nodes -----------------------------------------------------------------------------
    def node(self, value: Any, loc: Location) -> NodeSpec | None:
        if isinstance(value, str):
            return NodeSpec(type=value, loc=loc)
        if not isinstance(value, YMap):
            self.error(
                location_of(value, loc),
                f"expected a node, got {value!r}",
                "a node is a node type, alone ('always_success') or with its ports ('wait: {seconds: 1}')",
            )
            return None
        if len(value) != 1:
            keys = [str(k) for k in value]
            if not keys:
                self.error(value.loc, "empty node", "write a node type, e.g. 'always_success'")
                return None
            rest = ", ".join(repr(k) for k in keys[1:])
            hint = (
                f"if {rest} is a port of '{keys[0]}', indent it under '{keys[0]}:'"
                if len(keys) == 2
                else f"if {rest} are ports of '{keys[0]}', indent them under '{keys[0]}:'"
            )
            self.error(
                value.loc,
                f"a node has exactly one key, its type; found {len(keys)}: {', '.join(keys)}",
                hint,
            )
            return None
        type_name, body = next(iter(value.items()))
        spec = NodeSpec(type=str(type_name), loc=value.key_locs[type_name])
        if body is None:
            return spec
        if isinstance(body, YSeq):
            spec.children_form = "list"
            spec.children = self.children(body)
            spec.broken_children = len(spec.children) != len(body)
            return spec
        if not isinstance(body, YMap):
            spec.shorthand = (body, value.where(type_name))
            return spec
        for key, item in body.items():
            kloc, vloc = body.key_locs[key], body.where(key)
            if key == "name":
                if not isinstance(item, str) or not item or "/" in item or "#" in item:
                    self.error(vloc, f"a node name is non-empty text without '/' or '#', got {item!r}")
                else:
                    spec.name = item
            elif key == "children":
                spec.children_form = "children"
                if not isinstance(item, YSeq):
                    self.error(vloc, "'children' must be a list of nodes")
                else:
                    spec.children = self.children(item)
                    spec.broken_children = len(spec.children) != len(item)
            elif key == "child":
                spec.children_form = "child"
                child = self.node(item, vloc)
                spec.children = [child] if child is not None else []
                spec.broken_children = child is None
            else:
                spec.params[str(key)] = item
                spec.param_locs[str(key)] = vloc
                spec.param_key_locs[str(key)] = kloc
        return spec

    def children(self, items: YSeq) -> list[NodeSpec]:
        out = []
        for i, item in enumerate(items):
            child = self.node(item, items.where(i))
            if child is not None:
                out.append(child)
        return out


def _display(path: Path) -> str:
    """How a file is named in diagnostics: relative to the working directory when inside it."""
    try:
        return os.path.relpath(path)
    except ValueError:
        return str(path)


def read_tree(path: str | Path) -> tuple[TreeSpec | None, list[Diagnostic]]:
    """Parse a tree file and its includes without validating it against the registry."""
    reader = _Reader()
    path = Path(path)
    spec = reader.read_file(path, _display(path), [])
    return spec, reader.diagnostics


def read_tree_text(
    text: str, file: str = "<string>", base_dir: str | Path = "."
) -> tuple[TreeSpec | None, list[Diagnostic]]:
    """Parse a tree from a string; includes are resolved relative to ``base_dir``."""
    reader = _Reader()
    try:
        doc = load_yaml_text(text, file)
    except TreeError as exc:
        return None, exc.diagnostics
    spec = reader.read_document(doc, file, Path(base_dir), [])
    return spec, reader.diagnostics


def _checked(spec: TreeSpec | None, diagnostics: list[Diagnostic], registry: Any, keys: Any) -> TreeSpec:
    from .registry import Registry
    from .validation import validate

    if spec is not None:
        spec.extra_keys = tuple(keys)
        diagnostics = [*diagnostics, *validate(spec, registry or Registry.default())]
    if diagnostics or spec is None:
        raise TreeError(diagnostics)
    return spec


def load_tree(path: str | Path, registry: Any = None, blackboard_keys: Any = ()) -> TreeSpec:
    """Read and validate a tree file; raises :class:`~hrc.orchestrator.errors.TreeError` listing all problems.

    ``path`` may also be the name of a shipped tree. ``blackboard_keys`` names keys the caller
    will provide (``hrc run --set``, ``run(blackboard=...)``) so that reading them is not an error.
    """
    spec, diagnostics = read_tree(find_tree(str(path)))
    return _checked(spec, diagnostics, registry, blackboard_keys)


def load_tree_text(
    text: str,
    file: str = "<string>",
    base_dir: str | Path = ".",
    registry: Any = None,
    blackboard_keys: Any = (),
) -> TreeSpec:
    """Read and validate a tree given as a string (handy in tests); see :func:`load_tree`."""
    spec, diagnostics = read_tree_text(text, file, base_dir)
    return _checked(spec, diagnostics, registry, blackboard_keys)
