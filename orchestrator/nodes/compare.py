"""Comparisons of a blackboard value, shared by ``check``, ``guard`` and ``wait_for``.

=========  ==========================================
op         true when
=========  ==========================================
exists     the key holds a value (not null)
==, !=     the value equals / differs from ``value``
<, <=, ..  ordered comparison with ``value``
in         the value is one of ``value`` (a list)
not in     the value is none of ``value``
=========  ==========================================
"""

from __future__ import annotations

import operator
from collections.abc import Callable
from typing import Any

from ..blackboard import Blackboard
from ..node import PortError
from ..ports import Input, Key, Port

OPS: dict[str, Callable[[Any, Any], bool]] = {
    "exists": lambda a, b: a is not None,
    "==": operator.eq,
    "!=": operator.ne,
    "<": operator.lt,
    "<=": operator.le,
    ">": operator.gt,
    ">=": operator.ge,
    "in": lambda a, b: a in b,
    "not in": lambda a, b: a not in b,
}


def condition_ports(default_op: str) -> tuple[Port, ...]:
    """The three ports of a condition on a blackboard key."""
    return (
        Input("key", Key, doc="the blackboard key to look at"),
        Input("op", str, default_op, "comparison: " + ", ".join(OPS), choices=tuple(OPS), static=True),
        # names_as: a scene name compared with a key that holds scene names is checked as one
        Input("value", object, None, "the value to compare with (a literal or a {key})", names_as="key"),
    )


def evaluate(key: str, op: str, expected: Any, blackboard: Blackboard, where: str) -> bool:
    """Evaluate ``blackboard[key] op expected``; a missing key only satisfies nothing."""
    actual = blackboard.data.get(key)
    if op == "exists":
        return actual is not None
    if actual is None:
        return False
    try:
        return bool(OPS[op](actual, expected))
    except TypeError as exc:
        raise PortError(
            f"{where}: cannot compare key '{key}' ({actual!r}) {op} {expected!r}: {exc}"
        ) from None
