"""Stopping a run on SIGINT, SIGTERM or SIGHUP without losing what it did.

The apps install the handlers (``with STOP.handling(): ...``, main thread only; the previous
handlers come back afterwards). A handler never kills anything: it records the first signal as a
:class:`Stopped` request and raises it only where that is safe — in an *immediate* zone. The
runner makes its tick loop immediate (a node blocked on a person, the viewer's pacing: all are
interrupted at once, and the tree is halted so skills brake) and everything else deferred: the
halt, the sections' end of episode (the profile save), the event log's writes, the report. A
request that arrives in a deferred section waits for the section to finish; it is raised on
entering an immediate zone, or on leaving a deferred section back into one, and the runner
checks it between episodes. A second signal while stopping changes nothing: the first one's
stop goes on by the same path (no hang, no traceback).

``hrc run`` runs deferred (a signal while the tree loads stops the run before its first episode;
the report is still written); ``hrc experiment`` runs immediate (its code stops at once, each of
its runs closes its episode first). Without installed handlers (the Python API) nothing changes:
Ctrl-C raises ``KeyboardInterrupt`` as usual, and the runner stops the run on it.
"""

from __future__ import annotations

import os
import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager
from types import FrameType
from typing import Any

#: The longest a run's episode goes on, in simulated seconds, unless the caller says otherwise
#: (the ``time_limit`` stop; here, not in the runner, so that ``hrc run --help`` can say it
#: without loading the tree core).
DEFAULT_TIME_LIMIT_S = 600.0

#: The signals a run stops on: name of the stop, exit code (128 + the signal's number).
SIGNALS: dict[int, tuple[str, int]] = {
    signal.SIGINT: ("interrupted", 130),
    signal.SIGTERM: ("terminated", 143),
    signal.SIGHUP: ("hangup", 129),
}


class Stopped(BaseException):  # like KeyboardInterrupt: no `except Exception` swallows it
    """A run was asked to stop by a signal: ``reason`` is ``interrupted``, ``terminated`` or
    ``hangup``, ``exit_code`` 130, 143 or 129."""

    def __init__(self, signum: int):
        self.signum = signum
        self.reason, self.exit_code = SIGNALS[signum]
        self.signal_name = signal.Signals(signum).name
        super().__init__(f"{self.reason} ({self.signal_name})")


class StopControl:
    """The process's stop request and the zones where it may be raised (see the module docstring)."""

    def __init__(self) -> None:
        self.requested: Stopped | None = None
        self.immediate = False
        self.installed = False

    def _handler(self, signum: int, frame: FrameType | None) -> None:
        if self.requested is not None:  # already stopping: the same path goes on
            return
        self.requested = Stopped(signum)
        if self.immediate:
            raise self.requested

    @contextmanager
    def handling(self, immediate: bool = False) -> Iterator[StopControl]:
        """Install the handlers of SIGINT, SIGTERM and SIGHUP for the block (in the main thread;
        elsewhere nothing is installed); ``immediate`` is the zone of the block's own code. When
        they are installed already, the block keeps them and the request, in its own zone."""
        if threading.current_thread() is not threading.main_thread():
            yield self
            return
        if self.installed:  # nested (``hrc`` installs them for the whole command): the block's zone
            outer_zone = self.immediate
            self.immediate = immediate
            try:
                if immediate:
                    self.check()
                yield self
            finally:
                self.immediate = outer_zone
            return
        previous: dict[int, Any] = {}
        outer = self.immediate
        self.installed, self.requested, self.immediate = True, None, False
        try:
            for signum in SIGNALS:
                previous[signum] = signal.signal(signum, self._handler)
            self.immediate = immediate
            yield self
        finally:
            self.immediate = False
            for signum, handler in previous.items():  # None: a handler set outside Python
                signal.signal(signum, signal.SIG_DFL if handler is None else handler)
            self.installed, self.requested, self.immediate = False, None, outer

    @contextmanager
    def deferred(self) -> Iterator[None]:
        """A critical section: a signal waits until it has finished."""
        outer = self.immediate
        self.immediate = False
        try:
            yield
        finally:
            self.immediate = outer
        if outer:
            self.check()

    @contextmanager
    def interruptible(self) -> Iterator[None]:
        """An immediate zone: a pending or arriving stop is raised as :class:`Stopped`."""
        outer = self.immediate
        self.check()
        self.immediate = True
        try:
            yield
        finally:
            self.immediate = outer

    def hold(self) -> bool:
        """Defer signals (a cheap :meth:`deferred` for hot paths); give the result to :meth:`release`."""
        outer = self.immediate
        self.immediate = False
        return outer

    def release(self, outer: bool) -> None:
        self.immediate = outer
        if outer:
            self.check()

    def check(self) -> None:
        """Raise the pending stop, if any."""
        if self.requested is not None:
            raise self.requested


#: The one stop control of the process (signal handlers are per process too).
STOP = StopControl()


def _forked() -> None:
    """In a child just forked (an experiment's worker): the handlers are inherited, but no stop is
    raised at an arbitrary point of its start-up; it is raised where the child's own code enters
    an immediate zone (a run's tick loop)."""
    STOP.immediate = False


os.register_at_fork(after_in_child=_forked)
