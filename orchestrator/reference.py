"""The node reference: every node type of a registry with all its ports, as a Markdown page.

``docs/nodes.md`` is this page for the node types hrc ships (the core's and the package's own
entry points); a test regenerates it and fails when the file differs, so that no port goes
undocumented::

    from hrc.orchestrator import Registry
    from hrc.orchestrator.reference import node_reference, shipped

    text = node_reference(shipped(Registry.default()))   # what docs/nodes.md holds

``hrc list`` prints the same from the command line (``--json`` as data).
"""

from __future__ import annotations

import json
from typing import Any

from .ports import Port
from .registry import NodeType, Registry

#: The distribution whose entry points are shipped node types (not a plug-in's).
DISTRIBUTION = "hrc-orchestrator"
_KIND_TITLES = (("composite", "Composites"), ("decorator", "Decorators"), ("leaf", "Leaves"))


def shipped(registry: Registry) -> list[NodeType]:
    """The node types of ``registry`` that hrc ships (built in, or from its own entry points)."""
    return [t for t in registry if t.source == "builtin" or t.source.split(" ", 1)[0] == DISTRIBUTION]


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def _value(value: Any) -> str:
    return "`" + _cell(json.dumps(value, ensure_ascii=False, default=str)) + "`"


def _port_row(port: Port) -> str:
    default = "required" if port.required else _value(port.default)
    extra = []
    if port.choices is not None:
        extra.append("one of " + ", ".join(_value(c) for c in port.choices))
    if port.minimum is not None:
        extra.append(f"at least {port.minimum:g}")
    if port.names is not None:
        extra.append(f"a {port.names} of the scene")
    if port.static:
        extra.append("literal only, no `{key}`")
    doc = _cell(port.doc) + (f" ({'; '.join(extra)})" if extra else "")
    return f"| `{port.name}` | {port.direction} | {port.type_name} | {default} | {doc} |"


def _section(node_type: NodeType) -> list[str]:
    lines = [f"### `{node_type.name}`", "", _cell(node_type.doc) or "(no description)", ""]
    if node_type.ports:
        lines += ["| port | direction | type | default | what it is |", "|---|---|---|---|---|"]
        lines += [_port_row(port) for port in node_type.ports]
    else:
        lines.append("No ports.")
    lines.append("")
    return lines


def node_reference(node_types: list[NodeType]) -> str:
    """The Markdown page of ``node_types``, by kind and then by name (see the module docstring)."""
    lines = [
        "# Node reference",
        "",
        "Every node type hrc ships, with all its ports: generated from the registry by",
        "`hrc.orchestrator.reference.node_reference` (`tests/test_node_reference.py` fails when this",
        "page and the registry differ; `HRC_SAVE_DOCS=1 pytest tests/test_node_reference.py` rewrites",
        "it). How a tree file uses them: [tree-format.md](tree-format.md); the skills' motion and",
        "measurements: [skills.md](skills.md). `in` ports are read (a literal, or a `{key}` of the",
        "blackboard); `out` ports name the key they write.",
        "",
    ]
    for kind, title in _KIND_TITLES:
        of_kind = sorted((t for t in node_types if t.kind == kind), key=lambda t: t.name)
        if not of_kind:
            continue
        lines += [f"## {title}", ""]
        lines += [", ".join(f"[`{t.name}`](#{t.name})" for t in of_kind), ""]
        for node_type in of_kind:
            lines += _section(node_type)
    return "\n".join(lines).rstrip() + "\n"
