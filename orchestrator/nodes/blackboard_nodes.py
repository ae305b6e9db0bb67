"""Leaves that work on the blackboard: ``set``, ``stamp``, ``check`` and ``wait_for`` (the list
nodes, ``append`` among them, are in :mod:`.lists`).

::

    - set: {key: attempts, value: 0}
    - stamp: {key: started_at}                 # the simulated time now (s)
    - check: {key: part, op: "in", value: [bolt, nut]}
    - wait_for: {key: person_ready}            # until the key holds a value
    - wait_for: {key: count, op: ">=", value: 3}

The other list nodes (``remove``, ``pop``, ``contains``, ``length``) are in :mod:`.lists`.
"""

from __future__ import annotations

from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Node
from ..ports import REQUIRED, Input, Key, Port
from ..registry import builtin
from .compare import condition_ports, evaluate


@builtin
class SetValue(Node):
    """Write a value (a literal or a copy of another key) to a blackboard key."""

    type_name = "set"
    ports = (
        Port("key", Key, REQUIRED, "the key to write", "out"),
        Input("value", object, doc="the value to write (a literal or a {key} to copy)", names_as="key"),
    )

    def update(self) -> Status:
        value = self.input("value")
        self.output("key", value)
        self.feedback_message = f"{self.key('key')} = {value!r}"
        return Status.SUCCESS


@builtin
class Stamp(Node):
    """Write the simulated time now (s) to a blackboard key (when something began, say)."""

    type_name = "stamp"
    ports = (Port("key", Key, REQUIRED, "the key that receives the time", "out"),)

    def update(self) -> Status:
        now = round(self.now, 9)
        self.output("key", now)
        self.feedback_message = f"{self.key('key')} = {now:g} s"
        return Status.SUCCESS


@builtin
class Check(Node):
    """Succeed when a condition on a blackboard key holds, fail otherwise (reason ``condition``)."""

    type_name = "check"
    ports = condition_ports("==")

    def update(self) -> Status:
        key, op, value = self.key("key") or "", self.input("op"), self.input("value")
        if evaluate(key, op, value, self.context.blackboard, self.path):
            self.feedback_message = f"{key} {op}" + ("" if op == "exists" else f" {value!r}")
            return Status.SUCCESS
        actual = self.context.blackboard.data.get(key)
        return self.fail(FailureReason.CONDITION, f"{key} is {actual!r}, not {op} {value!r}")


@builtin
class WaitFor(Node):
    """Stay RUNNING until a condition on a blackboard key holds (by default: until it has a value)."""

    type_name = "wait_for"
    ports = condition_ports("exists")

    def update(self) -> Status:
        key, op, value = self.key("key") or "", self.input("op"), self.input("value")
        if evaluate(key, op, value, self.context.blackboard, self.path):
            self.feedback_message = f"{key} {op}" + ("" if op == "exists" else f" {value!r}")
            return Status.SUCCESS
        self.feedback_message = f"waiting until {key} {op}" + ("" if op == "exists" else f" {value!r}")
        return Status.RUNNING


__all__ = ["Check", "SetValue", "Stamp", "WaitFor"]
