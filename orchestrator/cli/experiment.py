"""``hrc experiment``: a paper's protocol headless, its figures in ``figures.json`` and PNG plots::

    hrc experiment erao --out results/erao --quick   # a paper's protocol (erao, eirl, mrlc, ...)
    hrc experiment erao --resume results/erao        # only the units a stopped run is missing
    hrc experiment mrlc --out results/mrlc --ray auto   # its units as Ray tasks ('[ray]' extra)

A signal stops it once each running episode has closed; the finished units are kept for
``--resume``.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from hrc.errors import UsageError, printable, shown

from ..experiments import EXPERIMENTS, run_experiment, summary
from ..experiments.units import Local, Ray, UnitsFailed
from ..stopping import STOP, Stopped
from .common import EXIT_OK, units_failed
from .progress import ExperimentProgress


def _seed_range(seeds: list[int]) -> str:
    """``0-4`` for five seeds from 0, ``7`` for one."""
    return str(seeds[0]) if len(seeds) == 1 else f"{seeds[0]}-{seeds[-1]}"


def cmd_experiment(args: argparse.Namespace) -> int:
    """``hrc experiment NAME --out DIR`` (or ``--resume DIR``): the run, then its summary."""
    if args.name not in EXPERIMENTS:
        raise UsageError(f"unknown experiment '{args.name}' (experiments: {', '.join(sorted(EXPERIMENTS))})")
    resume = args.resume is not None
    if resume:
        given = [flag for flag, value in (("--quick", args.quick), ("--seeds", args.seeds),
                 ("--participants", args.participants), ("--seed", args.seed or None)) if value]  # fmt: skip
        if given:
            raise UsageError(
                f"--resume takes the run's own settings from {args.resume}/units/run.json; "
                f"leave out {', '.join(given)}"
            )
    backend = Local() if args.ray is None else Ray(args.ray or None)  # a cluster that is not there: now
    out = Path(args.resume if resume else args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out {shown(out)} is a file, not a folder")
    if resume and not out.is_dir():
        raise UsageError(f"--resume {shown(out)}: no such folder")
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise UsageError(f"cannot create {shown(out)}: {exc.strerror}") from None
    if (out / "figures.json").exists():  # said before the run, while it can still be stopped
        print(
            printable(
                f"hrc: warning: {out / 'figures.json'} of an earlier run is replaced when this one ends "
                "(and the plots beside it); give another --out to keep it"
            ),
            file=sys.stderr,
        )
    stopped: Stopped | None = None
    progress = ExperimentProgress()
    try:
        with STOP.handling(immediate=True):  # each run closes its episode, then the experiment stops
            figures = run_experiment(
                args.name,
                out,
                quick=args.quick,
                seed=args.seed,
                progress=progress,
                seeds=args.seeds,
                participants=args.participants,
                backend=backend,
                resume=resume,
            )
    except Stopped as stop:
        stopped = stop
    except UnitsFailed as failed:
        progress.close()
        return units_failed(failed, f"experiment {args.name}", f"hrc experiment {args.name} --resume {out}")
    finally:
        progress.close()
    if stopped is not None:
        kept = len(list((out / "units").glob("*.json"))) - 1 if (out / "units").is_dir() else 0
        print(
            printable(
                f"hrc: experiment {args.name} {stopped.reason} ({stopped.signal_name}); "
                f"{max(0, kept)} finished unit(s) kept in {out / 'units'}: "
                f"'hrc experiment {args.name} --resume {out}' runs the rest"
            ),
            file=sys.stderr,
        )
        return stopped.exit_code
    seeds = figures.get("seeds") or [args.seed]
    runner = figures.get("runner", {})
    resumed = f", {runner['resumed']} of {runner['units']} units resumed" if runner.get("resumed") else ""
    print(
        printable(
            f"{args.name} ({figures.get('mode', 'quick' if args.quick else 'full')}, "
            f"seeds {_seed_range(seeds)}{resumed}): figures in {out}"
        )
    )
    for line in summary(args.name, figures):
        print(line)
    return EXIT_OK
