"""The runner's hooks that feed a live monitor's hub, on the thread that runs the tree::

    hub = Hub({"mode": "live", "tree": to_json(tree)})
    watcher = LiveWatcher(hub)
    Runner(tree, world, on_event=watcher.on_event, on_tick=watcher.on_tick).run(episodes, seed)
    watcher.close()

``on_event`` hands each event to the hub: a ``status`` event (plain scalars only) as it is, to be
encoded when a page asks for it, any other encoded as JSON at once. That is all the monitor
costs a run that no page watches (benchmarks/monitor.py measures it: ``monitor_overhead_ratio``).
``on_tick`` does nothing then either, unless the run is paced (``speed``); while a page is
connected it also snapshots the blackboard (``blackboard_hz`` times per wall second, as a
``blackboard`` event of the monitor's own, never written to the event log) and renders the
camera (``fps`` frames per wall second).
"""

from __future__ import annotations

import time
from typing import Any

from hrc.orchestrator.node import Context
from hrc.orchestrator.runner import dumps_event

from .camera import Camera
from .hub import Hub

#: The types of a value that no one can change after the event was made.
_SCALARS = frozenset({str, int, float, bool, type(None)})


class LiveWatcher:
    """Feeds ``hub`` from a run; ``speed`` (simulated seconds per wall second) paces the run."""

    def __init__(
        self, hub: Hub, fps: float = 4.0, blackboard_hz: float = 4.0, speed: float | None = None
    ) -> None:
        for name, value in (("fps", fps), ("blackboard_hz", blackboard_hz), ("speed", speed or 1.0)):
            if not value > 0:
                raise ValueError(f"{name} must be > 0, got {value!r}")
        self.hub = hub
        self.frame_s = 1.0 / fps
        self.blackboard_s = 1.0 / blackboard_hz
        self.speed = speed
        self.camera: Camera | None = None
        self._camera_world: object = None
        self._context: Context | None = None
        self._tick = 0
        self._pace_from = (0.0, 0.0)  # (wall, simulated) time the episode's pacing counts from
        self._next_blackboard = 0.0
        self._next_frame = 0.0

    def on_event(self, event: dict[str, Any]) -> None:
        for value in event.values():
            if type(value) not in _SCALARS:  # a list, a dict, an array: frozen as text now
                self.hub.push(dumps_event(event))
                return
        self.hub.push_event(event)

    def on_tick(self, context: Context) -> None:
        if context is not self._context:  # a new episode
            self._context, self._tick = context, 0
            self._pace_from = (time.perf_counter(), context.world.time_s)
        self._tick += 1
        if self.speed is not None:
            self._pace(context)
        if self.hub.clients <= 0:
            return
        now = time.perf_counter()
        if now >= self._next_blackboard:
            self._next_blackboard = now + self.blackboard_s
            self._push_blackboard(context)
        if now >= self._next_frame:
            self._next_frame = now + self.frame_s
            self._render(context.world)

    def _pace(self, context: Context) -> None:
        wall, sim = self._pace_from
        ahead = wall + (context.world.time_s - sim) / (self.speed or 1.0) - time.perf_counter()
        if ahead > 0:
            time.sleep(ahead)  # a signal interrupts it: the runner calls this in its tick loop

    def _push_blackboard(self, context: Context) -> None:
        event = {
            "t": round(context.world.time_s, 9),
            "tick": self._tick,
            "episode": context.episode,
            "event": "blackboard",
            "values": context.blackboard.snapshot(),
        }
        self.hub.push(dumps_event(event))

    def _render(self, world: object) -> None:
        if world is not self._camera_world:
            self.close()
            self._camera_world, self.camera = world, Camera.of(world)
        if self.camera is None:
            return
        jpeg = self.camera.render(self.hub.camera)
        if jpeg is not None:
            self.hub.put_frame(jpeg)
        elif self.camera.error is not None:
            self.hub.info["camera_error"] = self.camera.error

    def close(self) -> None:
        """Release the renderer (on the run's thread, where it was made)."""
        if self.camera is not None:
            self.camera.close()
            self.camera = None
