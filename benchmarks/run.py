"""Run the benchmarks and write their figures as one flat JSON object.

From the repository root::

    python benchmarks/run.py --json bench.json            # the full run
    python benchmarks/run.py --json bench.json --quick    # a short run (a few seconds)
    python benchmarks/run.py --json bench.json --only tick_overhead

Each benchmark is a module of this folder with ``measure(quick: bool) -> dict[str, float | int]``;
to add one, add a line to :data:`BENCHMARKS`. Benchmarks measure and report; they assert nothing
about time. See ``benchmarks/README.md`` for what every figure means.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import math
import os
import platform
import sys
from collections.abc import Callable
from importlib import metadata
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

Measure = Callable[[bool], dict[str, float | int]]


def _lazy(module: str) -> Measure:
    """The ``measure`` function of benchmark module ``module``, imported when first called."""

    def measure(quick: bool) -> dict[str, float | int]:
        return importlib.import_module(module).measure(quick)

    measure.__qualname__ = f"{module}.measure"
    return measure


#: Benchmark name -> measure function, run in this order. One line per benchmark.
BENCHMARKS: dict[str, Measure] = {
    "tick_overhead": _lazy("tick_overhead"),
    "motion": _lazy("motion"),
    "episode": _lazy("episode"),
    "monitor": _lazy("monitor"),
    "video": _lazy("video"),
    "xml_reader": _lazy("xml_reader"),
    "experiment_round": _lazy("experiment_round"),
    "experiment_units": _lazy("experiment_units"),
}


def _importable_orchestrator() -> None:
    """Make ``benchmarks/`` and, unless ``orchestrator`` is installed, the repository root importable."""
    if str(HERE) not in sys.path:
        sys.path.insert(0, str(HERE))
    if importlib.util.find_spec("orchestrator") is None:
        sys.path.insert(0, str(ROOT))


def _environment(quick: bool) -> dict[str, object]:
    try:
        py_trees_version = metadata.version("py_trees")
    except metadata.PackageNotFoundError:
        from py_trees.version import __version__ as py_trees_version
    return {
        "quick": quick,
        "python": platform.python_version(),
        "py_trees": py_trees_version,
        "machine": platform.machine(),
        "cpus": os.cpu_count() or 0,
    }


def run(names: list[str], quick: bool) -> dict[str, object]:
    """Run the benchmarks ``names`` and merge their figures after the environment fields."""
    result = _environment(quick)
    for name in names:
        figures = BENCHMARKS[name](quick)
        for key, value in figures.items():
            if key in result:
                raise RuntimeError(f"benchmark '{name}' reports '{key}', which is already taken")
            if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
                raise RuntimeError(f"benchmark '{name}' reports {key} = {value!r}, not a finite number")
            result[key] = value
    return result


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python benchmarks/run.py",
        description="Run the orchestrator benchmarks and write their figures as one flat JSON object.",
    )
    parser.add_argument("--json", required=True, metavar="FILE", help="where to write the figures")
    parser.add_argument("--quick", action="store_true", help="a short run (fewer, shorter repetitions)")
    parser.add_argument(
        "--only",
        nargs="+",
        choices=list(BENCHMARKS),
        metavar="NAME",
        help="run only these benchmarks (of: " + ", ".join(BENCHMARKS) + ")",
    )
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    args = parser.parse_args(argv)
    out = Path(args.json)
    if not out.parent.is_dir() or out.is_dir():
        parser.error(f"--json {args.json}: not a file in an existing folder")
    _importable_orchestrator()
    names = [name for name in BENCHMARKS if args.only is None or name in args.only]
    result = run(names, args.quick)
    text = json.dumps(result, indent=2) + "\n"
    out.write_text(text, encoding="utf-8")
    sys.stdout.write(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())
