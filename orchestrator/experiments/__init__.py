"""Paper experiments run headless: ``hrc experiment NAME --out DIR [--quick] [--seed S]``.

Each experiment is a module with a function ``run(out, quick, seed, progress) -> dict`` that
writes ``figures.json`` and its PNG plots into ``out`` and returns the figures, and a function
``summary(figures) -> list[str]``: the lines ``hrc experiment`` prints after it (the command line
knows no experiment's figures). They are imported only when run (they need matplotlib)::

    from hrc.orchestrator.experiments import run_experiment, summary
    figures = run_experiment("erao", Path("out"), quick=True, seed=0, progress=None)
    print("\n".join(summary("erao", figures)))

Under ``hrc experiment``, SIGINT, SIGTERM and SIGHUP stop the experiment: the run in progress
halts its tree, closes its episode and saves its profile, then ``Runner.run`` raises
:class:`~hrc.orchestrator.stopping.Stopped` (a ``BaseException``, like ``KeyboardInterrupt``)
instead of returning, and the command exits 130, 143 or 129. An experiment never catches it: it
never reaches code that would take the stopped run for a finished one.
"""

from __future__ import annotations

import importlib
import io
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from hrc.errors import FileError, UsageError
from hrc.files import write_bytes
from hrc.orchestrator.runner import write_json_atomic
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.world import World, open_world

#: Experiment name -> the module that has its ``run`` and ``summary`` (imported lazily).
EXPERIMENTS: dict[str, str] = {
    "erao": "hrc.orchestrator.experiments.erao",
    "eirl": "hrc.orchestrator.experiments.eirl",
}

Progress = Callable[[str, float], None]


def _module(name: str) -> Any:
    if name not in EXPERIMENTS:
        raise KeyError(f"unknown experiment {name!r}; experiments: {', '.join(sorted(EXPERIMENTS))}")
    return importlib.import_module(EXPERIMENTS[name])


def run_experiment(
    name: str, out: Path, quick: bool = False, seed: int = 0, progress: Progress | None = None
) -> dict[str, Any]:
    """Run experiment ``name`` into folder ``out`` (created if missing); returns its figures."""
    run = _module(name).run
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FileError(f"cannot write in {out}: {exc.strerror or 'not a folder'}") from None
    return run(out, quick, seed, progress or (lambda stage, fraction: None))


def summary(name: str, figures: dict[str, Any]) -> list[str]:
    """What experiment ``name`` says of its ``figures`` in a few lines (``hrc experiment`` prints them)."""
    lines: list[str] = _module(name).summary(figures)
    return lines


def scene_world(tree: TreeSpec, physics: str = "kinematic") -> World:
    """The world of the experiment's shipped tree, in its own scene."""
    if tree.scene is None:
        raise UsageError(f"{tree.file}: the experiment's tree names no 'scene:'")
    return open_world(tree.scene, physics=physics)


def headline(figures: dict[str, Any], keys: Sequence[str]) -> list[str]:
    """``  key: value`` lines for the ``keys`` the figures have (floats to three decimals)."""
    lines = []
    for key in keys:
        if key in figures:
            value = figures[key]
            lines.append(f"  {key}: {value:.3f}" if isinstance(value, float) else f"  {key}: {value}")
    return lines


def figure(width: float, height: float, ncols: int = 1) -> tuple[Any, Any]:
    """A matplotlib figure and its axes for an experiment's plot (no pyplot: no global state and
    no display needed)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=(width, height), dpi=100, layout="constrained")
    return fig, fig.subplots(1, ncols)


def save_figure(fig: Any, path: Path) -> None:
    """Write ``fig`` as a PNG to ``path`` through :func:`hrc.files.write_bytes` (atomic, safe); a
    signal waits until the file is written."""
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    with STOP.deferred():
        write_bytes(path, buffer.getvalue(), what="plot")


def save_figures(path: Path, figures: dict[str, Any]) -> None:
    """Write an experiment's ``figures.json`` (strict JSON, atomic); a signal waits until it is written."""
    with STOP.deferred():
        write_json_atomic(path, figures)
