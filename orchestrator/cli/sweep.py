"""``hrc sweep``: a tree's episodes over a grid of ``--set`` values, participants and seeds, as
units (resumable, on Ray with ``--ray``), and the tables of their success rates::

    hrc sweep jenga_tower --out sweep --set policy.intent.gamma=0.5,0.9 --seeds 5   # units.csv, summary.csv
    hrc sweep jenga_tower --resume sweep
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from hrc.errors import TreeError, UsageError, escape, printable, shown
from hrc.files import read_bytes
from hrc.source import MAX_FILE_BYTES, load_yaml_text

from ..experiments.sweep import run_sweep, split_values
from ..experiments.units import Local, Ray, UnitsFailed
from ..ports import parse_key
from ..stopping import STOP, Stopped
from .common import EXIT_OK, units_failed
from .progress import ExperimentProgress


def _parse_grid(items: Sequence[str]) -> dict[str, list[Any]]:
    """``KEY=V1,V2`` axes of a sweep; each value is read as YAML (the commas inside brackets stay)."""
    grid: dict[str, list[Any]] = {}
    for item in items:
        key, sep, text = item.partition("=")
        if not sep or not key or key in grid:
            what = "given twice" if key in grid else "expected KEY=V1,V2"
            raise UsageError(f"--set {shown(repr(item))}: {what}")
        if key != "period" and not key.startswith("policy.") and parse_key(key) != key:
            raise UsageError(f"--set {key}: a blackboard key like 'part', policy.NAME.PARAM or period")
        values = []
        for value in split_values(text):
            try:
                values.append(load_yaml_text(value, f"--set {key}") if value else "")
            except TreeError as exc:
                raise UsageError(f"--set {key}: {escape(exc.diagnostics[0].message)} in {value!r}") from None
        grid[key] = values
    return grid


def cmd_sweep(args: argparse.Namespace) -> int:
    """``hrc sweep TREE --out DIR`` (or ``--resume DIR``): the units, then a line per grid point."""
    backend = Local() if args.ray is None else Ray(args.ray or None)
    resume = args.resume is not None
    out = Path(args.resume if resume else args.out)
    grid = _parse_grid(args.set)
    if resume:
        given = [
            flag for flag, value in (("--set", args.set), ("--participants", args.participants)) if value
        ]
        if given:
            raise UsageError(
                f"--resume takes the sweep's own settings from its folder; leave out {', '.join(given)}"
            )
        if not out.is_dir():
            raise UsageError(f"--resume {shown(out)}: no such folder")
        record = out / "units" / "run.json"
        if not record.is_file():
            raise UsageError(
                f"--resume {shown(out)}: no sweep to go on with there ({shown(record)} is missing)"
            )
        try:
            asked = json.loads(read_bytes(record, MAX_FILE_BYTES, "run record"))
            tree, grid = asked["tree"], asked["grid"]
            seeds, seed, episodes = len(asked["seeds"]), asked["seed"], asked["episodes"]
            physics, limit = asked["physics"], asked["time_limit_s"]
            people = [p["file"] for p in asked["participants"]]
        except (ValueError, KeyError, TypeError) as exc:
            raise UsageError(
                f"--resume {shown(out)}: {shown(record)} is not a sweep's record ({exc})"
            ) from None
    else:
        tree, seeds, seed, episodes = args.tree, args.seeds, args.seed, args.episodes
        physics, limit, people = args.physics, args.time_limit, args.participants
    progress = ExperimentProgress()
    stopped: Stopped | None = None
    try:
        with STOP.handling(immediate=True):
            summary = run_sweep(
                tree, out, grid, people, seeds, seed, episodes, physics, limit, backend, resume, progress
            )
    except Stopped as stop:
        stopped = stop
    except UnitsFailed as failed:
        progress.close()
        return units_failed(failed, "sweep", f"hrc sweep {args.tree} --resume {out}")
    finally:
        progress.close()
    if stopped is not None:
        again = f"'hrc sweep {args.tree} --resume {out}' runs the rest"
        print(printable(f"hrc: sweep {stopped.reason} ({stopped.signal_name}); {again}"), file=sys.stderr)
        return stopped.exit_code
    print(printable(f"sweep of {tree}: {len(summary)} grid points; tables in {out}"))
    for row in summary:
        point = ", ".join(f"{k}={json.dumps(row[k])}" for k in grid)
        print(
            printable(
                f"  {point or 'the tree as it is'}: success {row['success_rate_mean']:.3f} ± "
                f"{row['success_rate_sd']:.3f} over {row['units']} units"
            )
        )
    return EXIT_OK
