"""A tree's episodes over a grid of settings, participants and seeds, through the experiment runner:
``hrc sweep TREE --participants FILE... --seeds N --set KEY=V1,V2 ... --out DIR``.

Each grid point x participant x seed is a unit (:mod:`~hrc.orchestrator.experiments.units`): the
tree's ``episodes`` episodes, run on this machine's cores or on Ray (``--ray``), kept as it ends and
resumed with ``--resume DIR``. A ``--set`` key is one of

- a blackboard key the tree reads (as ``hrc run --set``): ``--set speed=0.1,0.2``;
- ``policy.NAME.PARAM``, a parameter of the tree's policy ``NAME``: ``--set policy.next_part.alpha=0.1,0.5``;
- ``period``, the control period in simulated seconds: ``--set period=0.02,0.1``.

Values are split at the commas outside brackets and each is read as YAML (``[a, b]`` is one list).
The sweep writes ``units.csv`` and ``units.jsonl`` (a row per unit: the grid point, the
participant, the seed and what its episodes did) and ``summary.csv`` / ``summary.json`` (a row per
grid point: the mean and sd over its units)::

    from hrc.orchestrator.experiments.sweep import run_sweep
    summary = run_sweep("trees/assembly_demo.yaml", Path("out"), grid={"period": [0.02, 0.1]}, seeds=2)
"""

from __future__ import annotations

import csv
import io
import itertools
import json
import time
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import FileError, UsageError, did_you_mean, shown
from hrc.files import write_text
from hrc.orchestrator.experiments import (
    MAX_SEEDS,
    ParticipantFile,
    participant_file,
    policy_variant,
    stats_or_none,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Local, Ray, Unit
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import policy_specs
from hrc.orchestrator.registry import Registry
from hrc.orchestrator.runner import Runner, write_json_atomic
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.treefile import load_tree
from hrc.orchestrator.validation import blackboard_keys
from hrc.orchestrator.world import MemoryWorld, World, open_world
from hrc.policies.registry import policy_kinds

#: The most grid points a sweep runs (the product of its --set lists).
MAX_POINTS = 10_000
#: The measures of a unit that its grid point's summary gives the mean and sd of.
MEASURES = ("success_rate", "sim_time_s", "ticks", "wall_time_s")


class SweepSetup:
    """What a sweep runs, in the form the runner reads (:class:`~hrc.orchestrator.experiments.Setup`'s)."""

    def __init__(self, seeds: Sequence[int], participants: Sequence[ParticipantFile]):
        self.quick, self.mode = False, "sweep"
        self.seeds, self.participants = tuple(seeds), tuple(participants)
        self.seed = self.seeds[0]

    def provenance(self) -> list[dict[str, str]]:
        return [{"name": p.name, "file": str(p.file), "sha256": p.sha256} for p in self.participants]


def split_values(text: str) -> list[str]:
    """``a,[b, c],d`` -> ``["a", "[b, c]", "d"]``: the commas outside brackets and braces split."""
    out, depth, start = [], 0, 0
    for k, ch in enumerate(text):
        depth += ch in "[{"
        depth -= ch in "]}"
        if ch == "," and depth == 0:
            out.append(text[start:k])
            start = k + 1
    out.append(text[start:])
    return [v.strip() for v in out]


def grid_points(grid: Mapping[str, Sequence[Any]]) -> list[dict[str, Any]]:
    """Every combination of the grid's values, the first key slowest."""
    keys = list(grid)
    points = [dict(zip(keys, values, strict=True)) for values in itertools.product(*(grid[k] for k in keys))]
    if len(points) > MAX_POINTS:
        raise UsageError(f"--set: {len(points)} grid points; a sweep runs at most {MAX_POINTS}")
    return points


def apply_point(tree: TreeSpec, point: Mapping[str, Any]) -> tuple[TreeSpec, dict[str, Any], float | None]:
    """The tree with the point's policy parameters, the blackboard values it sets and its control
    period (None: the world's default). Raises :class:`~hrc.errors.UsageError` for a policy or a
    parameter the tree does not have."""
    blackboard: dict[str, Any] = {}
    period: float | None = None
    for key, value in point.items():
        if key == "period":
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not 0.001 <= value <= 1:
                raise UsageError(f"--set period={value!r}: expected simulated seconds from 0.001 to 1")
            period = float(value)
        elif key.startswith("policy."):
            _, name, param = [*key.split(".", 2), "", ""][:3]
            specs = policy_specs(tree)
            if name not in specs:
                raise UsageError(
                    f"--set {key}: {tree.file} has no policy {name!r} "
                    f"(its policies: {', '.join(specs) or 'none'})"
                )
            kind = policy_kinds()[specs[name].kind]
            params = [p.name for p in getattr(kind, "params", ())]
            if param not in params:
                raise UsageError(
                    f"--set {key}: a {specs[name].kind} policy has no parameter {param!r} "
                    f"(its parameters: {', '.join(params)})"
                )
            tree = policy_variant(tree, name, None, **{param: value})
        else:
            blackboard[key] = value
    return tree, blackboard, period


def sweep_unit(
    tree_file: str,
    point: Mapping[str, Any],
    participant: ParticipantFile | None,
    seed: int,
    episodes: int,
    physics: str,
    time_limit_s: float,
) -> dict[str, Any]:
    """One unit of a sweep: the tree's ``episodes`` episodes at ``point`` with ``participant``
    (the tree's own when None) from ``seed``; what they did."""
    tree = load_tree(
        tree_file, blackboard_keys=[k for k in point if k != "period" and not k.startswith("policy.")]
    )
    tree, blackboard, period = apply_point(tree, point)
    world: World
    if tree.scene is None:
        world = MemoryWorld(period or 0.02)
    elif period is None:
        world = open_world(tree.scene, physics=physics)
    else:
        world = open_world(tree.scene, physics=physics, control_period_s=period)
    provide = {PARTICIPANT: participant.open()} if participant is not None else None
    runner = Runner(tree, world=world, time_limit_s=time_limit_s, blackboard=blackboard, provide=provide)
    result = runner.run(episodes, seed)
    STOP.check()  # a signal that stopped the run: the unit is not finished
    failures: dict[str, int] = {}
    for e in result.episodes:
        if not e.ok:
            why = f"{e.failed_node}: {e.failure_reason}" if e.failed_node else e.stop_reason
            failures[why] = failures.get(why, 0) + 1
    n = len(result.episodes)
    return {
        "episodes": n,
        "succeeded": sum(e.ok for e in result.episodes),
        "success_rate": sum(e.ok for e in result.episodes) / n if n else 0.0,
        "sim_time_s": float(np.mean([e.sim_time_s for e in result.episodes])) if n else 0.0,
        "ticks": float(np.mean([e.ticks for e in result.episodes])) if n else 0.0,
        "wall_time_s": float(sum(e.wall_time_s for e in result.episodes)),
        "failures": failures,
    }


def _key(index: int, participant: ParticipantFile | None, seed: int) -> str:
    return f"p{index:04d}-{participant.name if participant else 'tree'}-seed{seed}"


def _cell(value: Any) -> str:
    """A grid value as the CSV shows it (YAML's flow form for lists and maps)."""
    return value if isinstance(value, str) else json.dumps(value)


def run_sweep(
    tree_file: str,
    out: Path,
    grid: Mapping[str, Sequence[Any]],
    participants: Sequence[str | Path] = (),
    seeds: int = 1,
    seed: int = 0,
    episodes: int = 1,
    physics: str = "kinematic",
    time_limit_s: float = 600.0,
    backend: Local | Ray | None = None,
    resume: bool = False,
    progress: Any = None,
) -> list[dict[str, Any]]:
    """Run the sweep into ``out``; returns the summary rows (one per grid point). Every grid point
    is applied to the tree before any unit runs, so that a bad key or value is said at once."""
    if isinstance(seeds, bool) or not 1 <= seeds <= MAX_SEEDS:
        raise UsageError(f"--seeds: expected a whole number from 1 to {MAX_SEEDS}, got {seeds!r}")
    wall_start = time.perf_counter()
    keys = [k for k in grid if k != "period" and not k.startswith("policy.")]
    tree = load_tree(tree_file, blackboard_keys=keys)
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root': it is a file of subtrees, to be included")
    known = blackboard_keys(tree, Registry.default())
    for key in keys:  # as hrc run --set: a typo would be ignored
        if key not in known:
            hint = did_you_mean(key, sorted(known))
            raise UsageError(
                f"--set {key}: {tree.file} never reads or writes key '{key}'" + (f"; {hint}" if hint else "")
            )
    points = grid_points(grid)
    for point in points:
        apply_point(tree, point)
    people = [participant_file(p) for p in participants]
    names = [p.name for p in people]
    if len(set(names)) != len(names):
        raise UsageError("--participants: two profiles have one name; a sweep reports per name")
    setup = SweepSetup([seed + k for k in range(seeds)], people)
    out = Path(out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FileError(f"cannot write in {shown(out)}: {exc.strerror or 'not a folder'}") from None
    ctx = ExperimentRun("sweep", out, setup, progress or (lambda stage, f: None), backend, resume)
    ctx.start(
        {
            "tree": str(Path(tree.file).resolve()) if Path(tree.file).exists() else tree_file,
            "grid": {k: list(v) for k, v in grid.items()},
            "seed": seed,
            "seeds": list(setup.seeds),
            "episodes": episodes,
            "physics": physics,
            "time_limit_s": time_limit_s,
            "participants": setup.provenance(),
            "quick": False,
        }
    )
    tree_path = str(Path(tree.file).resolve()) if Path(tree.file).exists() else tree_file
    who: list[ParticipantFile | None] = list(people) or [None]  # None: the tree's own participant
    cells = [(i, point, person, s) for i, point in enumerate(points) for person in who for s in setup.seeds]
    units = [
        Unit(
            _key(i, person, s),
            sweep_unit,
            (tree_path, point, person, s, episodes, physics, time_limit_s),
            person.name if person else None,
            s,
        )
        for i, point, person, s in cells
    ]
    results = ctx.run_units(units)
    rows = [
        {
            "point": i,
            **{k: point[k] for k in grid},
            "participant": person.name if person else "",
            "seed": s,
            **r,
        }
        for (i, point, person, s), r in zip(cells, results, strict=True)
    ]
    summary = []
    for i, point in enumerate(points):
        mine = [r for r in rows if r["point"] == i]
        row: dict[str, Any] = {"point": i, **point, "units": len(mine)}
        for measure in MEASURES:
            cell = stats_or_none([r[measure] for r in mine])
            row[f"{measure}_mean"], row[f"{measure}_sd"] = cell["mean"], cell["sd"]
        summary.append(row)
    _write_table(out / "units.csv", rows, [*grid])
    _write_lines(out / "units.jsonl", rows)
    _write_table(out / "summary.csv", summary, [*grid])
    figures = ctx.finish(
        {
            "tree": tree.name,
            "grid": dict(grid),
            "hyperparameters": {"episodes": episodes, "physics": physics, "time_limit_s": time_limit_s},
            "points": summary,
        },
        time.perf_counter() - wall_start,
    )
    with STOP.deferred():
        write_json_atomic(out / "summary.json", figures)
    return summary


def _write_table(path: Path, rows: Sequence[Mapping[str, Any]], grid_keys: Sequence[str]) -> None:
    buffer = io.StringIO()
    columns = list(rows[0]) if rows else []
    writer = csv.DictWriter(buffer, columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow(
            {k: (_cell(v) if k in grid_keys or isinstance(v, (dict, list)) else v) for k, v in row.items()}
        )
    with STOP.deferred():
        write_text(path, buffer.getvalue(), what="sweep table")


def _write_lines(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    with STOP.deferred():
        write_text(path, "".join(json.dumps(row) + "\n" for row in rows), what="sweep table")
