"""What the run thread and the web server share: the events so far, the latest camera frame.

The run thread (the runner's hooks, :mod:`.live`) pushes; the server's websocket handlers (one
per page) read from their own cursor. Everything goes through one lock, held for a list append
or a slice, so neither side waits on the other. Events leave the hub as JSON text, joined into
messages without being decoded again. An event whose values are all plain scalars (a ``status``
event: most of them) may be pushed as it is (:meth:`Hub.push_event`) and is encoded only when a
page first asks for it, since nothing can change it later: a run that no page watches does not
pay for its encoding. Any other event is pushed as text, encoded at once on the run thread, so
that a value the tree changes later cannot change what is shown::

    hub = Hub()
    hub.push('{"t":0.0,"tick":1,"episode":0,"event":"skill",...}')
    hub.push_event({"t": 0.0, "tick": 1, "episode": 0, "event": "status", ...})
    texts, cursor = hub.since(0)          # every event so far, as text, and where to go on from

A page that joins late gets the history so far. The history is capped (``max_events``): past
it, the oldest half is dropped and folded into ``base``, the node statuses and the blackboard as
they were at the cut, so that what the page shows stays right.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from hrc.orchestrator.runner import dumps_event

#: Events kept before the oldest half is folded away (a few hundred bytes each).
MAX_EVENTS = 200_000


@dataclass
class Base:
    """The state at the start of the kept history: what the dropped events had come to."""

    episode: int | None = None
    statuses: dict[str, str] = field(default_factory=dict)
    blackboard: dict[str, Any] | None = None

    def fold(self, event: dict[str, Any]) -> None:
        kind = event.get("event")
        if kind == "episode_start":  # each episode builds the tree anew: every node is idle again
            self.episode, self.statuses = event.get("episode"), {}
        if kind == "status":
            self.statuses[str(event.get("path"))] = str(event.get("to"))
        blackboard = event.get("values") if kind == "blackboard" else event.get("blackboard")
        if isinstance(blackboard, dict):
            self.blackboard = dict(blackboard)
        elif kind == "blackboard_set":
            board = self.blackboard if self.blackboard is not None else {}
            board.update(event.get("set") or {})
            for key in event.get("unset") or []:
                board.pop(key, None)
            self.blackboard = board

    def describe(self) -> dict[str, Any]:
        return {"episode": self.episode, "statuses": self.statuses, "blackboard": self.blackboard}


class Hub:
    """The events of a run (or of a replayed log) and the latest camera frame, shared by threads.

    ``info`` is what every page is told first (the tree, the mode, the cameras); ``clients`` how
    many pages are connected — the run thread renders frames and snapshots the blackboard only
    while it is above zero.
    """

    def __init__(self, info: dict[str, Any] | None = None, max_events: int = MAX_EVENTS):
        if max_events < 2:
            raise ValueError(f"max_events must be >= 2, got {max_events!r}")
        self._lock = threading.Lock()
        self._events: list[str | dict[str, Any]] = []  # text, or a scalar-only event not yet encoded
        self._offset = 0  # the index, in the whole stream, of _events[0]
        self.max_events = max_events
        self.base = Base()
        self.info: dict[str, Any] = dict(info or {})
        self.clients = 0
        self.connected = threading.Event()  # set once the first page has connected
        self._frame: bytes | None = None
        self._frame_seq = 0
        self.camera: str | None = None  # the camera the pages asked for (None: the default)
        self.camera_fps: float | None = None  # the frame rate the pages asked for (0: camera off)
        self.finished = False  # the run has ended: nothing more will come
        self.closing = False  # the server is shutting down: pages are told and let go
        #: What the run thread tells the pages besides events (the pace, a pause, a question), sent
        #: to every page whenever it changes; ``state_seq`` counts the changes.
        self.state: dict[str, Any] = {}
        self.state_seq = 0
        #: Bumped by whoever held the run up on the wall clock (a pause, a person answering), so
        #: that the pacing counts on from there instead of rushing to catch up.
        self.held_seq = 0
        self._handlers: dict[str, Callable[[dict[str, Any]], None]] = {}

    # -- the run thread ------------------------------------------------------------------------
    def push(self, text: str) -> None:
        """Add one event, as JSON text."""
        with self._lock:
            self._events.append(text)
            if len(self._events) > self.max_events:
                self._trim()

    def push_event(self, event: dict[str, Any]) -> None:
        """Add one event whose values are plain scalars (str, int, float, bool, None), to be
        encoded when a page asks for it."""
        with self._lock:
            self._events.append(event)
            if len(self._events) > self.max_events:
                self._trim()

    def push_many(self, texts: list[str]) -> None:
        """Add events (a replayed log's)."""
        for text in texts:
            self.push(text)

    def _trim(self) -> None:
        cut = len(self._events) // 2
        for item in self._events[:cut]:
            self.base.fold(json.loads(item) if isinstance(item, str) else item)
        del self._events[:cut]
        self._offset += cut

    def put_frame(self, jpeg: bytes) -> None:
        """The latest camera image (JPEG); pages get the newest one, never a queue of old ones."""
        with self._lock:
            self._frame = jpeg
            self._frame_seq += 1

    def finish(self) -> None:
        """Say that the run has ended."""
        self.finished = True

    def set_state(self, **values: Any) -> None:
        """Tell the pages ``values`` (JSON-ready), e.g. ``hub.set_state(paused=True)``; a value of
        None takes the key away."""
        with self._lock:
            for key, value in values.items():
                if value is None:
                    self.state.pop(key, None)
                else:
                    self.state[key] = value
            self.state_seq += 1

    def held(self) -> None:
        """Say that the run was held up on the wall clock (see ``held_seq``)."""
        with self._lock:
            self.held_seq += 1

    def on_command(self, kind: str, handler: Callable[[dict[str, Any]], None]) -> None:
        """Call ``handler(message)`` for each message ``{"type": kind, ...}`` a page sends (on the
        server's thread: a handler only sets what the run thread reads)."""
        self._handlers[kind] = handler

    def command(self, message: dict[str, Any]) -> bool:
        """Hand a page's message to its handler; False when no handler takes its type."""
        handler = self._handlers.get(str(message.get("type")))
        if handler is None:
            return False
        handler(message)
        return True

    # -- the server ----------------------------------------------------------------------------
    def connect(self) -> None:
        with self._lock:
            self.clients += 1
        self.connected.set()

    def disconnect(self) -> None:
        with self._lock:
            self.clients -= 1

    def _texts(self, start: int) -> list[str]:
        """The kept events from index ``start`` of the list, as text (encoding, once, those not
        yet encoded); under the lock."""
        events = self._events
        for i in range(start, len(events)):
            item = events[i]
            if not isinstance(item, str):
                events[i] = dumps_event(item)
        return events[start:]  # type: ignore[return-value]  # every item is text now

    def start(self) -> tuple[dict[str, Any], list[str], int, int]:
        """For a page that joins: ``(base, events, index of the first, cursor)``."""
        with self._lock:
            return self.base.describe(), self._texts(0), self._offset, self._offset + len(self._events)

    def since(self, cursor: int) -> tuple[list[str], int] | None:
        """The events after ``cursor`` and the new cursor; None when the events after ``cursor``
        were folded away (the page must start again from :meth:`start`)."""
        with self._lock:
            if cursor < self._offset:
                return None
            end = self._offset + len(self._events)
            return self._texts(cursor - self._offset), end

    def current_state(self) -> tuple[dict[str, Any], int]:
        """A copy of :attr:`state` and its number."""
        with self._lock:
            return dict(self.state), self.state_seq

    def frame(self) -> tuple[bytes | None, int]:
        """The latest frame and its number (0: none yet)."""
        with self._lock:
            return self._frame, self._frame_seq

    def __len__(self) -> int:
        with self._lock:
            return self._offset + len(self._events)
