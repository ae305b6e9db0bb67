"""Leaves that work on a list held by a blackboard key: ``append``, ``remove``, ``pop``, ``contains``,
``length``. ``append`` adds to the end; the others take out, look and count::

    - append: {key: handed_over, value: "{part}"}     # an empty list first when the key holds none
    - remove: {key: parts_left, value: "{part}"}      # its first occurrence; fails (not_found) if absent
    - pop: {key: parts_left, value: next_part}        # the front item; fails (empty) on an empty list
    - contains: {key: parts_left, value: heater}      # a condition: succeeds when the item is there
    - length: {key: parts_left, count: n_left}        # writes the number of items, an integer

A key that holds no value holds an empty list; a key that holds anything but a
list fails the node with reason ``not_a_list``. A list is never changed in place: the key gets a new
list, so another key that was given the same list (``set: {key: b, value: "{a}"}``) keeps it.
"""

from __future__ import annotations

from typing import Any

from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Node
from ..ports import REQUIRED, Input, Key, Output, Port
from ..registry import builtin
from .loops import EMPTY

#: ``remove``'s failure reason when the list does not hold the item.
NOT_FOUND = FailureReason.NOT_FOUND


class _ListNode(Node):
    """A node whose ``key`` port names a list."""

    def items(self) -> tuple[str, list[Any] | None]:
        """The key, and its list (empty for a key with no value; None, failing, for another value)."""
        key = self.key("key") or ""
        current = self.context.blackboard.data.get(key)
        if current is None:
            return key, []
        if not isinstance(current, list | tuple):
            self.fail(FailureReason.NOT_A_LIST, f"{key} holds {current!r}, not a list")
            return key, None
        return key, list(current)


@builtin
class Append(_ListNode):
    """Append a value to the list held by a blackboard key (an empty list when it holds none)."""

    type_name = "append"
    ports = (
        Port("key", Key, REQUIRED, "the key of the list", "out"),
        Input("value", object, doc="the value to append (a literal or a {key})", names_as="key"),
    )

    def update(self) -> Status:
        key, items = self.items()
        if items is None:
            return Status.FAILURE
        items.append(self.input("value"))
        self.context.blackboard.data[key] = items
        self.feedback_message = f"{key} has {len(items)} items"
        return Status.SUCCESS


@builtin
class Remove(_ListNode):
    """Remove the first occurrence of an item from a list; fail (``not_found``) when it has none.

    The list is left as it was when the item is missing: wrap the node in ``force_success`` where a
    missing item is fine.
    """

    type_name = "remove"
    ports = (
        Port("key", Key, REQUIRED, "the key of the list", "out"),
        Input("value", object, doc="the item to remove (a literal or a {key})", names_as="key"),
    )

    def update(self) -> Status:
        key, items = self.items()
        if items is None:
            return Status.FAILURE
        value = self.input("value")
        if value not in items:
            return self.fail(NOT_FOUND, f"{key} does not hold {value!r}")
        items.remove(value)
        self.context.blackboard.data[key] = items
        self.feedback_message = f"{key} has {len(items)} items"
        return Status.SUCCESS


@builtin
class Pop(_ListNode):
    """Take the front item off a list, writing it to ``value``; fail (``empty``) when the list is empty."""

    type_name = "pop"
    ports = (
        Port("key", Key, REQUIRED, "the key of the list", "out", names_as="value"),
        Output("value", "the key that receives the item taken"),
    )

    def update(self) -> Status:
        key, items = self.items()
        if items is None:
            return Status.FAILURE
        if not items:
            return self.fail(EMPTY, f"{key} is empty")
        item = items.pop(0)
        self.context.blackboard.data[key] = items
        self.output("value", item)
        self.feedback_message = f"took {item!r}; {key} has {len(items)} items"
        return Status.SUCCESS


@builtin
class Contains(_ListNode):
    """Succeed when a list holds an item, fail otherwise (reason ``condition``): a condition."""

    type_name = "contains"
    ports = (
        Input("key", Key, doc="the key of the list"),
        Input("value", object, doc="the item to look for (a literal or a {key})", names_as="key"),
    )

    def update(self) -> Status:
        key, items = self.items()
        if items is None:
            return Status.FAILURE
        value = self.input("value")
        if value in items:
            self.feedback_message = f"{key} holds {value!r}"
            return Status.SUCCESS
        return self.fail(FailureReason.CONDITION, f"{key} does not hold {value!r}")


@builtin
class Length(_ListNode):
    """Write the number of items of a list (an integer; 0 for a key with no value) to ``count``."""

    type_name = "length"
    ports = (
        Input("key", Key, doc="the key of the list"),
        Port("count", Key, REQUIRED, "the key that receives the number of items", "out"),
    )

    def update(self) -> Status:
        key, items = self.items()
        if items is None:
            return Status.FAILURE
        self.output("count", len(items))
        self.feedback_message = f"{key} has {len(items)} items"
        return Status.SUCCESS


__all__ = ["NOT_FOUND", "Append", "Contains", "Length", "Pop", "Remove"]
