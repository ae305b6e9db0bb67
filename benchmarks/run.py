"""Run the benchmarks and write their figures as one flat JSON object.

From the repository root::

    python benchmarks/run.py --json bench.json            # the full run
    python benchmarks/run.py --json bench.json --quick    # a short run (a few seconds)
    python benchmarks/run.py --json bench.json --only tick_overhead

Each benchmark is a module of this folder with ``measure(quick: bool) -> dict[str, float | int]``;
to add one, add a line to :data:`BENCHMARKS`. Benchmarks measure and report; they assert nothing
about time. See ``benchmarks/README.md`` for what every figure means.

A benchmark that needs an optional extra of pyproject.toml (``_lazy("monitor", extra="monitor")``)
runs on the base install too: when a package of its extra is not installed, it is skipped, and
the object's ``skipped`` mapping (always there, ``{}`` when nothing was) says so under the
benchmark's name, as stderr does::

    "skipped": {"video": "needs the [video] extra (imageio not installed): pip install -e '.[video]'"}

Its figures are then missing from the object; every figure there is a finite number. A benchmark
that needs more than a package (``monitor_connected`` needs a browser) returns
``{"_skipped": "why"}`` when it is missing, and is skipped the same way.
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import math
import os
import platform
import re
import sys
import tomllib
from collections.abc import Callable
from importlib import metadata
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent

Measure = Callable[[bool], dict[str, float | int]]


class _Lazy:
    """The ``measure`` function of benchmark module ``module``, imported when first called;
    ``extra``: the optional extra (``[project.optional-dependencies]``) it needs, if any."""

    def __init__(self, module: str, extra: str | None = None):
        self.module, self.extra = module, extra

    def __call__(self, quick: bool) -> dict[str, float | int]:
        figures: dict[str, float | int] = importlib.import_module(self.module).measure(quick)
        return figures


def _lazy(module: str, extra: str | None = None) -> Measure:
    return _Lazy(module, extra)


#: Benchmark name -> measure function, run in this order. One line per benchmark.
BENCHMARKS: dict[str, Measure] = {
    "tick_overhead": _lazy("tick_overhead"),
    "motion": _lazy("motion"),
    "episode": _lazy("episode"),
    "monitor": _lazy("monitor", extra="monitor"),
    "monitor_connected": _lazy("monitor_connected", extra="monitor"),
    "video": _lazy("video", extra="video"),
    "xml_reader": _lazy("xml_reader"),
    "experiment_round": _lazy("experiment_round"),
    "experiment_units": _lazy("experiment_units"),
    "cli_startup": _lazy("cli_startup"),
}


def _installed(distribution: str) -> bool:
    try:
        metadata.version(distribution)
    except metadata.PackageNotFoundError:
        return False
    return True


def missing_extra(benchmark: str) -> str | None:
    """Why ``benchmark`` cannot run here: ``needs the [EXTRA] extra (... not installed): pip install
    -e '.[EXTRA]'``, or None when it can (it needs no extra, or its extra's packages are installed).
    The extra's packages are read from pyproject.toml."""
    extra = getattr(BENCHMARKS[benchmark], "extra", None)
    if extra is None:
        return None
    with open(ROOT / "pyproject.toml", "rb") as file:
        requirements = tomllib.load(file)["project"]["optional-dependencies"][extra]
    names = [re.split(r"[^A-Za-z0-9._-]", requirement.strip(), maxsplit=1)[0] for requirement in requirements]
    missing = [name for name in names if not _installed(name)]
    if not missing:
        return None
    return f"needs the [{extra}] extra ({', '.join(missing)} not installed): pip install -e '.[{extra}]'"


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
    """Run the benchmarks ``names`` and merge their figures after the environment fields; one
    whose extra is not installed is skipped, and ``skipped`` says why."""
    result = _environment(quick)
    skipped: dict[str, str] = {}
    result["skipped"] = skipped
    for name in names:
        why = missing_extra(name)
        if why is not None:
            skipped[name] = why
            print(f"benchmarks: {name} skipped: {why}", file=sys.stderr)
            continue
        figures = BENCHMARKS[name](quick)
        if "_skipped" in figures:  # what it needs beyond an extra (a browser) is not here
            skipped[name] = str(figures["_skipped"])
            print(f"benchmarks: {name} skipped: {skipped[name]}", file=sys.stderr)
            continue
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
