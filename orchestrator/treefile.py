"""Reading tree files (format version 1) into :class:`~hrc.orchestrator.spec.TreeSpec`.

:func:`load_tree` reads a file and the files it includes, then validates the whole tree
against the node registry (:mod:`hrc.orchestrator.validation`). Every problem found is collected
and raised together as one :class:`~hrc.errors.TreeError`::

    from hrc.orchestrator import load_tree
    tree = load_tree("trees/assembly_demo.yaml")   # raises TreeError listing every problem

The reader reads the core's keys (``version``, ``blackboard``, ``subtrees``, ``root``, ...); every
other top-level key is a section registered in the registry, read by its own reader
(:mod:`hrc.orchestrator.section`). The format is documented in ``docs/tree-format.md``.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from hrc.errors import Diagnostic, Location, TreeError, did_you_mean, shown
from hrc.source import YMap, YSeq, load_yaml_file, load_yaml_text, location_of, plain

from .btcpp.reader import load_btcpp_file
from .btcpp.rules import btcpp_name, model_name_problem, port_name_problem
from .ports import KEY_PATTERN, REQUIRED, TYPE_NAMES, parse_key, type_matches
from .registry import Registry
from .section import top_level_keys
from .spec import SUPPORTED_VERSIONS, NodeSpec, SubtreeDef, SubtreePort, TreeSpec
from .validation import validate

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
    if path.exists() or (path.suffix in (".yaml", ".yml", ".xml") and os.sep in name_or_path):
        return path
    shipped = builtin_trees_dir()
    for candidate in (shipped / name_or_path, shipped / f"{name_or_path}.yaml"):
        if candidate.is_file():
            return candidate
    return path  # let loading report "cannot read file" with the name the user gave


def shipped_trees() -> list[str]:
    """Names of the trees shipped with the package."""
    return sorted(p.stem for p in builtin_trees_dir().glob("*.yaml"))


def tree_keys(registry: Registry | None = None) -> tuple[str, ...]:
    """The top-level keys of tree files: the core's and the sections registered in ``registry``."""
    registry = registry or Registry.default()
    return top_level_keys([section.key for section in registry.sections()])


class _Reader:
    """Reads one tree file and, recursively, the files it includes."""

    def __init__(self, registry: Registry, allow_outside: bool = False) -> None:
        self.registry = registry
        # Includes stay inside the main tree's folder and the shipped trees (set by read_file or
        # read_tree_text) unless the caller allows any file (hrc --allow-include-outside).
        self.allow_outside = allow_outside
        self.roots: list[str] = [os.path.realpath(builtin_trees_dir())]
        self.keys = tree_keys(registry)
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
            if path.suffix.lower() == ".xml":  # BehaviorTree.CPP v4, as Groot2 saves it
                doc = load_btcpp_file(path, display, self.registry)
            else:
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
            if key not in self.keys:
                hint = did_you_mean(str(key), self.keys) or "sections are: " + ", ".join(self.keys)
                self.error(doc.key_locs[key], f"unknown section '{shown(key)}'", hint)
        version = doc.get("version")
        if "version" not in doc:
            self.error(top, "missing 'version'", "start the file with 'version: 1'")
            version = SUPPORTED_VERSIONS[-1]
        elif version not in SUPPORTED_VERSIONS or isinstance(version, bool):
            self.error(
                doc.where("version"),
                f"unsupported version {shown(repr(version))}",
                "this hrc reads tree format version " + ", ".join(str(v) for v in SUPPORTED_VERSIONS),
            )
        name = self.string(doc, "name")
        problem = model_name_problem(name) if name else None
        if name and problem is not None:  # the name is the tree's ID in BehaviorTree.CPP XML
            self.error(
                doc.where("name"),
                f"tree name {shown(repr(name))}: {problem}",
                f"did you mean '{btcpp_name(name)}'?",
            )
        if not name:  # a file's stem is the name, with what BT.CPP refuses in a name made '_'
            name = btcpp_name(Path(display).stem)
        spec = TreeSpec(
            file=display,
            name=name or Path(display).stem,
            version=version if isinstance(version, int) else SUPPORTED_VERSIONS[-1],
            root=None,
            description=self.string(doc, "description", default="") or "",
            scene=self.string(doc, "scene"),
            scene_loc=doc.where("scene") if "scene" in doc else None,
        )
        self.read_blackboard(doc, spec)
        self.read_sections(doc, spec)
        self.read_includes(doc, spec, base, stack)
        self.read_subtrees(doc, spec)
        if "root" in doc:
            spec.root = self.node(doc["root"], doc.where("root"))
        return spec

    def string(self, doc: YMap, key: str, default: str | None = None) -> str | None:
        if key not in doc or doc[key] is None:
            return default
        value = doc[key]
        if not isinstance(value, str):
            self.error(doc.where(key), f"'{shown(key)}' must be text, got {shown(repr(value))}")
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
                    f"bad blackboard key {shown(repr(key))}",
                    f"keys are letters, digits, '_' and '.', matching {KEY_PATTERN}",
                )
                continue
            spec.blackboard[key] = value
            spec.blackboard_locs[key] = board.key_locs[key]
            spec.blackboard_value_locs[key] = board.where(key)

    def read_sections(self, doc: YMap, spec: TreeSpec) -> None:
        """The registered sections, each read by its own reader (see hrc.orchestrator.section)."""
        for section in self.registry.sections():
            if doc.get(section.key) is None:
                continue
            spec.section_sources[section.key] = plain(doc[section.key])
            value = section.read(doc[section.key], doc.where(section.key), spec, self)
            if value is not None:
                spec.sections[section.key] = value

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
                self.error(loc, f"an include is a relative file path, got {shown(repr(item))}")
                continue
            path = (base / item) if not os.path.isabs(item) else Path(item)
            real = os.path.realpath(path)
            if real in stack:
                chain = [*stack[stack.index(real) :], real]
                files = " -> ".join(os.path.basename(p) for p in chain)
                self.error(loc, f"include cycle: {files}", "a file cannot include itself, directly or not")
                continue
            if not self.allow_outside and not any(_inside(real, root) for root in self.roots):
                self.error(
                    loc,
                    f"include '{shown(item)}' is outside the tree's folder and the shipped trees; refused",
                    "move the file next to the tree, or pass --allow-include-outside",
                )
                continue
            if not path.is_file():
                self.error(loc, f"included file '{shown(item)}' not found (looked for {shown(str(path))})")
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
                f"subtree '{shown(subtree.name)}' is defined twice (also at {existing.loc})",
                "rename one of them",
            )
            return
        spec.subtrees[subtree.name] = subtree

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
                self.error(loc, f"bad subtree name {shown(repr(name))}", "use letters, digits and '_'")
                continue
            if not isinstance(body, YMap):
                self.error(
                    subtrees.where(name),
                    f"subtree '{shown(name)}' must be a mapping with 'root' (and 'ports')",
                )
                continue
            for key in body:
                if key not in _SUBTREE_KEYS:
                    hint = did_you_mean(str(key), _SUBTREE_KEYS) or "a subtree has: doc, ports, root"
                    self.error(
                        body.key_locs[key], f"unknown key '{shown(key)}' in subtree '{shown(name)}'", hint
                    )
            root = None
            if "root" not in body:
                self.error(loc, f"subtree '{shown(name)}' has no 'root'")
            else:
                root = self.node(body["root"], body.where("root"))
            doc_value = body.get("doc")
            doc_text = doc_value if isinstance(doc_value, str) else ""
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
                self.error(loc, f"bad port name {shown(repr(pname))}")
                continue
            problem = port_name_problem(pname)
            if problem is not None:  # BT.CPP would drop the port (a dot) or refuse the file
                self.error(
                    loc, f"port name {shown(repr(pname))}: {problem}", f"did you mean '{btcpp_name(pname)}'?"
                )
                continue
            port = SubtreePort(name=pname, loc=loc)
            if pbody is None:  # a port with nothing said about it: an input without a default
                pbody = YMap.empty(loc)
            if not isinstance(pbody, YMap):
                self.error(
                    ports.where(pname),
                    f"port '{shown(pname)}' must be a mapping like {{doc: ..., default: ...}}",
                )
                continue
            for key, value in pbody.items():
                vloc = pbody.where(key)
                if key not in _SUBTREE_PORT_KEYS:
                    hint = (
                        did_you_mean(str(key), _SUBTREE_PORT_KEYS)
                        or "a port has: doc, default, direction, type"
                    )
                    self.error(
                        pbody.key_locs[key], f"unknown key '{shown(key)}' in port '{shown(pname)}'", hint
                    )
                elif key == "direction":
                    if value not in ("in", "out"):
                        self.error(vloc, f"direction must be 'in' or 'out', got {shown(repr(value))}")
                    else:
                        port.direction = value
                elif key == "type":
                    if not isinstance(value, str) or value not in _TYPES_BY_NAME:
                        hint = "types are: " + ", ".join(_TYPES_BY_NAME)
                        self.error(vloc, f"unknown port type {shown(repr(value))}", hint)
                    else:
                        port.type = _TYPES_BY_NAME[value]
                elif key == "default":
                    port.default = value
                elif key == "doc":
                    port.doc = str(value)
            if port.direction == "out" and port.default is not REQUIRED:
                self.error(loc, f"output port '{shown(pname)}' cannot have a default")
            elif port.default not in (REQUIRED, None) and not type_matches(port.type, port.default):
                self.error(
                    pbody.where("default"),
                    f"default {shown(repr(port.default))} of port '{shown(pname)}'"
                    f" is not of its type {TYPE_NAMES[port.type]}",
                )
            subtree.ports[pname] = port

    # -- nodes -----------------------------------------------------------------------------
    def node(self, value: Any, loc: Location) -> NodeSpec | None:
        if isinstance(value, str):
            return NodeSpec(type=value, loc=loc)
        if not isinstance(value, YMap):
            self.error(
                location_of(value, loc),
                f"expected a node, got {shown(repr(value))}",
                "a node is a node type, alone ('always_success') or with its ports ('wait: {seconds: 1}')",
            )
            return None
        if len(value) != 1:
            keys = [shown(k) for k in value]  # escaped and cut: they come from the file
            if not keys:
                self.error(value.loc, "empty node", "write a node type, e.g. 'always_success'")
                return None
            rest = ", ".join(f"'{k}'" for k in keys[1:6]) + (", ..." if len(keys) > 6 else "")
            hint = (
                f"if {rest} is a port of '{keys[0]}', indent it under '{keys[0]}:'"
                if len(keys) == 2
                else f"if {rest} are ports of '{keys[0]}', indent them under '{keys[0]}:'"
            )
            self.error(
                value.loc,
                f"a node has exactly one key, its type; found {len(keys)}: {', '.join(keys[:6])}"
                + (", ..." if len(keys) > 6 else ""),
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
                    self.error(
                        vloc, f"a node name is non-empty text without '/' or '#', got {shown(repr(item))}"
                    )
                else:
                    spec.name, spec.name_loc = item, vloc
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


def _inside(real: str, root: str) -> bool:
    return real == root or real.startswith(root.rstrip(os.sep) + os.sep)


def _display(path: Path) -> str:
    """How a file is named in diagnostics: relative to the working directory when inside it,
    else as given absolutely (``/dev/zero``, not ``../../dev/zero``)."""
    absolute = Path(os.path.abspath(path))
    try:
        return str(absolute.relative_to(Path.cwd()))
    except ValueError:
        return str(absolute)


def read_tree(
    path: str | Path, registry: Registry | None = None, allow_outside: bool = False
) -> tuple[TreeSpec | None, list[Diagnostic]]:
    """Parse a tree file and its includes without validating it against the registry (whose
    sections it reads)."""
    reader = _Reader(registry or Registry.default(), allow_outside)
    path = Path(path)
    reader.roots.append(os.path.realpath(path.parent))
    spec = reader.read_file(path, _display(path), [])
    return spec, reader.diagnostics


def read_tree_text(
    text: str,
    file: str = "<string>",
    base_dir: str | Path = ".",
    registry: Registry | None = None,
    allow_outside: bool = False,
) -> tuple[TreeSpec | None, list[Diagnostic]]:
    """Parse a tree from a string; includes are resolved relative to ``base_dir``."""
    reader = _Reader(registry or Registry.default(), allow_outside)
    reader.roots.append(os.path.realpath(base_dir))
    try:
        doc = load_yaml_text(text, file)
    except TreeError as exc:
        return None, exc.diagnostics
    spec = reader.read_document(doc, file, Path(base_dir), [])
    return spec, reader.diagnostics


def _checked(spec: TreeSpec | None, diagnostics: list[Diagnostic], registry: Registry, keys: Any) -> TreeSpec:
    if spec is not None:
        spec.extra_keys = tuple(keys)
        diagnostics = [*diagnostics, *validate(spec, registry)]
    if diagnostics or spec is None:
        raise TreeError(diagnostics)
    return spec


def load_tree(
    path: str | Path, registry: Registry | None = None, blackboard_keys: Any = (), allow_outside: bool = False
) -> TreeSpec:
    """Read and validate a tree file; raises :class:`~hrc.errors.TreeError` listing all problems.

    ``path`` may also be the name of a shipped tree. ``blackboard_keys`` names keys the caller
    will provide (``hrc run --set``, ``run(blackboard=...)``) so that reading them is not an error.
    Includes must lie in the tree's folder (or below) or among the shipped trees unless
    ``allow_outside`` (``hrc --allow-include-outside``).
    """
    registry = registry or Registry.default()
    spec, diagnostics = read_tree(find_tree(str(path)), registry, allow_outside)
    return _checked(spec, diagnostics, registry, blackboard_keys)


def load_tree_text(
    text: str,
    file: str = "<string>",
    base_dir: str | Path = ".",
    registry: Registry | None = None,
    blackboard_keys: Any = (),
    allow_outside: bool = False,
) -> TreeSpec:
    """Read and validate a tree given as a string (handy in tests); see :func:`load_tree`."""
    registry = registry or Registry.default()
    spec, diagnostics = read_tree_text(text, file, base_dir, registry, allow_outside)
    return _checked(spec, diagnostics, registry, blackboard_keys)
