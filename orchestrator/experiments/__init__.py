"""Paper experiments run headless: ``hrc experiment NAME --out DIR [--quick] [--seed S]``.

Each experiment is a function ``run(out, quick, seed, progress) -> dict`` that writes
``figures.json`` and its PNG plots into ``out`` and returns the figures. They are imported only
when run (they need matplotlib)::

    from hrc.orchestrator.experiments import run_experiment
    figures = run_experiment("erao", Path("out"), quick=True, seed=0, progress=None)
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path
from typing import Any

#: Experiment name -> "module:function" (imported lazily).
EXPERIMENTS: dict[str, str] = {
    "erao": "hrc.orchestrator.experiments.erao:run",
    "eirl": "hrc.orchestrator.experiments.eirl:run",
}

Progress = Callable[[str, float], None]


def run_experiment(
    name: str, out: Path, quick: bool = False, seed: int = 0, progress: Progress | None = None
) -> dict[str, Any]:
    """Run experiment ``name`` into folder ``out`` (created if missing); returns its figures."""
    if name not in EXPERIMENTS:
        raise KeyError(f"unknown experiment {name!r}; experiments: {', '.join(sorted(EXPERIMENTS))}")
    module_name, _, function = EXPERIMENTS[name].partition(":")
    run = getattr(importlib.import_module(module_name), function)
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    return run(out, quick, seed, progress or (lambda stage, fraction: None))


def figure(width: float, height: float, ncols: int = 1) -> tuple[Any, Any]:
    """A matplotlib figure and its axes for an experiment's plot (no pyplot: no global state and
    no display needed)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    return fig, fig.subplots(1, ncols)
