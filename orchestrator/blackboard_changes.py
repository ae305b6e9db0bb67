"""What changed on a blackboard since the last look: the ``blackboard_set`` events of a run.

While a run records events (a log is open, or the live monitor listens), the runner looks at the
blackboard after every tick and writes what changed as one event, so that a replay can show the
blackboard as it was at any event — the episode's ``episode_start`` carries the initial values,
each ``blackboard_set`` the keys written since (``set``) and the keys gone (``unset``)::

    changes = BlackboardChanges({"part": "A"})
    changes.look({"part": "A"})              # None: nothing changed
    changes.look({"part": "B", "n": [1]})    # {'set': {'part': 'B', 'n': [1]}, 'unset': []}

A plain value (text, a number, True, None) is compared as it is, a list of plain values by a copy
of its items, any other (a dict, an array, a list of lists) by its JSON text, so a change made in
place is seen too.
"""

from __future__ import annotations

from typing import Any

from .results import dumps_event

#: Values compared as they are: nothing can change one in place.
_PLAIN = frozenset({str, int, float, bool, type(None)})


def _text(value: Any) -> str:
    return dumps_event({"v": value})


def _form(value: Any) -> tuple[Any, ...]:
    """What a value is compared by: itself (a plain one, with its type, since 1 and 1.0 log
    differently), a tuple of its items (a list or tuple of plain ones: a list grown in place
    compares unequal to its copy), else its JSON text."""
    kind = type(value)
    if kind in _PLAIN:
        return (kind, value)
    if isinstance(value, list | tuple):  # a YAML sequence of the tree file's too (a list subclass)
        for item in value:
            if type(item) not in _PLAIN:
                return (str, _text(value))
        return (list, tuple(value))
    return (str, _text(value))


class BlackboardChanges:
    """Remembers a blackboard's values, and says what differs from them at each :meth:`look`."""

    __slots__ = ("_seen",)

    def __init__(self, data: dict[str, Any]) -> None:
        self._seen: dict[str, tuple[Any, ...]] = {}  # key -> the form of the value last seen
        self.look(data)

    def look(self, data: dict[str, Any]) -> dict[str, Any] | None:
        """``{"set": {key: value}, "unset": [key]}`` since the last look, or None when nothing changed."""
        seen = self._seen
        changed: dict[str, Any] = {}
        for key, value in data.items():
            old = seen.get(key)
            kind = type(value)
            if kind in _PLAIN:  # the most common: compared without making a form
                if old is not None and old[0] is kind and old[1] == value:
                    continue
                seen[key] = (kind, value)
                changed[key] = value
                continue
            form = _form(value)
            if old != form:
                seen[key] = form
                changed[key] = value
        # every key of data is in seen now: any more are keys that are gone
        gone = [key for key in seen if key not in data] if len(seen) > len(data) else []
        for key in gone:
            del seen[key]
        if not changed and not gone:
            return None
        return {"set": dict(sorted(changed.items())), "unset": sorted(gone)}  # in key order: canonical
