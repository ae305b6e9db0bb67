"""Exporting a validated tree: a text drawing, a Graphviz graph, BehaviorTree.CPP v4 XML.

Each exporter takes a :class:`~hrc.orchestrator.spec.TreeSpec` as returned by
:func:`~hrc.orchestrator.treefile.load_tree` (validated: every node type is registered or is a
subtree, shorthands are normalised into ``params``) and returns text::

    from pathlib import Path

    from hrc.orchestrator import load_tree
    from hrc.orchestrator.export import to_btcpp, to_dot, to_text

    tree = load_tree("trees/assembly_demo.yaml")
    print(to_text(tree))                                        # for a terminal
    Path("demo.dot").write_text(to_dot(tree))                   # dot -Tsvg demo.dot > demo.svg
    Path("demo.xml").write_text(to_btcpp(tree))                 # open in Groot2

The text view of a small tree, with a subtree ``fetch`` instantiated for each part::

    demo  (demo.yaml)
    sequence "main"
    ├── for_each items={parts} as=part
    │   └── fetch (subtree) part={part} done=fetched
    │       └── sequence
    │           ├── wait seconds=0.2
    │           └── set key=done value=true
    └── parallel success=one
        ├── always_success
        └── running

The text and Graphviz views expand every subtree instance in place; the XML keeps subtrees as
``<SubTree>`` references to one ``<BehaviorTree>`` per subtree, as BehaviorTree.CPP does.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .btcpp.writer import CONDITIONS, to_btcpp
from .build import _child_paths, _Scope
from .ports import REQUIRED, TYPE_NAMES, KeyMap, parse_key, parse_ref
from .registry import Registry
from .spec import NodeSpec, SubtreeDef, TreeSpec

__all__ = ["to_btcpp", "to_dot", "to_json", "to_text", "to_yaml"]


# -- the expanded tree shared by the text and Graphviz views -------------------------------------
@dataclass
class _Item:
    """One node of the expanded tree: a node of the file, or a subtree definition (no root)."""

    type: str
    kind: str  # leaf, decorator, composite, subtree (an instance), definition, unknown
    name: str | None = None
    params: dict[str, Any] = field(default_factory=dict)
    doc: str = ""
    path: str = ""  # as in the event log: /main/for_each/fetch/sequence
    children: list[_Item] = field(default_factory=list)
    category: str = "unknown"  # as BT.CPP (and Groot2) tell nodes: action, condition, control, ...
    keys: dict[str, Any] = field(default_factory=dict)  # port -> the absolute key it reads or writes


_TOP = _Scope("", {})


def _category(spec: NodeSpec, kind: str) -> str:
    """BT.CPP's kind of node, as :mod:`.btcpp.writer` writes its model (Groot2 colours by it)."""
    if kind == "leaf":
        return "condition" if spec.type in CONDITIONS else "action"
    return {"composite": "control", "decorator": "decorator"}.get(kind, kind)


def _node_keys(spec: NodeSpec, registry: Registry, scope: _Scope) -> dict[str, Any]:
    """The absolute blackboard key of each port that names one, resolved as :mod:`.build` does
    (a key mapping's port: a mapping of its names to keys)."""
    node_type = registry.get(spec.type)
    keys: dict[str, Any] = {}
    for port in node_type.ports if node_type is not None else ():
        value = spec.params.get(port.name, port.default)
        if port.type is KeyMap:
            mapping = value if isinstance(value, dict) else {}
            keys[port.name] = {
                k: scope.resolve((parse_key(v) if isinstance(v, str) else None) or "")
                for k, v in mapping.items()
            }
        elif port.names_key:
            key = parse_key(value) if isinstance(value, str) else None
            if key:
                keys[port.name] = scope.resolve(key)
        else:
            ref = parse_ref(value) if port.name in spec.params else None
            if ref:
                keys[port.name] = scope.resolve(ref)
    return keys


def _instance_scope(spec: NodeSpec, subtree: SubtreeDef, scope: _Scope, path: str) -> _Scope:
    """The scope inside a subtree instance, as :meth:`.build._Builder.instance` makes it."""
    remap: dict[str, str] = {}
    for name, port in subtree.ports.items():
        value = spec.params.get(name)
        if isinstance(value, str):
            key = parse_key(value) if port.direction == "out" else parse_ref(value)
            if key:
                remap[name] = scope.resolve(key)
    return _Scope(path + "/", remap)


def _expand(
    spec: NodeSpec,
    tree: TreeSpec,
    registry: Registry,
    path: str,
    stack: tuple[str, ...] = (),
    scope: _Scope = _TOP,
) -> _Item:
    node_type = registry.get(spec.type)
    subtree = tree.subtrees.get(spec.type) if node_type is None else None
    if subtree is None:
        # an unregistered type only in a tree that was not validated: draw what is there
        kind, doc = (node_type.kind, node_type.doc) if node_type is not None else ("unknown", "")
        item = _Item(spec.type, kind, spec.name, dict(spec.params), doc, path)
        item.category = _category(spec, kind)
        item.keys = _node_keys(spec, registry, scope)
        paths = _child_paths(spec.children, path)
        item.children = [
            _expand(c, tree, registry, p, stack, scope) for c, p in zip(spec.children, paths, strict=True)
        ]
        return item
    if subtree.name in stack:  # validation reports this; never loop here
        chain = " -> ".join([*stack, subtree.name])
        raise ValueError(f"subtree '{subtree.name}' instantiates itself: {chain}")
    item = _Item(spec.type, "subtree", spec.name, dict(spec.params), subtree.doc, path, category="subtree")
    inner_scope = _instance_scope(spec, subtree, scope, path)
    item.keys = {name: inner_scope.resolve(name) for name in subtree.ports}  # a literal: path/name
    if subtree.root is not None:
        inner = f"{path}/{subtree.root.label}"
        item.children = [_expand(subtree.root, tree, registry, inner, (*stack, subtree.name), inner_scope)]
    return item


def _definition(subtree: SubtreeDef, tree: TreeSpec, registry: Registry) -> _Item:
    """A subtree definition as a top-level item, for files that only define subtrees."""
    ports = {name: port.direction for name, port in subtree.ports.items()}
    item = _Item(subtree.name, "definition", None, ports, subtree.doc, category="definition")
    if subtree.root is not None:  # paths inside a definition are relative to an instance
        item.children = [_expand(subtree.root, tree, registry, subtree.root.label, (subtree.name,))]
    return item


def _top_items(tree: TreeSpec, registry: Registry) -> list[_Item]:
    """The root, expanded; or, for a file of subtrees only, each definition."""
    if tree.root is not None:
        return [_expand(tree.root, tree, registry, "/" + tree.root.label)]
    return [_definition(subtree, tree, registry) for subtree in tree.subtrees.values()]


# -- values as the YAML wrote them ---------------------------------------------------------------
_RESOLVER = yaml.resolver.Resolver()
_YAML_STR = "tag:yaml.org,2002:str"
# YAML's indicators, plus `=` and `<` so that `op="=="` does not read as `op===`
_QUOTE_FIRST = "?:,[]{}#&*!|>'\"%@`=<"


def _needs_quotes(text: str) -> bool:
    """Whether a string must be quoted to read back as that string (YAML's plain-scalar rules)."""
    if parse_ref(text) is not None:
        return False  # `{part}` is shown as written: it is how a tree file says "a key"
    if not text or text[0] in _QUOTE_FIRST or any(c.isspace() or c in "\"'" for c in text):
        return True
    return _RESOLVER.resolve(yaml.ScalarNode, text, (True, False)) != _YAML_STR


def _show(value: Any) -> str:
    """A port value as YAML's flow style writes it: ``0.2``, ``true``, ``[a, b]``, ``{x: 1}``."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, str):
        return json.dumps(value, ensure_ascii=False) if _needs_quotes(value) else value
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_show(k)}: {_show(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_show(v) for v in value) + "]"
    return repr(value) if isinstance(value, float) else str(value)


def _port_texts(item: _Item) -> list[str]:
    if item.kind == "definition":  # its ports by direction: `in=part,count out=done`
        return [
            f"{direction}=" + ",".join(n for n, d in item.params.items() if d == direction)
            for direction in ("in", "out")
            if direction in item.params.values()
        ]
    return [f"{name}={_show(value)}" for name, value in item.params.items()]


# -- text ---------------------------------------------------------------------------------------
def _line(item: _Item) -> str:
    parts = [item.type]
    if item.name is not None:
        parts.append(json.dumps(item.name, ensure_ascii=False))
    if item.kind == "subtree":
        parts.append("(subtree)")
    elif item.kind == "definition":
        parts.append("(subtree definition)")
    return " ".join(parts + _port_texts(item))


def _draw(item: _Item, prefix: str, lines: list[str]) -> None:
    for i, child in enumerate(item.children):
        last = i == len(item.children) - 1
        lines.append(prefix + ("└── " if last else "├── ") + _line(child))
        _draw(child, prefix + ("    " if last else "│   "), lines)


def to_text(tree: TreeSpec, registry: Registry | None = None) -> str:
    """The tree drawn for a terminal, one node per line, subtree instances expanded beneath them.

    >>> from orchestrator import load_tree_text
    >>> tree = load_tree_text("version: 1\\nname: t\\nroot: {retry: {attempts: 2, child: running}}")
    >>> print(to_text(tree), end="")
    t  (<string>)
    retry attempts=2
    └── running
    """
    registry = registry or Registry.default()
    lines = [f"{tree.name}  ({tree.file})"]
    for item in _top_items(tree, registry):
        lines.append(_line(item))
        _draw(item, "", lines)
    return "\n".join(lines) + "\n"


# -- JSON (the live monitor's tree) ----------------------------------------------------------------
def _item_json(item: _Item) -> dict[str, Any]:
    return {
        "path": item.path,
        "type": item.type,
        "kind": item.kind,
        "name": item.name,
        "ports": {} if item.kind == "definition" else {k: _show(v) for k, v in item.params.items()},
        "doc": item.doc,
        "category": item.category,
        "keys": item.keys,
        "children": [_item_json(child) for child in item.children],
    }


def to_json(tree: TreeSpec, registry: Registry | None = None) -> dict[str, Any]:
    """The tree as JSON-ready data, subtree instances expanded as in :func:`to_text`: each node
    with its ``path`` exactly as the event log writes it, so that a tool can colour the node a
    ``status`` event names (the live monitor does)::

        {"name": "demo", "file": "demo.yaml", "roots": [{"path": "/main", "type": "sequence",
         "kind": "composite", "name": "main", "ports": {}, "doc": "...", "category": "control",
         "keys": {}, "children": [...]}]}

    ``ports`` holds each port's value as the text view shows it (``{part}``, ``0.2``).
    ``category`` is the node's kind as BehaviorTree.CPP (and Groot2) tell them: ``action``,
    ``condition``, ``control``, ``decorator``, ``subtree`` (an instance); ``definition`` and
    ``unknown`` otherwise. ``keys`` holds, for each port that reads or writes the blackboard, the
    absolute key it does, resolved as the run resolves it (inside a subtree instance a key is
    scoped: ``/main/fetch/part``, or the key of the outside a port is remapped to); a key
    mapping's port maps each of its names to a key. A subtree instance's ``keys`` are those of its
    ports inside it (a literal port's value is written to its key as the instance starts). In a
    file of subtrees only, a definition's nodes' keys are relative to an instance.
    """
    registry = registry or Registry.default()
    roots = [_item_json(item) for item in _top_items(tree, registry)]
    return {"name": tree.name, "file": tree.file, "roots": roots}


# -- Graphviz -----------------------------------------------------------------------------------
_DOT_SHAPES = {
    "composite": 'shape=box, style="filled", fillcolor="#dbe8f7"',
    "decorator": 'shape=hexagon, style="filled", fillcolor="#fbefd5"',
    "leaf": 'shape=box, style="rounded,filled", fillcolor="#e3f4e1"',
    "subtree": 'shape=folder, style="dashed"',
    "definition": 'shape=folder, style="bold"',
    "unknown": 'shape=box, style="dotted"',
}


def _dot_string(text: str) -> str:
    """A DOT double-quoted string; newlines become ``\\n`` line breaks of a label."""
    escaped = text.replace("\\", "\\\\").replace('"', '\\"')
    return '"' + escaped.replace("\r\n", "\n").replace("\r", "\n").replace("\n", "\\n") + '"'


def to_dot(tree: TreeSpec, registry: Registry | None = None) -> str:
    """A Graphviz ``digraph`` of the tree: one graph node per tree node (subtrees expanded).

    Graph nodes are ``n0``, ``n1``, ... in depth-first order, so the ids of a file's nodes stay
    the same from one export to the next. Render with ``dot -Tsvg tree.dot -o tree.svg``.
    """
    registry = registry or Registry.default()
    title = f"{tree.name}  ({tree.file})"
    out = [
        f"digraph {_dot_string(tree.name)} {{",
        # ordering=out keeps children left to right in the order they run
        f'  graph [label={_dot_string(title)}, labelloc=t, rankdir=TB, ordering=out, fontname="Helvetica"];',
        '  node [fontname="Helvetica", fontsize=11];',
        "  edge [arrowsize=0.7];",
    ]
    edges: list[str] = []
    counter = 0

    def visit(item: _Item) -> None:
        nonlocal counter
        node_id = f"n{counter}"
        counter += 1
        lines = [item.type + (" (subtree)" if item.kind == "subtree" else "")]
        if item.name is not None:
            lines.append(item.name)
        lines += _port_texts(item)
        label = "\n".join(lines)
        attrs = f"label={_dot_string(label)}, {_DOT_SHAPES[item.kind]}"
        tooltip = "\n".join(t for t in (item.path, item.doc) if t)
        if tooltip:
            attrs += f", tooltip={_dot_string(tooltip)}"
        out.append(f"  {node_id} [{attrs}];")
        # the edge into an expanded subtree is dashed, like the instance's box
        style = " [style=dashed]" if item.kind == "subtree" else ""
        for child in item.children:
            edges.append(f"  {node_id} -> n{counter}{style};")  # the id visit() gives the child
            visit(child)

    for item in _top_items(tree, registry):
        visit(item)
    return "\n".join([*out, *edges, "}"]) + "\n"


# -- YAML ---------------------------------------------------------------------------------------
def _node_data(spec: NodeSpec, registry: Registry) -> Any:
    body: dict[str, Any] = {}
    if spec.name is not None:
        body["name"] = spec.name
    body.update(spec.params)
    if spec.children:
        node_type = registry.get(spec.type)
        one = node_type is not None and (node_type.kind == "decorator" or node_type.max_children == 1)
        if one and len(spec.children) == 1:
            body["child"] = _node_data(spec.children[0], registry)
        else:
            body["children"] = [_node_data(c, registry) for c in spec.children]
    return {spec.type: body} if body else spec.type


def _subtree_data(subtree: SubtreeDef, registry: Registry) -> dict[str, Any]:
    data: dict[str, Any] = {}
    if subtree.doc:
        data["doc"] = subtree.doc
    ports: dict[str, Any] = {}
    for port in subtree.ports.values():
        entry: dict[str, Any] = {}
        if port.direction != "in":
            entry["direction"] = port.direction
        if port.type is not object:
            entry["type"] = TYPE_NAMES[port.type]
        if port.default is not REQUIRED:
            entry["default"] = port.default
        if port.doc:
            entry["doc"] = port.doc
        ports[port.name] = entry or None
    if ports:
        data["ports"] = ports
    if subtree.root is not None:
        data["root"] = _node_data(subtree.root, registry)
    return data


def to_yaml(tree: TreeSpec, registry: Registry | None = None) -> str:
    """The tree as a YAML tree file (format version 1): what ``hrc convert FILE.xml --to yaml`` writes.

    Shorthands come out in their long form and included subtrees are written into the file, so
    the YAML reads back as the same tree (same nodes, ports and sections; same event log)::

        from hrc.orchestrator import load_tree
        from hrc.orchestrator.export import to_yaml

        print(to_yaml(load_tree("groot_tree.xml")))
    """
    registry = registry or Registry.default()
    data: dict[str, Any] = {"version": tree.version, "name": tree.name}
    if tree.description:
        data["description"] = tree.description
    if tree.scene is not None:
        data["scene"] = tree.scene
    data.update(tree.section_sources)
    if tree.blackboard:
        data["blackboard"] = dict(tree.blackboard)
    if tree.subtrees:
        data["subtrees"] = {name: _subtree_data(s, registry) for name, s in tree.subtrees.items()}
    if tree.root is not None:
        data["root"] = _node_data(tree.root, registry)
    head = f"# {tree.name}: converted by hrc from {Path(tree.file).name}\n"
    body = yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100, default_flow_style=None)
    return head + body
