"""The benchmark runner runs and reports every figure (it asserts nothing about time), and skips
a benchmark whose optional extra is not installed."""

from __future__ import annotations

import importlib.util
import json
import math
import subprocess
import sys
from importlib import metadata
from pathlib import Path
from types import ModuleType

import pytest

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
    "cli_help_s",
    "cli_validate_all_s",
    "cli_first_tick_s",
    "cli_startup_s",
]


def test_quick_run_writes_every_figure(tmp_path: Path) -> None:
    out = tmp_path / "bench.json"
    done = subprocess.run(
        [sys.executable, "benchmarks/run.py", "--quick", "--json", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,  # a guard against a hang: on a loaded 2-core machine the quick run takes ~3 min
    )
    assert done.returncode == 0, done.stderr
    figures = json.loads(out.read_text(encoding="utf-8"))
    assert json.loads(done.stdout) == figures

    assert figures["quick"] is True
    assert figures["skipped"] == {}  # the test extra brings every benchmark's packages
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


@pytest.fixture
def bench() -> ModuleType:
    """benchmarks/run.py, imported as a module of its own."""
    spec = importlib.util.spec_from_file_location("bench_run", ROOT / "benchmarks" / "run.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_benchmark_whose_extra_is_missing_is_skipped_and_says_which(bench, tmp_path, monkeypatch, capsys):
    real_version = metadata.version

    def version(name: str) -> str:  # as on the base install: no [monitor] extra
        if name in ("starlette", "uvicorn"):
            raise metadata.PackageNotFoundError(name)
        return real_version(name)

    monkeypatch.setattr(metadata, "version", version)
    monkeypatch.setattr(bench, "_importable_orchestrator", lambda: None)  # sys.path stays as it is
    # were it run after all, this one would fail: it is only ever skipped
    monkeypatch.setitem(bench.BENCHMARKS, "monitor", bench._lazy("no_such_benchmark", extra="monitor"))
    out = tmp_path / "bench.json"
    assert bench.main(["--json", str(out), "--quick", "--only", "monitor"]) == 0
    why = "needs the [monitor] extra (starlette, uvicorn not installed): pip install -e '.[monitor]'"
    figures = json.loads(out.read_text(encoding="utf-8"))
    assert figures["skipped"] == {"monitor": why}
    assert not any(key.startswith("monitor_") for key in figures)
    assert capsys.readouterr().err == f"benchmarks: monitor skipped: {why}\n"


def test_the_extras_of_the_benchmarks_are_those_of_pyproject(bench):
    for name, measure in bench.BENCHMARKS.items():
        if measure.extra is not None:  # an extra that pyproject.toml does not declare is a KeyError
            assert bench.missing_extra(name) is None, name  # the test extra has them all
    assert {n for n, m in bench.BENCHMARKS.items() if m.extra} == {"monitor", "monitor_connected", "video"}


def test_a_benchmark_that_finds_no_browser_is_skipped_and_says_why(bench, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(bench, "_importable_orchestrator", lambda: None)
    monkeypatch.setitem(bench.BENCHMARKS, "monitor_connected", lambda quick: {"_skipped": "needs chromium"})
    out = tmp_path / "bench.json"
    assert bench.main(["--json", str(out), "--quick", "--only", "monitor_connected"]) == 0
    figures = json.loads(out.read_text(encoding="utf-8"))
    assert figures["skipped"] == {"monitor_connected": "needs chromium"} and "_skipped" not in figures
    assert capsys.readouterr().err == "benchmarks: monitor_connected skipped: needs chromium\n"
