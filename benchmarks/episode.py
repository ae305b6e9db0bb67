"""Real-time factors of the main job (pick_and_handover) against its physics alone.

- ``episode_rtf``: simulated seconds per wall second of a whole episode of ``pick_and_handover``
  in the dynamic world (tree ticks, planning, control, the person, the physics), as the runner
  reports it (``sim_time_s / wall_time_s``), the best of several runs of the same seeded
  episode — the physics baseline below is a best-of too, measured in alternation with the
  episodes, so both discount the same noise.
- ``episode_rtf_physics_only``: the same scene stepped for the same simulated time with
  ``mujoco.mj_step`` alone — no tree, no planning, no controller — replaying, step by step, the
  actuator commands, the person's hand and the welds recorded from an episode, so that the
  physics does the same work (the same contacts, the same grasp) as in the episode. Only the
  ``mj_step`` calls are timed.
- ``episode_rtf_idle_physics``: for comparison, the scene stepped as long with the arm holding
  its home pose: no contacts but the parts resting on the table, so cheaper steps.
- ``episode_overhead_ratio``: ``episode_rtf / episode_rtf_physics_only`` (the target is >= 0.75:
  orchestration, planning and control together cost at most a third on top of physics).
- ``episode_rtf_kinematic`` and ``kinematic_speedup``: the same tree in kinematic mode, and its
  real-time factor over the dynamic one.
- ``episode_sim_time_s``: simulated length of one episode (the same in every run for a seed).
- ``episode_safety_us_per_period`` and ``episode_safety_share``: the world's safety figures
  (:class:`~hrc.scenes.safety.SafetyMonitor`: every period's sample and the figures worked out
  of them, docs/safety.md) in wall microseconds per control period of one episode, and as a share of the
  episode's wall time; the smallest of the episodes timed.

The world is built once (as ``hrc run --episodes N`` does); the first episode is a warm-up.
Every episode of a seed is the same episode, so the runs differ only in noise.
"""

from __future__ import annotations

import gc
import time
from collections.abc import Callable
from typing import Any

import mujoco

from hrc.orchestrator import load_tree, run
from hrc.scenes.world import MujocoWorld


def _episode_rtf(world: MujocoWorld) -> tuple[float, float]:
    """Real-time factor and simulated length of one run of the seeded episode (seed 0)."""
    result = run(load_tree("pick_and_handover"), world=world, seed=0)
    if not result.ok:
        raise RuntimeError(f"pick_and_handover failed in the benchmark: {result.report()['summary']}")
    episode = result.episodes[0]
    return episode.sim_time_s / episode.wall_time_s, episode.sim_time_s


def _rtf(world: MujocoWorld, episodes: int) -> tuple[float, float]:
    """The best real-time factor of ``episodes`` runs of the same episode (seed 0)."""
    _episode_rtf(world)  # warm-up: imports, first plans, caches
    runs = [_episode_rtf(world) for _ in range(episodes)]
    return max(r for r, _ in runs), runs[-1][1]


def _record_tape(world: MujocoWorld) -> list[tuple]:
    """The inputs of every physics step of one episode."""
    world.tape = []
    run(load_tree("pick_and_handover"), world=world, seed=0)
    tape, world.tape = world.tape, None
    return tape


def _replay(world: MujocoWorld, tape: list[tuple], d: mujoco.MjData) -> float:
    """Real-time factor of mj_step alone, driven by the recorded inputs from the episode's start."""
    m = world.model
    eq_data = m.eq_data.copy()
    world.reset(0)  # the episode's start state, copied into a fresh MjData
    d.qpos[:], d.qvel[:], d.mocap_pos[:] = world.data.qpos, world.data.qvel, world.data.mocap_pos
    d.time = 0.0
    mujoco.mj_forward(m, d)
    total = 0
    for ctrl, mocap, active, data in tape:
        d.ctrl[:], d.mocap_pos[:], d.eq_active[:] = ctrl, mocap, active
        m.eq_data[:] = data
        start = time.perf_counter_ns()
        mujoco.mj_step(m, d)
        total += time.perf_counter_ns() - start
    m.eq_data[:] = eq_data
    return len(tape) * m.opt.timestep / (total * 1e-9)


def _episode_and_physics(world: MujocoWorld, rounds: int) -> tuple[float, float, float]:
    """Best episode and best replayed-physics real-time factors, measured in alternation (an
    episode, then its physics, and again) so that a slower or faster stretch of the machine
    affects both alike; and the episode's simulated length."""
    tape = _record_tape(world)
    d = mujoco.MjData(world.model)
    _episode_rtf(world)  # warm-up: imports, first plans, caches
    _replay(world, tape, d)
    best_episode = best_physics = 0.0
    sim_time = 0.0
    for _ in range(rounds):
        rtf, sim_time = _episode_rtf(world)
        best_episode = max(best_episode, rtf)
        best_physics = max(best_physics, _replay(world, tape, d))
    return best_episode, best_physics, sim_time


def _safety_cost(world: MujocoWorld, episodes: int) -> tuple[float, float]:
    """Wall microseconds per control period in the world's safety monitor (its samples and
    figures, timed around each call), and their share of the episode's wall time: the smallest
    of ``episodes`` runs."""
    safety = world.safety
    spent = [0.0]

    def timed(call: Callable[[], Any]) -> Callable[[], Any]:
        def wrapper() -> Any:
            start = time.perf_counter()
            try:
                return call()
            finally:
                spent[0] += time.perf_counter() - start

        return wrapper

    safety.measure = timed(safety.measure)  # type: ignore[method-assign]
    safety.report = timed(safety.report)  # type: ignore[method-assign]
    try:
        best_us, best_share = float("inf"), float("inf")
        for _ in range(episodes):
            spent[0] = 0.0
            episode = run(load_tree("pick_and_handover"), world=world, seed=0).episodes[0]
            best_us = min(best_us, spent[0] / episode.ticks * 1e6)
            best_share = min(best_share, spent[0] / episode.wall_time_s)
    finally:
        del safety.measure, safety.report  # the class's own methods again
    return best_us, best_share


def _physics_only(world: MujocoWorld, sim_time_s: float, repeats: int) -> float:
    m = world.model
    d = mujoco.MjData(m)
    steps = round(sim_time_s / m.opt.timestep)
    best = float("inf")
    for _ in range(repeats):
        mujoco.mj_resetData(m, d)
        d.qpos[world.arm_qpos] = world.robot.home
        d.ctrl[world.arm_act] = world.robot.home
        start = time.perf_counter()
        for _ in range(steps):
            mujoco.mj_step(m, d)
        best = min(best, time.perf_counter() - start)
    return sim_time_s / best


def measure(quick: bool) -> dict[str, float]:
    episodes, repeats = (2, 2) if quick else (15, 5)
    gc.disable()
    try:
        dynamic = MujocoWorld("workcell_demo")
        rtf, physics, sim_time = _episode_and_physics(dynamic, episodes)
        idle = _physics_only(dynamic, sim_time, repeats)
        safety_us, safety_share = _safety_cost(dynamic, episodes)
        kinematic_rtf, _ = _rtf(MujocoWorld("workcell_demo", physics="kinematic"), episodes)
    finally:
        gc.enable()
    return {
        "episode_rtf": round(rtf, 3),
        "episode_rtf_physics_only": round(physics, 3),
        "episode_overhead_ratio": round(rtf / physics, 4),
        "episode_rtf_idle_physics": round(idle, 3),
        "episode_rtf_kinematic": round(kinematic_rtf, 3),
        "kinematic_speedup": round(kinematic_rtf / rtf, 3),
        "episode_sim_time_s": sim_time,
        "episode_safety_us_per_period": round(safety_us, 2),
        "episode_safety_share": round(safety_share, 4),
    }
