"""Typed ports: what a node type reads and writes.

Every node type declares its ports. In a tree file a port's value is either a literal or a
``{key}`` reference to the blackboard (as in BehaviorTree.CPP); an output port names the key it
writes. ::

    class Beep(Node):
        type_name = "beep"
        ports = (
            Input("times", int, default=1, doc="how many beeps", minimum=1),
            Output("done", doc="set to true once the beeps are out"),
        )

In YAML: ``- beep: {times: "{n}", done: beeped}``.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Any

from hrc.errors import is_finite, nonfinite


class _Required:
    def __repr__(self) -> str:
        return "REQUIRED"


REQUIRED: Any = _Required()
"""Default of a port that the tree file must set."""


class Key(str):
    """Port type of a port whose value names a blackboard key (``count`` or ``{count}``)."""


class KeyMap(dict):
    """Port type of a mapping from names to blackboard keys (``{emotion: "{emotion}"}``), read as a whole."""


KEY_PATTERN = r"[A-Za-z_][A-Za-z0-9_.]*"
_KEY = re.compile(KEY_PATTERN)
_REF = re.compile(r"\{(.*)\}")

TYPE_NAMES: dict[Any, str] = {
    str: "string",
    int: "integer",
    float: "number",
    bool: "boolean",
    list: "list",
    dict: "mapping",
    object: "any",
    Key: "key",
    KeyMap: "key mapping",
}


@dataclass(frozen=True)
class Port:
    """A declared port of a node type.

    ``direction`` is ``"in"`` or ``"out"``. ``static`` ports take literals only (they shape the
    tree, like a composite's ``memory``). ``choices`` restricts the allowed literal values.
    ``names`` says what kind of scene name a literal is (``"part"``, ``"place"``, ``"frame"`` or
    ``"camera"``; of a list, its items; of a mapping, its keys): the validator checks it against
    the tree's scene. ``keywords`` are literals with a meaning of their own that are not scene
    names (``move_to``'s ``home``, ``place``'s ``start``).

    Two fields say how scene names flow through the blackboard, so that a literal that reaches a
    scene-name port through a key is checked where it is written (:mod:`.scene_check`).
    ``names_as`` names the key-naming port whose key holds what this port's value is: the value
    is written to it (``set``'s and ``append``'s ``value`` to ``key``, ``for_each``'s ``items`` to
    ``as``, ``loop``'s ``queue`` to ``value``), taken from it (``pop``'s ``key`` to ``value``; on a
    port that names a key, its key holds the same) or compared with its items (``remove``'s and
    ``contains``'s ``value``). A literal is checked as whatever reads that key takes, and a
    ``{key}`` value's key holds the same. ``child_names``, on a port that names a key, says that
    the key receives the name of one of the node's children (``choose``'s ``decision``): each
    child's name is checked as whatever reads that key takes.
    """

    name: str
    type: Any = object
    default: Any = REQUIRED
    doc: str = ""
    direction: str = "in"
    choices: tuple[Any, ...] | None = None
    minimum: float | None = None
    static: bool = False
    names: str | None = None
    keywords: tuple[str, ...] = ()
    names_as: str | None = None
    child_names: bool = False

    @property
    def required(self) -> bool:
        return self.default is REQUIRED

    @property
    def type_name(self) -> str:
        return TYPE_NAMES.get(self.type, getattr(self.type, "__name__", str(self.type)))

    @property
    def names_key(self) -> bool:
        """True when the value names a blackboard key (outputs, and inputs of type Key)."""
        return self.direction == "out" or self.type is Key

    def check_literal(self, value: Any) -> str | None:
        """Return why ``value`` is not acceptable as a literal for this port, or None."""
        if self.names_key:
            return None if isinstance(value, str) and parse_key(value) else "expected a key name like 'part'"
        bad = nonfinite(value)
        if bad is not None:
            return f"expected a finite number, got {bad}"
        if not type_matches(self.type, value):
            return f"expected {self.type_name}, got {describe(value)}"
        if self.choices is not None and value not in self.choices:
            return "expected one of " + ", ".join(repr(c) for c in self.choices)
        if self.minimum is not None and isinstance(value, int | float) and value < self.minimum:
            return f"expected a value >= {self.minimum}"
        return None

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description, as printed by ``hrc list --json``."""
        out: dict[str, Any] = {"name": self.name, "type": self.type_name, "direction": self.direction}
        out["required"] = self.required
        if not self.required:
            out["default"] = self.default
        if self.choices is not None:
            out["choices"] = list(self.choices)
        if self.minimum is not None:
            out["minimum"] = self.minimum
        if self.static:
            out["static"] = True
        if self.names is not None:
            out["names"] = self.names
        out["doc"] = self.doc
        return out


def Input(
    name: str,
    type: Any = object,
    default: Any = REQUIRED,
    doc: str = "",
    *,
    choices: tuple[Any, ...] | None = None,
    minimum: float | None = None,
    static: bool = False,
    names: str | None = None,
    keywords: tuple[str, ...] = (),
    names_as: str | None = None,
) -> Port:
    """Declare an input port (``names``: the kind of scene name its literal is; see :class:`Port`)."""
    return Port(name, type, default, doc, "in", choices, minimum, static, names, keywords, names_as)


def Output(name: str, doc: str = "", default: Any = None) -> Port:
    """Declare an output port: its value names the blackboard key it writes (optional by default)."""
    return Port(name, Key, default, doc, "out")


def type_matches(expected: Any, value: Any) -> bool:
    """Whether ``value`` fits the port type ``expected`` (an int is a float; a bool is not an int)."""
    if expected is object:
        return True
    if expected is float:
        return isinstance(value, int | float) and not isinstance(value, bool) and is_finite(value)
    if expected is int:
        return isinstance(value, int) and not isinstance(value, bool) and is_finite(value)
    if expected is Key:
        return isinstance(value, str)
    if expected is KeyMap:
        return isinstance(value, dict) and all(isinstance(v, str) and parse_key(v) for v in value.values())
    return isinstance(value, expected)


def describe(value: Any) -> str:
    """A short description of a value for error messages: ``string 'abc'``, ``integer 3``."""
    if value is None:
        return "null"
    kind = TYPE_NAMES.get(type(value), type(value).__name__)
    text = repr(value)
    if len(text) > 40:
        text = text[:37] + "..."
    return f"{kind} {text}"


def parse_ref(value: Any) -> str | None:
    """The key of a ``{key}`` reference, ``""`` for a malformed one, or None for no reference.

    >>> parse_ref("{part}"), parse_ref("{ part }"), parse_ref("part")
    ('part', '', None)
    """
    if not isinstance(value, str):
        return None
    match = _REF.fullmatch(value)
    if match is None:
        return None
    inner = match.group(1)
    return inner if _KEY.fullmatch(inner) else ""


def parse_key(value: str) -> str | None:
    """A key name written bare (``part``) or braced (``{part}``); None when malformed."""
    ref = parse_ref(value)
    if ref is not None:
        return ref or None
    return value if _KEY.fullmatch(value) else None
