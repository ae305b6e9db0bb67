"""The live monitor of ``hrc run --monitor`` and ``hrc replay --monitor``: its options, and its
server for a command. The monitor itself (:mod:`hrc.orchestrator.monitor`, which needs the
``[monitor]`` extra) is imported only when ``--monitor`` is given::

    add_monitor_options(p, run=True)      # building the parser: --monitor, --monitor-host, ...
    check_monitor_options(args, run=True) # a monitor option without --monitor is refused
    monitor = LiveMonitor()
    monitor.open(tree, world, args)       # prints the page's URL
    runner = Runner(tree, world=world, **monitor.hooks())
"""

from __future__ import annotations

import argparse
import sys
import threading
from typing import TYPE_CHECKING, Any

from hrc.errors import UsageError

from ..stopping import STOP, Stopped
from . import args as value
from .common import say

if TYPE_CHECKING:  # the monitor loads when asked for: its server needs the optional packages
    from ..hri.participant import Participant
    from ..monitor import Hub, LiveWatcher
    from ..monitor.server import MonitorServer
    from ..spec import TreeSpec
    from ..world import World


#: ``--participant web``: a person at the monitor's page (:mod:`hrc.orchestrator.monitor.person`).
WEB_PARTICIPANT = "web"


def add_monitor_options(p: argparse.ArgumentParser, run: bool) -> None:
    """The live monitor's options of ``run`` and ``replay``."""
    group = p.add_argument_group("live monitor (pip install 'hrc-orchestrator[monitor]')")
    group.add_argument(
        "--monitor",
        action="store_true",
        help=(
            "serve a web page that shows the run as it goes"
            if run
            else "serve the log on a web page with a timeline, until Ctrl-C"
        )
        + "; its URL is printed on a line of its own",
    )
    group.add_argument(
        "--monitor-host",
        default="127.0.0.1",
        metavar="HOST",
        help="the address to serve on (default 127.0.0.1, this machine only); any other gets a "
        "random token in the URL, and a request without it is refused",
    )
    group.add_argument(
        "--monitor-port",
        type=value.port,
        default=0,
        metavar="PORT",
        help="the port (default 0: any free one)",
    )
    if not run:
        return
    group.add_argument(
        "--monitor-speed",
        type=value.speed,
        metavar="X",
        help="pace the run to X simulated seconds per wall second (1: real time; default: unpaced); "
        "the run then starts once a page has connected, so that the page shows all of it",
    )
    group.add_argument(
        "--monitor-start-on-connect",
        action="store_true",
        help="start the run only once a page has connected (implied by --monitor-speed, "
        "--monitor-paused and --participant web)",
    )
    group.add_argument(
        "--monitor-paused",
        action="store_true",
        help="start paused: once a page has connected, the run waits before its first tick until "
        "the page resumes it or steps it (to set breakpoints first)",
    )
    group.add_argument(
        "--monitor-wait",
        action="store_true",
        help="keep serving after the run until Ctrl-C (hrc then exits with the run's code)",
    )


def check_monitor_options(args: argparse.Namespace, run: bool) -> None:
    """Refuse a monitor option without --monitor (it would be ignored). ``--participant web``
    turns the monitor on, paced at real time unless ``--monitor-speed`` says otherwise."""
    if run and args.participant == WEB_PARTICIPANT:
        args.monitor = True
        if args.monitor_speed is None:
            args.monitor_speed = 1.0
    if args.monitor:
        return
    given = [("--monitor-host", args.monitor_host != "127.0.0.1"), ("--monitor-port", args.monitor_port != 0)]
    if run:
        given += [
            ("--monitor-speed", args.monitor_speed is not None),
            ("--monitor-start-on-connect", args.monitor_start_on_connect),
            ("--monitor-paused", args.monitor_paused),
            ("--monitor-wait", args.monitor_wait),
        ]
    for flag, used in given:
        if used:
            raise UsageError(f"{flag} is an option of the live monitor; give --monitor too")


def serve(hub: Hub, args: argparse.Namespace) -> MonitorServer:
    """Start the monitor's server for ``hub`` and print its URL on a line of its own."""
    from ..monitor import start_server

    server = start_server(hub, args.monitor_host, args.monitor_port)
    say(server.url)
    return server


def wait_for_a_signal(message: str) -> None:
    """Say ``message`` (stderr), then block until SIGINT, SIGTERM or SIGHUP while the monitor
    serves; outside a run's handling. The handlers are in place before the message is out, so a
    signal sent once it is seen always ends the wait."""
    forever = threading.Event()
    try:
        with STOP.handling(immediate=True):
            print(message, file=sys.stderr, flush=True)
            while True:
                forever.wait(1.0)
    except (Stopped, KeyboardInterrupt):
        pass


class LiveMonitor:
    """The live monitor of one ``hrc run --monitor``: its hub, the runner's hooks, its server."""

    def __init__(self) -> None:
        self.hub: Hub | None = None
        self.watcher: LiveWatcher | None = None
        self.server: MonitorServer | None = None

    def open(self, tree: TreeSpec, world: World, args: argparse.Namespace) -> None:
        from ..monitor import LiveWatcher, live_hub

        self.hub = live_hub(tree, world)
        self.watcher = LiveWatcher(self.hub, speed=args.monitor_speed, paused=args.monitor_paused)
        self.server = serve(self.hub, args)

    @staticmethod
    def waits_for_a_page(args: argparse.Namespace) -> bool:
        """Whether the run starts only once a page has connected: when asked, and whenever the
        page is needed from the first tick on (a pace, a start paused, a person at the page)."""
        return bool(
            args.monitor
            and (
                args.monitor_start_on_connect
                or args.monitor_speed is not None
                or args.monitor_paused
                or args.participant == WEB_PARTICIPANT
            )
        )

    def participant(self, name: str) -> Participant:
        """The run's ``--participant``: a person at the page for ``web`` (the monitor is open
        then), else :func:`~hrc.orchestrator.hri.participant.open_participant`'s."""
        from ..hri.participant import open_participant  # not for --help: the participants load here

        if name != WEB_PARTICIPANT or self.hub is None:
            return open_participant(name)
        from ..monitor import WebParticipant

        person = WebParticipant()
        person.attach(self.hub)
        return person

    def hooks(self) -> dict[str, Any]:
        """The runner's ``on_event`` and ``on_tick``, or nothing without a monitor."""
        if self.watcher is None:
            return {}
        return {"on_event": self.watcher.on_event, "on_tick": self.watcher.on_tick}

    def wait_for_a_page(self) -> None:
        """Block until a page has connected, or a signal came (the run then stops before it starts)."""
        if self.hub is None or self.server is None:
            return
        print(f"hrc: the run starts once a page has opened {self.server.url}", file=sys.stderr)
        while not self.hub.connected.wait(0.2) and STOP.requested is None:
            pass

    def finish(self) -> None:
        """The run has ended: the pages are told; the renderer is released on this thread."""
        if self.hub is not None:
            self.hub.finish()
        if self.watcher is not None:
            self.watcher.close()

    def close(self) -> None:
        self.finish()
        if self.server is not None:
            self.server.close()
            self.server = None
