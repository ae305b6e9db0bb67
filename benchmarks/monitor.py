"""What the live monitor costs a run that no page watches (``hrc run --monitor``, no browser).

- ``monitor_overhead_ratio``: wall time of an episode of ``pick_and_handover`` (the main job, in
  its MuJoCo scene, dynamic physics, seed 0) with the monitor attached — its server serving on
  127.0.0.1 from its thread, the runner's ``on_event``/``on_tick`` feeding its hub — over the
  same episode without it. The median of interleaved repetitions of each. The requirement is at
  most 1.05.
- ``monitor_overhead_ratio_no_scene``: the same for ``assembly_demo`` on the plain clock
  (``MemoryWorld``): no physics, so the share of the events (each made as for an event log, all
  but the status events encoded as JSON at once) is as large as it gets; 20 episodes a repetition.
- ``monitor_overhead_ratio_cpu``: as ``monitor_overhead_ratio``, in the process's CPU time (every
  thread's, the server's too) instead of wall time: steadier on a machine that is busy with
  other work, where wall times of a run swing by more than the monitor costs.
- ``monitor_events_per_episode``: the events one episode of ``pick_and_handover`` gives the hub.

The world is built once for each tree and shared by both variants; a warm-up run of each comes
first. No page connects, so no blackboard snapshot and no camera frame is made.
"""

from __future__ import annotations

import gc
import statistics
import time
from collections.abc import Callable

from hrc.orchestrator import MemoryWorld, Runner, World, load_tree
from hrc.orchestrator.monitor import LiveWatcher, live_hub, start_server
from hrc.orchestrator.spec import TreeSpec
from hrc.scenes.world import MujocoWorld


def _timed(run: Callable[[], object]) -> tuple[float, float]:
    """Wall and CPU seconds of one call of ``run``."""
    gc.collect()
    wall, cpu = time.perf_counter(), time.process_time()
    run()
    return time.perf_counter() - wall, time.process_time() - cpu


def _ratio(tree: TreeSpec, world: World, episodes: int, repeats: int) -> tuple[float, float, int]:
    """Median wall and CPU time with the monitor over without, and the events of one run."""
    hub = live_hub(tree, world)
    server = start_server(hub, "127.0.0.1", 0)
    watcher = LiveWatcher(hub)
    try:
        plain = Runner(tree, world)
        watched = Runner(tree, world, on_event=watcher.on_event, on_tick=watcher.on_tick)
        variants = {"plain": lambda: plain.run(episodes, 0), "watched": lambda: watched.run(episodes, 0)}
        for run in variants.values():  # warm-up: imports, first plans, caches
            run()
        before = len(hub)
        watched.run(episodes, 0)
        events = (len(hub) - before) // episodes
        samples: dict[str, list[tuple[float, float]]] = {name: [] for name in variants}
        for rep in range(repeats):
            order = list(variants) if rep % 2 == 0 else list(reversed(variants))
            for name in order:
                samples[name].append(_timed(variants[name]))
    finally:
        watcher.close()
        server.close()
    wall, cpu = ({name: statistics.median(s[i] for s in samples[name]) for name in samples} for i in (0, 1))
    return wall["watched"] / wall["plain"], cpu["watched"] / cpu["plain"], events


def measure(quick: bool) -> dict[str, float | int]:
    repeats = 3 if quick else 21
    ratio, cpu, events = _ratio(load_tree("pick_and_handover"), MujocoWorld("workcell_demo"), 1, repeats)
    bare, _, _ = _ratio(load_tree("assembly_demo"), MemoryWorld(), 5 if quick else 20, repeats)
    return {
        "monitor_overhead_ratio": round(ratio, 4),
        "monitor_overhead_ratio_cpu": round(cpu, 4),
        "monitor_overhead_ratio_no_scene": round(bare, 4),
        "monitor_events_per_episode": events,
    }


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(measure("--quick" in sys.argv[1:]), indent=2))
