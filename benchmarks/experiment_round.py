"""What one round of an experiment costs: the MRLC Jenga tower, as ``hrc experiment mrlc`` runs
it (kinematic physics, a 0.1 s control period, the ``mrlc_01`` participant), timed per round —
one intention the person means, the robot's choice, its motions and the person's feedback
(issue 25's ``experiment_round_ms``).

Figures:

- ``experiment_round_ms``: wall milliseconds per round (towers of ``episodes`` episodes, all
  their rounds);
- ``experiment_round_ticks``: ticks of the tree per round;
- ``experiment_tick_ms``: wall milliseconds per tick;
- ``experiment_round_world_share``: the share of the wall time inside the world's ``advance``
  (the kinematic step and its contacts); the rest is the tree's ticks — py_trees traversal, the
  nodes, the learner — and the event bookkeeping.
"""

from __future__ import annotations

import time

from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.treefile import load_tree
from hrc.orchestrator.world import open_world


def measure(quick: bool) -> dict[str, float | int]:
    episodes = 1 if quick else 3
    tree = load_tree("jenga_tower")
    assert tree.scene is not None
    world = open_world(tree.scene, physics="kinematic", control_period_s=0.1)
    in_world = [0.0]
    advance = world.advance

    def timed_advance() -> None:
        start = time.perf_counter()
        advance()
        in_world[0] += time.perf_counter() - start

    world.advance = timed_advance  # type: ignore[method-assign]
    runner = Runner(
        tree, world=world, provide={PARTICIPANT: open_participant("mrlc_01")}, time_limit_s=3600.0
    )
    start = time.perf_counter()
    result = runner.run(episodes, seed=0)
    wall = time.perf_counter() - start
    rounds = sum(len(e.record.get("feedback", [])) for e in result.episodes)
    ticks = sum(e.ticks for e in result.episodes)
    if rounds == 0 or ticks == 0:
        raise RuntimeError(f"jenga_tower ran no round ({[e.stop_reason for e in result.episodes]})")
    return {
        "experiment_round_ms": round(1000.0 * wall / rounds, 3),
        "experiment_round_ticks": round(ticks / rounds, 2),
        "experiment_tick_ms": round(1000.0 * wall / ticks, 4),
        "experiment_round_world_share": round(in_world[0] / wall, 4),
    }
