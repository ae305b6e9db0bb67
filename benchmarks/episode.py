"""Real-time factors of the main job (pick_and_handover) against its physics alone.

- ``episode_rtf``: simulated seconds per wall second of a whole episode of ``pick_and_handover``
  in the dynamic world (tree ticks, planning, control, the person, the physics), as the runner
  reports it (``sim_time_s / wall_time_s``), the best of several runs of the same seeded
  episode — the physics baseline below is a best-of too, so both discount the same noise.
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

The world is built once (as ``hrc run --episodes N`` does); the first episode is a warm-up.
Every episode of a seed is the same episode, so the runs differ only in noise.
"""

from __future__ import annotations

import gc
import time

import mujoco

from orchestrator import load_tree, run
from scenes.world import MujocoWorld


def _rtf(world: MujocoWorld, episodes: int) -> tuple[float, float]:
    """The best real-time factor of ``episodes`` runs of the same episode (seed 0)."""
    tree = load_tree("pick_and_handover")
    run(tree, world=world, seed=0)  # warm-up: imports, first plans, caches
    best = 0.0
    for _ in range(episodes):
        result = run(tree, world=world, seed=0)
        if not result.ok:
            raise RuntimeError(f"pick_and_handover failed in the benchmark: {result.report()['summary']}")
        episode = result.episodes[0]
        best = max(best, episode.sim_time_s / episode.wall_time_s)
    return best, episode.sim_time_s


def _replayed_physics(world: MujocoWorld, repeats: int) -> float:
    """Real-time factor of mj_step alone, driven by the inputs recorded from one episode."""
    tree = load_tree("pick_and_handover")
    world.tape = []
    run(tree, world=world, seed=0)
    tape, world.tape = world.tape, None
    m = world.model
    d = mujoco.MjData(m)
    eq_data = m.eq_data.copy()
    best = float("inf")
    for _ in range(repeats):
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
        best = min(best, total * 1e-9)
    m.eq_data[:] = eq_data
    return len(tape) * m.opt.timestep / best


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
    episodes, repeats = (2, 2) if quick else (7, 5)
    gc.disable()
    try:
        dynamic = MujocoWorld("workcell_demo")
        rtf, sim_time = _rtf(dynamic, episodes)
        physics = _replayed_physics(dynamic, repeats)
        idle = _physics_only(dynamic, sim_time, repeats)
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
    }
