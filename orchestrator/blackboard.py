"""The blackboard of one run: a flat dictionary of keys to values.

Each run owns its blackboard (py_trees' global blackboard would leak values between trees run in
one process, e.g. in a user's test suite). Keys are resolved when the tree is built: a key
``part`` used inside a subtree instance ``/main/fetch`` becomes ``/main/fetch/part`` unless the
instance remaps it to a key of its parent, so no lookup at tick time walks a scope chain.

>>> bb = Blackboard({"count": 0})
>>> bb.set("count", 1); bb.get("count")
1
"""

from __future__ import annotations

from typing import Any


class MissingKey(KeyError):
    """A blackboard key was read before anything wrote it."""


class Blackboard:
    """Keys to values for one episode of one run."""

    __slots__ = ("data",)

    def __init__(self, initial: dict[str, Any] | None = None):
        self.data: dict[str, Any] = dict(initial or {})

    def get(self, key: str) -> Any:
        """The value of ``key``; raises :class:`MissingKey` when it has none."""
        try:
            return self.data[key]
        except KeyError:
            raise MissingKey(key) from None

    def has(self, key: str) -> bool:
        """Whether ``key`` holds a value other than None."""
        return self.data.get(key) is not None

    def set(self, key: str, value: Any) -> None:
        """Write ``value`` to ``key``."""
        self.data[key] = value

    def snapshot(self) -> dict[str, Any]:
        """A shallow copy of all keys, for reports and tests."""
        return dict(self.data)
