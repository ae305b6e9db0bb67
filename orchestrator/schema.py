"""A JSON Schema of tree files, generated from the node registry, for editors.

With the schema saved to a file, yaml-language-server (the YAML extension of VS Code and of
other editors) completes node types and their ports, shows their docs on hover and marks
unknown ports, missing children and literals of the wrong type as you type::

    from pathlib import Path
    from hrc.orchestrator.schema import schema_json

    Path("hrc-tree.schema.json").write_text(schema_json())   # built-ins and installed plug-ins

then point the editor at it, from the first line of a tree file::

    # yaml-language-server: $schema=../hrc-tree.schema.json

The schema checks what can be seen in one file without running anything; loading the tree
(:func:`~hrc.orchestrator.treefile.load_tree`) remains the full check: keys read but never written,
the ports of subtree instances, a ``parallel``'s ``success`` against its number of children.
"""

from __future__ import annotations

import json
from typing import Any
from urllib.parse import quote

from .ports import KEY_PATTERN, TYPE_NAMES, Key, Port
from .registry import NodeType, Registry
from .spec import SUPPORTED_VERSIONS
from .treefile import tree_keys

__all__ = ["SCHEMA_DRAFT", "schema_json", "tree_schema"]

SCHEMA_DRAFT = "http://json-schema.org/draft-07/schema#"

_KEY_NAME = f"^{KEY_PATTERN}$"
_KEY_REF = rf"^\{{{KEY_PATTERN}\}}$"
_KEY_BARE_OR_BRACED = rf"^(?:{KEY_PATTERN}|\{{{KEY_PATTERN}\}})$"
_BRACED = r"^\{.*\}$"  # what the loader reads as a reference, well-formed or not
_IDENTIFIER = "^[A-Za-z_][A-Za-z0-9_]*$"  # a subtree name: a key without dots

_JSON_TYPES = {str: "string", int: "integer", float: "number", bool: "boolean", list: "array", dict: "object"}
_SCALARS = ["string", "number", "boolean"]

# Literals that a registry `check` accepts, where the port's type alone says too little.
_LITERALS: dict[tuple[str, str], dict[str, Any]] = {
    ("parallel", "success"): {"anyOf": [{"enum": ["all", "one"]}, {"type": "integer", "minimum": 1}]},
}


def _ref(name: str) -> dict[str, str]:
    """A ``$ref`` to ``#/definitions/name`` (a JSON pointer in a URI fragment, escaped as such)."""
    pointer = name.replace("~", "~0").replace("/", "~1")
    return {"$ref": "#/definitions/" + quote(pointer, safe="~!$&'()*+,;=:@.-_")}


def _type_def(name: str) -> str:
    return f"node.{name}"


def _jsonable(value: Any) -> bool:
    try:
        json.dumps(value)
    except (TypeError, ValueError):
        return False
    return True


def _not_braced(schema: dict[str, Any]) -> dict[str, Any]:
    """``schema`` but for a string in braces: that is a reference, not a literal."""
    return {**schema, "not": {"type": "string", "pattern": _BRACED}}


def _literal_schema(node_type: NodeType, port: Port) -> dict[str, Any]:
    special = _LITERALS.get((node_type.name, port.name))
    if special is not None:
        return dict(special)
    schema: dict[str, Any] = {}
    if port.choices is not None and _jsonable(list(port.choices)):
        schema["enum"] = list(port.choices)
    elif port.type in _JSON_TYPES:
        schema["type"] = _JSON_TYPES[port.type]
    if port.minimum is not None:
        schema["minimum"] = port.minimum  # JSON Schema applies it to numbers only, as check_literal does
    if "enum" not in schema and port.type in (str, object):
        schema = _not_braced(schema)
    return schema


def _port_description(port: Port) -> str:
    details = [port.type_name]
    if port.direction == "out":
        details.append("output: the key it writes")
    elif port.type is Key:
        details.append("the key it reads")
    if port.static:
        details.append("a literal")
    if port.required:
        details.append("required")
    text = f"({', '.join(details)})"
    return f"{port.doc} {text}" if port.doc else text


def _port_schema(node_type: NodeType, port: Port) -> dict[str, Any]:
    schema: dict[str, Any] = {"description": _port_description(port)}
    if not port.required and _jsonable(port.default):
        schema["default"] = port.default
    if port.names_key:
        schema.update(type="string", pattern=_KEY_BARE_OR_BRACED)
    elif port.static:
        schema.update(_literal_schema(node_type, port))
    else:
        schema["anyOf"] = [_literal_schema(node_type, port), _ref("key_ref")]
    return schema


def _shorthand_port(node_type: NodeType) -> Port | None:
    """The port a bare value sets (``wait: 0.5``), as validation's apply_shorthand picks it."""
    candidates = [p for p in node_type.ports if p.required] or list(node_type.ports)
    return candidates[0] if len(candidates) == 1 else None


def _node_type_schema(node_type: NodeType) -> dict[str, Any]:
    """``{type: body}``, with the body forms the node type's kind allows."""
    properties: dict[str, Any] = {"name": _ref("name")}
    properties.update((p.name, _port_schema(node_type, p)) for p in node_type.ports)
    required = [p.name for p in node_type.ports if p.required]
    mapping: dict[str, Any] = {"type": "object", "properties": properties, "additionalProperties": False}
    forms: list[dict[str, Any]] = []
    if node_type.kind == "leaf":
        if not required:
            forms.append({"type": "null"})
        forms.append(mapping)
        port = _shorthand_port(node_type)
        if port is not None:  # a bare scalar is the value of the one port; a list or mapping is not
            forms.append({"allOf": [{"type": _SCALARS}, _port_schema(node_type, port)]})
    elif node_type.kind == "decorator" or node_type.max_children == 1:  # one `child:`
        properties["child"] = {"description": "the node it decorates", **_ref("node")}
        required.insert(0, "child")
        forms.append(mapping)
    else:
        children = {"type": "array", "items": _ref("node"), "minItems": 1}
        properties["children"] = {"description": "the child nodes, in order", **children}
        if not required:  # the list form `sequence: [a, b]` sets no ports
            forms.append(children)
        required.insert(0, "children")
        forms.append(mapping)
    if required:
        mapping["required"] = required
    body = forms[0] if len(forms) == 1 else {"anyOf": forms}
    return {
        "title": f"{node_type.name} ({node_type.kind})",
        "description": node_type.doc,
        "type": "object",
        "properties": {node_type.name: {"description": node_type.doc, **body}},
        "required": [node_type.name],
        "additionalProperties": False,
    }


def _core_sections() -> dict[str, dict[str, Any]]:
    """The keys the core reads itself; registered sections bring their own (``Section.schema``)."""
    text = {"type": ["string", "null"]}
    versions = list(SUPPORTED_VERSIONS)
    return {
        "version": {
            "description": "the tree format version",
            **({"const": versions[0]} if len(versions) == 1 else {"enum": versions}),
        },
        "name": {"description": "the tree's name (default: the file name)", **text},
        "description": {"description": "what the tree does", **text},
        "scene": {"description": "the scene the tree runs in", **text},
        "blackboard": {
            "description": "initial values of blackboard keys",
            "type": ["object", "null"],
            "propertyNames": {"pattern": _KEY_NAME},
        },
        "include": {
            "description": "files whose subtrees this file uses, relative to it",
            "anyOf": [
                {"type": "string", "minLength": 1},
                {"type": "array", "items": {"type": "string", "minLength": 1}},
                {"type": "null"},
            ],
        },
        "subtrees": {
            "description": "subtrees defined once and instantiated by name",
            "type": ["object", "null"],
            "propertyNames": _ref("subtree_name"),
            "additionalProperties": _ref("subtree"),
        },
        "root": {"description": "the root node of the tree", **_ref("node")},
    }


def _common_definitions(registry: Registry) -> dict[str, Any]:
    type_names = registry.names()
    bare = [t.name for t in registry if t.kind == "leaf" and not any(p.required for p in t.ports)]
    port_types = [name for t, name in TYPE_NAMES.items() if t is not Key]
    malformed_ref = {"type": "string", "pattern": _BRACED, "not": {"pattern": _KEY_REF}}
    return {
        "name": {
            "description": "the node's name in paths, logs and reports (default: its type)",
            "type": "string",
            "pattern": "^[^/#]+$",
        },
        "key_ref": {
            "description": "a blackboard key, read when the node runs",
            "type": "string",
            "pattern": _KEY_REF,
        },
        "subtree_name": {
            "description": "the name of a subtree (not the name of a node type)",
            "type": "string",
            "pattern": _IDENTIFIER,
            "not": {"enum": type_names},
        },
        "node_string": {
            "description": "a node type with no ports set, or a subtree instance",
            "anyOf": [{"enum": bare}, _ref("subtree_name")],
        },
        "subtree_instance": {
            "description": "an instance of a subtree defined under 'subtrees:', with its ports",
            "type": "object",
            "minProperties": 1,
            "maxProperties": 1,
            "propertyNames": _ref("subtree_name"),
            "additionalProperties": {
                "anyOf": [
                    {"type": "null"},
                    {
                        "type": "object",
                        "properties": {"name": _ref("name")},
                        "propertyNames": {"not": {"enum": ["child", "children"]}},
                        # a port's value: a literal, a {key} or (for an output) a key name
                        "additionalProperties": {"not": malformed_ref},
                    },
                ]
            },
        },
        "subtree": {
            "description": "a subtree definition: its ports and its root node",
            "type": "object",
            "properties": {
                "doc": {"description": "what the subtree does", "type": "string"},
                "ports": {
                    "description": "the subtree's ports; inside it they are keys of its own blackboard",
                    "type": ["object", "null"],
                    "propertyNames": {"pattern": _KEY_NAME},
                    "additionalProperties": _ref("subtree_port"),
                },
                "root": {"description": "the subtree's root node", **_ref("node")},
            },
            "required": ["root"],
            "additionalProperties": False,
        },
        "subtree_port": {
            "description": "a port of a subtree: an input (required unless it has a default) or an output",
            "type": ["object", "null"],
            "properties": {
                "doc": {"description": "what the port is for", "type": "string"},
                "default": {"description": "the value of an input the instance does not set"},
                "direction": {"enum": ["in", "out"], "default": "in"},
                "type": {
                    "description": "the type of the port's values",
                    "enum": port_types,
                    "default": "any",
                },
            },
            "additionalProperties": False,
            # an output has no default: the instance names the key it writes
            "if": {
                "type": "object",
                "properties": {"direction": {"const": "out"}},
                "required": ["direction"],
            },
            "then": {"not": {"required": ["default"]}},
        },
    }


def tree_schema(registry: Registry | None = None) -> dict[str, Any]:
    """The JSON Schema (draft-07) of tree files whose node types are those of ``registry``.

    >>> schema = tree_schema()
    >>> schema["definitions"]["node.wait"]["properties"]["wait"]["description"]
    'Stay RUNNING for ``seconds`` of simulated time, then succeed.'
    """
    registry = registry or Registry.default()
    definitions = _common_definitions(registry)
    types = list(registry)
    for node_type in types:
        definitions[_type_def(node_type.name)] = _node_type_schema(node_type)
    definitions["node"] = {
        "description": "a node: a node type with its ports and children, or a subtree instance",
        "anyOf": [
            *(_ref(_type_def(t.name)) for t in types),
            _ref("subtree_instance"),
            _ref("node_string"),
        ],
    }
    core = _core_sections()
    sections: dict[str, Any] = {}
    for key in tree_keys(registry):
        section = registry.section(key)
        sections[key] = section.schema() if section is not None else core[key]
    return {
        "$schema": SCHEMA_DRAFT,
        "title": "hrc tree file",
        "description": "A behaviour tree for hrc-orchestrator (tree format version 1).",
        "type": "object",
        "properties": sections,
        "required": ["version"],
        "additionalProperties": False,
        "definitions": definitions,
    }


def schema_json(registry: Registry | None = None) -> str:
    """:func:`tree_schema` as indented JSON, ready to save as ``hrc-tree.schema.json``."""
    return json.dumps(tree_schema(registry), indent=2, ensure_ascii=False)
