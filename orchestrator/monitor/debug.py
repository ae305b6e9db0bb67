"""Debugging a live run from the page: pause, one tick at a time, resume, breakpoints on nodes.

The page sends ``{"type": "debug", "do": ...}``: ``pause``, ``resume``, ``step`` (one tick, then
paused again), ``break`` with ``path`` and ``on`` (a breakpoint on a node, or none), ``clear``
(no breakpoints). The run's thread asks :meth:`Debugger.wait` after every tick (the live watcher
does): while the run is paused it waits there, on the wall clock, and simulated time stands
still. A breakpoint pauses the run at the end of the tick in which its node starts (its status
becomes RUNNING, or it finishes in the tick it started in)::

    debugger = Debugger(hub)          # takes the hub's "debug" commands
    debugger.on_event(event)          # each event of the run (a status event may hit a breakpoint)
    debugger.wait(context)            # after each tick: returns at once unless paused

What the pages see is the hub's state ``debug``: ``{"paused": bool, "breakpoints": [...],
"at": {"path", "t", "tick", "episode"} or absent}``. A signal (Ctrl-C) ends a wait as it ends
a run: the runner's handler raises in the run's thread, which waits in slices of
:data:`SLICE_S`.
"""

from __future__ import annotations

import threading
from typing import Any

from hrc.orchestrator.node import Context
from hrc.orchestrator.stopping import STOP

from .hub import Hub

#: How long one wait lasts before it looks again (a signal's handler runs between two).
SLICE_S = 0.1
#: The statuses with which a node starts to run (from idle).
_STARTS = frozenset({"RUNNING", "SUCCESS", "FAILURE"})


class Debugger:
    """Pause, step, resume and breakpoints for the run that feeds ``hub``."""

    def __init__(self, hub: Hub, paused: bool = False) -> None:
        self.hub = hub
        self._lock = threading.Lock()
        self._wake = threading.Event()
        self._waits = threading.Condition()
        #: How many times the run has stopped to wait (tests and tools wait on it: :meth:`until_waiting`).
        self.waits = 0
        self.paused = paused
        self._steps = 0  # ticks to run before pausing again
        self.breakpoints: set[str] = set()
        self.at: dict[str, Any] | None = None  # where the run stopped, when a breakpoint stopped it
        self._hit: dict[str, Any] | None = None  # a breakpoint hit during the tick now running
        hub.on_command("debug", self.command)
        self._publish()

    # -- the page (the server's thread) ----------------------------------------------------------
    def command(self, message: dict[str, Any]) -> None:
        do = message.get("do")
        with self._lock:
            if do == "pause":
                self.paused, self._steps = True, 0
            elif do == "resume":
                self.paused, self._steps, self.at = False, 0, None
            elif do == "step":
                self.paused, self._steps, self.at = True, self._steps + 1, None
            elif do == "break" and isinstance(message.get("path"), str):
                if message.get("on", True):
                    self.breakpoints.add(message["path"])
                else:
                    self.breakpoints.discard(message["path"])
            elif do == "clear":
                self.breakpoints.clear()
            else:
                return
        self._publish()
        self._wake.set()

    # -- the run's thread ------------------------------------------------------------------------
    def on_event(self, event: dict[str, Any]) -> None:
        """A status event of a node with a breakpoint, starting: the run pauses after this tick."""
        if (
            event.get("event") == "status"
            and event.get("path") in self.breakpoints
            and event.get("from") in ("INVALID", "HALTED", None)
            and event.get("to") in _STARTS
        ):
            self._hit = {k: event.get(k) for k in ("path", "t", "tick", "episode")}

    def wait(self, context: Context | None = None) -> bool:
        """After a tick: wait while the run is paused; True when it waited (the wall clock ran on
        while simulated time stood still)."""
        if not self.paused and self._hit is None:  # the common case, without the lock: nothing to do
            return False
        with self._lock:
            if self._hit is not None:
                self.paused, self._steps, self.at, self._hit = True, 0, self._hit, None
                hit = True
            else:
                hit = False
            if not self.paused:
                return False
            if self._steps > 0:  # a step: this tick was it
                self._steps -= 1
                if not hit:
                    return False
        if hit:
            self._publish()
        waited = False
        with self._waits:
            self.waits += 1
            self._waits.notify_all()
        while True:
            with self._lock:
                if not self.paused:
                    break
                if self._steps > 0:
                    self._steps -= 1
                    break
                self._wake.clear()
            waited = True
            self._wake.wait(SLICE_S)
            if STOP.requested is not None:  # a signal came while the run was paused
                break
        if waited:
            self.hub.held()
        return waited

    def until_waiting(self, count: int, timeout: float) -> bool:
        """Block until the run has stopped to wait ``count`` times in all (or ``timeout`` wall
        seconds passed: False)."""
        with self._waits:
            return self._waits.wait_for(lambda: self.waits >= count, timeout)

    def _publish(self) -> None:
        state: dict[str, Any] = {"paused": self.paused, "breakpoints": sorted(self.breakpoints)}
        if self.at is not None:
            state["at"] = self.at
        self.hub.set_state(debug=state)
