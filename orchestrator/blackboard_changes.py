"""What changed on a blackboard since the last look: the ``blackboard_set`` events of a run.

While a run records events (a log is open, or the live monitor listens), the runner looks at the
blackboard after every tick and writes what changed as one event, so that a replay can show the
blackboard as it was at any event — the episode's ``episode_start`` carries the initial values,
each ``blackboard_set`` the keys written since (``set``) and the keys gone (``unset``)::

    changes = BlackboardChanges({"part": "A"})
    changes.look({"part": "A"})              # None: nothing changed
    changes.look({"part": "B", "n": [1]})    # {'set': {'part': 'B', 'n': [1]}, 'unset': []}

A plain value (text, a number, True, None) is compared as it is; any other (a list a node grows
in place, a dict, an array) by its JSON text, so a change made in place is seen too.
"""

from __future__ import annotations

from typing import Any

from .results import dumps_event

#: Values compared as they are: nothing can change one in place.
_PLAIN = frozenset({str, int, float, bool, type(None)})


def _text(value: Any) -> str:
    return dumps_event({"v": value})


class BlackboardChanges:
    """Remembers a blackboard's values, and says what differs from them at each :meth:`look`."""

    __slots__ = ("_seen",)

    def __init__(self, data: dict[str, Any]) -> None:
        #: key -> the value last seen (a plain one) or its JSON text (any other), and which it is.
        self._seen: dict[str, tuple[bool, Any]] = {}
        self.look(data)

    def look(self, data: dict[str, Any]) -> dict[str, Any] | None:
        """``{"set": {key: value}, "unset": [key]}`` since the last look, or None when nothing changed."""
        seen = self._seen
        changed: dict[str, Any] = {}
        for key, value in data.items():
            old = seen.get(key)
            if type(value) in _PLAIN:
                if old is not None and old[0] and type(old[1]) is type(value) and old[1] == value:
                    continue
                seen[key] = (True, value)
            else:
                text = _text(value)
                if old is not None and not old[0] and old[1] == text:
                    continue
                seen[key] = (False, text)
            changed[key] = value
        # every key of data is in seen now: any more are keys that are gone
        gone = [key for key in seen if key not in data] if len(seen) > len(data) else []
        for key in gone:
            del seen[key]
        if not changed and not gone:
            return None
        return {"set": changed, "unset": sorted(gone)}
