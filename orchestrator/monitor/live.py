"""The runner's hooks that feed a live monitor's hub, on the thread that runs the tree::

    hub = Hub({"mode": "live", "tree": to_json(tree)})
    watcher = LiveWatcher(hub, speed=1.0)
    Runner(tree, world, on_event=watcher.on_event, on_tick=watcher.on_tick).run(episodes, seed)
    watcher.close()

``on_event`` hands each event to the hub: a ``status`` event (plain scalars only) as it is, to be
encoded when a page asks for it, any other encoded as JSON at once. That is all the monitor
costs a run that no page watches (benchmarks/monitor.py measures it: ``monitor_overhead_ratio``).
The blackboard reaches the page as the run's own ``blackboard_set`` events.

``on_tick`` paces the run when ``speed`` is given (simulated seconds per wall second), lets the
:class:`~.debug.Debugger` hold it (pause, step, a breakpoint), and tells the pages the pace
twice a wall second (the hub's state ``pace``: the speed asked, the real-time factor of the last
seconds, how far behind the asked speed the run is). While a page is connected it offers the
camera a frame ``fps`` times a wall second (or at the rate a page asked for; 0: none): the
frames are rendered on a thread of their own (:class:`~.camera.CameraThread`) and dropped when
that thread is busy, so a page watching never slows the run. Time the run was held (a pause, a
person answering at the page: :meth:`Hub.held`) is not made up for afterwards.
"""

from __future__ import annotations

import time
from collections import deque
from typing import Any

from hrc.orchestrator.node import Context
from hrc.orchestrator.runner import dumps_event

from .camera import Camera, CameraThread
from .debug import Debugger
from .hub import Hub

#: The types of a value that no one can change after the event was made.
_SCALARS = frozenset({str, int, float, bool, type(None)})
#: How often the pace is told to the pages, and over how long the real-time factor is measured.
PACE_EVERY_S = 0.5
PACE_WINDOW_S = 3.0


class LiveWatcher:
    """Feeds ``hub`` from a run; ``speed`` (simulated seconds per wall second) paces the run."""

    def __init__(self, hub: Hub, fps: float = 4.0, speed: float | None = None, paused: bool = False) -> None:
        for name, value in (("fps", fps), ("speed", speed or 1.0)):
            if not value > 0:
                raise ValueError(f"{name} must be > 0, got {value!r}")
        self.hub = hub
        self.fps = fps
        self.speed = speed
        self.debugger = Debugger(hub, paused=paused)
        self.frames: CameraThread | None = None
        self._camera_world: object = None
        self._context: Context | None = None
        self._held_seq = hub.held_seq
        self._pace_from = (0.0, 0.0)  # (wall, simulated) time the pacing counts from
        self._samples: deque[tuple[float, float]] = deque()  # (wall, simulated) for the real-time factor
        self._next_pace = 0.0
        self._next_frame = 0.0

    def on_event(self, event: dict[str, Any]) -> None:
        self.debugger.on_event(event)
        for value in event.values():
            if type(value) not in _SCALARS:  # a list, a dict, an array: frozen as text now
                self.hub.push(dumps_event(event))
                break
        else:
            self.hub.push_event(event)
        if event.get("event") == "episode_start":  # a run started paused waits before its first tick
            self.debugger.wait()

    def on_tick(self, context: Context) -> None:
        self.debugger.wait(context)
        sim = context.world.time_s
        if context is not self._context or self.hub.held_seq != self._held_seq:
            self._restart_pace(context, sim)  # a new episode, or the run was held on the wall clock
        if self.speed is not None:
            self._pace(sim)
        now = time.perf_counter()
        if now >= self._next_pace:
            self._next_pace = now + PACE_EVERY_S
            self._tell_pace(now, sim)
        if self.hub.clients <= 0:
            return
        fps = self.hub.camera_fps if self.hub.camera_fps is not None else self.fps
        if fps > 0 and now >= self._next_frame:
            self._next_frame = now + 1.0 / fps
            self._offer_frame(context.world)

    def _restart_pace(self, context: Context, sim: float) -> None:
        self._context, self._held_seq = context, self.hub.held_seq
        now = time.perf_counter()
        self._pace_from = (now, sim)
        self._samples.clear()
        self._samples.append((now, sim))

    def _pace(self, sim: float) -> None:
        wall, sim0 = self._pace_from
        ahead = wall + (sim - sim0) / (self.speed or 1.0) - time.perf_counter()
        if ahead > 0:
            time.sleep(ahead)  # a signal interrupts it: the runner calls this in its tick loop

    def pace(self, now: float, sim: float) -> dict[str, Any]:
        """The pace as the pages are told it: ``speed`` (asked; None: unpaced), ``rtf`` (simulated
        over wall seconds in the last :data:`PACE_WINDOW_S`), ``behind_s`` (simulated seconds the
        run is behind the asked speed since the episode began or was last held)."""
        samples = self._samples
        samples.append((now, sim))
        while len(samples) > 2 and now - samples[1][0] >= PACE_WINDOW_S:
            samples.popleft()
        wall0, sim0 = samples[0]
        rtf = (sim - sim0) / (now - wall0) if now - wall0 > 1e-3 else None
        pace: dict[str, Any] = {"speed": self.speed, "rtf": None if rtf is None else round(rtf, 3)}
        if self.speed is not None:
            wall, start = self._pace_from
            pace["behind_s"] = round(max(0.0, (now - wall) * self.speed - (sim - start)), 3)
        return pace

    def _tell_pace(self, now: float, sim: float) -> None:
        pace = self.pace(now, sim)
        if self.frames is not None:
            pace["frames"] = {"rendered": self.frames.rendered, "dropped": self.frames.dropped}
        self.hub.set_state(pace=pace)

    def _offer_frame(self, world: object) -> None:
        if world is not self._camera_world:
            self.close()
            self._camera_world = world
            camera = Camera.of(world)
            self.frames = CameraThread(camera, self.hub.put_frame) if camera is not None else None
        if self.frames is None:
            return
        if self.frames.error is not None:
            self.hub.info["camera_error"] = self.frames.error
            return
        self.frames.offer(self.hub.camera)

    def close(self) -> None:
        """Stop the camera's thread and release its renderer."""
        if self.frames is not None:
            self.frames.close()
            self.frames = None
