"""The values of BehaviorTree.CPP XML as hrc reads and writes them: port texts, Script literals, queues.

A port's attribute text is read as the port's type (:func:`port_value`)::

    >>> loc = Location("t.xml", 3, 9)
    >>> port_value("{part}", None, loc), port_value("json:[1, 2]", None, loc), port_value("0.5", None, loc)
    ('{part}', [1, 2], 0.5)

The items of a ``LoopString`` / ``LoopInt`` / ``LoopDouble`` / ``LoopBool`` queue are BT.CPP's
text ``a;b;c`` (``convertFromString<SharedQueue<T>>`` splits it at each ``;``)::

    >>> queue_text(["base", "roof"], str), queue_text([1, 2], int), queue_text(["a;b"], str)
    ('base;roof', '1;2', None)
    >>> parse_queue("1;2", int, loc), parse_queue("", str, loc)
    ([1, 2], [])

Numbers are read with bounded digits (:data:`MAX_DIGITS`) and JSON with bounded nesting, as the
YAML reader bounds them.
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

import yaml

from hrc.errors import Diagnostic, Location, TreeError
from hrc.source import MAX_DEPTH, MAX_INT_BITS

from ..ports import Key, KeyMap, Port, parse_key, parse_ref
from .rules import JSON_PREFIX, reads_as_key

INT = re.compile(r"[+-]?[0-9]+")
_RESOLVER = yaml.resolver.Resolver()
_SCALAR_TAGS = {
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_SCRIPT_ITEM = re.compile(
    r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*:=\s*('[^']*'|true|false|[-+0-9.eE]+|[-+]?inf|nan)\s*(?:;|$)"
)
#: BT.CPP's texts of a boolean (``convertFromString<bool>``).
_BOOL_TEXTS = {"true": True, "True": True, "TRUE": True, "1": True, "false": False, "False": False}
_BOOL_TEXTS.update({"FALSE": False, "0": False})
#: The range of a C++ ``int``, which LoopInt's items are.
_INT_RANGE = (-(2**31), 2**31 - 1)

#: The longest number text read (Python converts at most 4300 digits; the YAML reader refuses the same).
MAX_DIGITS = 4000


def _too_large(text: str, loc: Location) -> TreeError:
    return TreeError(
        [
            Diagnostic(
                loc,
                f"number too large ({len(text)} characters)",
                "write a number of at most a few dozen digits",
            )
        ]
    )


def whole(text: str, loc: Location) -> int:
    """A whole number's text (``_INT``) as an int; one too long to convert is refused at ``loc``.

    >>> whole("-12", Location("t.xml", 3, 9))
    -12
    """
    if len(text) > MAX_DIGITS:
        raise _too_large(text, loc)
    return int(text)


def _depth(value: Any) -> int:
    """How deeply lists and mappings nest in a JSON value (0 for a scalar), without recursing."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, list | dict):
            deepest = max(deepest, depth + 1)
            stack.extend((child, depth + 1) for child in (item.values() if isinstance(item, dict) else item))
    return deepest


def json_value(text: str, loc: Location) -> Any:
    try:
        value = json.loads(text[len(JSON_PREFIX) :])
    except ValueError as exc:
        hint = "write JSON, e.g. json:[1, 2]"
        raise TreeError([Diagnostic(loc, f"bad JSON after 'json:' ({exc})", hint)]) from None
    except RecursionError:  # deeper than the interpreter's stack
        too_deep = True
    else:
        too_deep = _depth(value) > MAX_DEPTH  # as the YAML reader refuses
    if too_deep:
        message = f"the JSON after 'json:' nests deeper than {MAX_DEPTH} levels"
        raise TreeError([Diagnostic(loc, message, "no tree needs that: write the structure flatter")])
    return value


def scalar(text: str, loc: Location) -> Any:
    """``text`` as YAML reads a plain scalar: ``1`` an int, ``0.5`` a float, ``true`` a bool."""
    if _RESOLVER.resolve(yaml.ScalarNode, text, (True, False)) in _SCALAR_TAGS:
        if len(text) > MAX_DIGITS:
            raise _too_large(text, loc)
        value = yaml.safe_load(text)
        if isinstance(value, int) and value.bit_length() > MAX_INT_BITS:  # 0x... with no digit limit
            raise _too_large(text, loc)
        return value
    return text


def port_value(text: str, port: Port | None, loc: Location) -> Any:
    """The value a port's attribute text stands for, read as the port's type."""
    if port is not None and port.names_key:
        key = parse_key(text)
        return key if key else text
    if text.startswith(JSON_PREFIX):
        return json_value(text, loc)
    if parse_ref(text) is not None:
        return text
    kind = port.type if port is not None else object
    if kind in (str, Key, KeyMap):
        return text
    if kind is bool and text in ("true", "false", "True", "False", "TRUE", "FALSE", "1", "0"):
        return text in ("true", "True", "TRUE", "1")
    if kind in (int, float) and INT.fullmatch(text):
        return whole(text, loc)
    if kind is float:
        try:
            return float(text)
        except ValueError:
            return text
    return scalar(text, loc)


def typed_default(text: str, cpp_type: str | None, loc: Location) -> Any:
    """A port model's ``default`` text, read as its C++ ``type`` (``int``: an integer, ...)."""
    kinds = {"std::string": str, "int": int, "double": float, "bool": bool}
    port = Port("default", kinds.get(cpp_type or "", object))
    return port_value(text, port, loc)


def script_assignments(code: str, loc: Location) -> list[tuple[str, Any, Location]]:
    """The assignments of the starting blackboard's Script, ``key := literal; ...``, each located
    at ``loc`` (the ``code`` attribute); a text literal holding ``json:...`` is JSON.

    >>> [(k, v) for k, v, _ in script_assignments("parts := 'json:[\\"a\\"]'; n := 2", Location("t", 1, 1))]
    [('parts', ['a']), ('n', 2)]
    """
    items: list[tuple[str, Any, Location]] = []
    pos = 0
    while pos < len(code.rstrip()):
        found = _SCRIPT_ITEM.match(code, pos)
        if found is None:
            raise TreeError(
                [
                    Diagnostic(
                        loc,
                        f"the starting blackboard's Script has {code[pos:][:40]!r}, which is not"
                        " key := literal",
                        "write assignments of literals only: parts := 'json:[\"a\"]'; done := 0",
                    )
                ]
            )
        key, literal = found.group(1), found.group(2)
        if literal.startswith("'"):
            value: Any = literal[1:-1]
            if value.startswith(JSON_PREFIX):
                value = json_value(value, loc)
        else:
            value = scalar(literal, loc)
        items.append((key, value, loc))
        pos = found.end()
    return items


# -- BT.CPP's queues ----------------------------------------------------------------------------
def queue_item_type(items: list[Any]) -> type | None:
    """``str``, ``int``, ``float`` or ``bool`` when every item is of that one type (``str`` for no
    item): the type of BT.CPP's LoopNode that can pop them; None when no LoopNode can."""
    kinds = {bool if isinstance(i, bool) else type(i) for i in items}
    if not kinds:
        return str
    kind = kinds.pop()
    return kind if not kinds and kind in (str, int, float, bool) else None


def _item_text(item: Any, kind: type) -> str | None:
    if kind is bool:
        return "true" if item else "false"
    if kind is int:
        return str(item) if _INT_RANGE[0] <= item <= _INT_RANGE[1] else None
    if kind is float:
        return repr(item) if math.isfinite(item) else None
    return item if isinstance(item, str) and ";" not in item else None


def queue_text(items: list[Any], kind: type) -> str | None:
    """``items`` as the text BT.CPP's LoopNode of ``kind`` reads as them, or None when it has none:
    an item with a ``;``, an empty text last (BT.CPP drops it), or a text that would read back as
    something else (JSON, a ``{key}``)."""
    texts = [_item_text(item, kind) for item in items]
    if any(text is None for text in texts) or (texts and texts[-1] == ""):
        return None
    text = ";".join(t for t in texts if t is not None)
    if text.startswith(JSON_PREFIX) or reads_as_key(text):
        return None
    return text


def parse_queue(text: str, kind: type, loc: Location) -> Any:
    """The items of the queue text ``text`` of a LoopNode of ``kind``, split as BT.CPP splits it
    (no item for an empty text, none for a trailing ``;``); ``json:...`` is JSON."""
    if text.startswith(JSON_PREFIX):
        return json_value(text, loc)
    parts = text.split(";")
    if parts[-1] == "":
        parts.pop()
    if kind is str:
        return parts
    items: list[Any] = []
    for part in parts:
        if len(part) > MAX_DIGITS and kind is not bool:
            raise _too_large(part, loc)
        if kind is bool and part in _BOOL_TEXTS:
            items.append(_BOOL_TEXTS[part])
        elif kind is int and INT.fullmatch(part):
            items.append(whole(part, loc))
        elif kind is float and (number := _float(part)) is not None:
            items.append(number)
        else:
            name = {bool: "a boolean", int: "a whole number", float: "a number"}[kind]
            hint = "write the items separated by ';', e.g. 1;2;3"
            raise TreeError([Diagnostic(loc, f"queue item {part[:40]!r} is not {name}", hint)])
    return items


def _float(text: str) -> float | None:
    try:
        value = float(text)
    except ValueError:
        return None
    return value if math.isfinite(value) else None
