"""The benchmark runner runs and reports every figure (it asserts nothing about time)."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent

SIZES = (10, 100, 1000)
FIGURES = [
    "tick_overhead_ratio",
    "tick_overhead_ratio_10",
    "tick_overhead_ratio_1000",
    *(f"{figure}_{n}" for n in SIZES for figure in ("tick_us_yaml", "tick_us_handbuilt")),
    *(f"tick_us_per_node_yaml_{n}" for n in SIZES),
    *(f"tree_nodes_{n}" for n in SIZES),
    "build_ms_yaml_100",
    "monitor_overhead_ratio",
    "monitor_overhead_ratio_cpu",
    "monitor_overhead_ratio_no_scene",
    "monitor_events_per_episode",
    "tick_us_yaml_logged_100",
    "log_events_per_tick_100",
    "plan_latency_ms_median",
    "plan_latency_ms_p90",
    "ik_ms_median",
    "trajectory_ms_median",
    "dynamics_ms_median",
    "episode_rtf",
    "episode_rtf_physics_only",
    "episode_overhead_ratio",
    "episode_rtf_idle_physics",
    "episode_rtf_kinematic",
    "kinematic_speedup",
    "episode_sim_time_s",
    "episode_safety_us_per_period",
    "episode_safety_share",
    "video_ms_per_frame",
    "video_ms_scene",
    "video_ms_draw",
    "video_ms_read",
    "video_ms_encode",
    "video_ms_per_frame_fast",
    "video_ms_per_frame_high",
    "video_setup_ms",
    "xml_validate_s_per_mb",
    "xml_validate_s_per_mb_attributes",
    "xml_validate_s_per_mb_nodes",
    "xml_validate_linearity_attributes",
    "xml_validate_linearity_nodes",
    "experiment_round_ms",
    "experiment_round_ticks",
    "experiment_tick_ms",
    "experiment_round_world_share",
    "unit_wall_s_erao_pretrain",
    *(
        f"{figure}_{name}"
        for name in ("erao", "eirl", "mrlc", "tlpc", "transparency")
        for figure in ("unit_wall_s", "units_per_participant", "sweep_1000_participants_core_h")
    ),
]


def test_quick_run_writes_every_figure(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    done = subprocess.run(
        [sys.executable, "benchmarks/run.py", "--quick", "--json", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert done.returncode == 0, done.stderr
    figures = json.loads(out.read_text(encoding="utf-8"))
    assert json.loads(done.stdout) == figures

    assert figures["quick"] is True
    for key in ("python", "py_trees", "machine"):
        assert isinstance(figures[key], str) and figures[key], key
    assert isinstance(figures["cpus"], int) and figures["cpus"] > 0

    missing = [key for key in FIGURES if key not in figures]
    assert not missing, f"missing figures: {missing}"
    for key in FIGURES:
        value = figures[key]
        assert isinstance(value, int | float) and not isinstance(value, bool), (key, value)
        assert math.isfinite(value) and value > 0, (key, value)
    for n in SIZES:
        assert isinstance(figures[f"tree_nodes_{n}"], int)
