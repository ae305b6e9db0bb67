"""Paper experiments run headless:
``hrc experiment NAME --out DIR [--quick] [--seed S] [--seeds N] [--participants FILE...] [--ray [ADDRESS]]``
or ``hrc experiment NAME --resume DIR``.

Each experiment is a module with

- ``MODEL``: the participant model its profiles must have (``model: erao``);
- ``PROFILES``: the shipped profiles it runs on when no ``--participants`` are given;
- ``SEEDS``: how many seeds it runs by default, ``{"quick": n, "full": m}``;
- ``run(ctx) -> dict``: declares its units and merges their results into its figures and plots
  (``ctx`` is the :class:`~hrc.orchestrator.experiments.units.ExperimentRun`: its ``setup``, the
  seeds and participant files, its folder ``out``, and ``run_units``, which runs units and keeps
  each one's result as it ends); the runner adds what every ``figures.json`` has and writes it;
- ``summary(figures) -> list[str]``: the lines ``hrc experiment`` prints after it (the command
  line knows no experiment's figures).

They are imported only when run (they need matplotlib)::

    from hrc.orchestrator.experiments import run_experiment, summary
    figures = run_experiment("erao", Path("out"), quick=True, seed=0, seeds=2,
                             participants=["my_person.yaml"])
    print("\n".join(summary("erao", figures)))

Every experiment's ``figures.json`` has, at the top level, ``experiment``, ``mode``, ``seeds`` (the
list of seeds run), ``participants`` (:meth:`Setup.provenance`: each profile's name, file and
SHA-256), ``hyperparameters`` (every setting of the protocol and of its learners), ``wall_time_s``
and ``runner`` (where the units ran, how many, how many resumed, their wall times).

Under ``hrc experiment``, SIGINT, SIGTERM and SIGHUP stop the experiment: the units in progress
halt their trees and close their episodes, then :class:`~hrc.orchestrator.stopping.Stopped` (a
``BaseException``, like ``KeyboardInterrupt``) ends the experiment, and the command exits 130, 143
or 129; every unit finished by then is kept in ``out/units`` for ``--resume``. An experiment never
catches it: it never reaches code that would take the stopped run for a finished one.
"""

from __future__ import annotations

import hashlib
import importlib
import io
import json
import logging
import time
from collections.abc import Callable, Mapping, Sequence
from contextvars import ContextVar
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, FileError, Location, TreeError, UsageError, shown
from hrc.files import read_bytes, write_bytes
from hrc.orchestrator.hri.participant import Participant, open_participant, profiles_dir
from hrc.orchestrator.hri.policyset import PoliciesSection, PolicySpec, policy_specs
from hrc.orchestrator.runner import EpisodeResult, Runner, write_json_atomic
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.world import World, open_world
from hrc.policies.registry import policy_kinds
from hrc.source import MAX_FILE_BYTES

from .units import ExperimentRun, Local, Ray

_log = logging.getLogger("hrc.experiments")

#: Experiment name -> the module that has its ``run`` and ``summary`` (imported lazily).
EXPERIMENTS: dict[str, str] = {
    "erao": "hrc.orchestrator.experiments.erao",
    "eirl": "hrc.orchestrator.experiments.eirl",
    "mrlc": "hrc.orchestrator.experiments.mrlc",
    "tlpc": "hrc.orchestrator.experiments.tlpc",
    "transparency": "hrc.orchestrator.experiments.transparency",
}

Progress = Callable[[str, float], None]


def _module(name: str) -> Any:
    if name not in EXPERIMENTS:
        raise KeyError(f"unknown experiment {name!r}; experiments: {', '.join(sorted(EXPERIMENTS))}")
    return importlib.import_module(EXPERIMENTS[name])


#: The most seeds ``--seeds`` accepts (an experiment runs every participant on each).
MAX_SEEDS = 1000


@dataclass(frozen=True)
class ParticipantFile:
    """A participant profile an experiment runs on: its name (the profile's ``name:``, unique in
    the experiment), its file and the SHA-256 of the file's bytes as read."""

    name: str
    file: Path
    sha256: str
    model: str = field(default="", compare=False)
    #: Where the profile departs from its model's calibration to the paper's people (warnings,
    #: each "FILE:LINE:COL: warning: ..."; see :meth:`Participant.calibration`).
    calibration: tuple[str, ...] = field(default=(), compare=False)

    def open(self) -> Participant:
        """A new participant of this profile (each run gets its own)."""
        return open_participant(str(self.file))


def participant_file(path: str | Path) -> ParticipantFile:
    """The :class:`ParticipantFile` of the profile at ``path`` (its name, its SHA-256, its model in
    ``model``). Raises :class:`~hrc.errors.UsageError`, or a located
    :class:`~hrc.errors.TreeError` for a profile that cannot be read."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"--participants: {shown(path)} is not a file")
    data = read_bytes(path, MAX_FILE_BYTES, "participant profile")
    participant = open_participant(str(path))  # a bad profile raises a located error here
    model = participant.describe().get("model")
    departures = tuple(str(d).splitlines()[0] for d in participant.calibration())
    for line in departures:
        _log.warning("%s", line)
    return ParticipantFile(participant.name, path, hashlib.sha256(data).hexdigest(), str(model), departures)


@dataclass(frozen=True)
class Setup:
    """What an experiment runs: quick or full, its seeds (``seeds[0]`` is ``--seed``) and its
    participants."""

    quick: bool
    seeds: tuple[int, ...]
    participants: tuple[ParticipantFile, ...]

    @property
    def seed(self) -> int:
        return self.seeds[0]

    @property
    def mode(self) -> str:
        return "quick" if self.quick else "full"

    def provenance(self) -> list[dict[str, Any]]:
        """The ``participants`` entry of ``figures.json`` (and of the run's record): each profile's
        name, file, SHA-256 and ``calibration``, its departures from the calibration (warnings)."""
        return [
            {"name": p.name, "file": str(p.file), "sha256": p.sha256, "calibration": list(p.calibration)}
            for p in self.participants
        ]


def make_setup(
    name: str,
    quick: bool = False,
    seed: int = 0,
    seeds: int | None = None,
    participants: Sequence[str | Path] | None = None,
) -> Setup:
    """The :class:`Setup` of experiment ``name``: ``seeds`` seeds from ``seed`` on (default: the
    experiment's ``SEEDS``), on the ``participants`` profile files (default: its shipped
    ``PROFILES``). Raises :class:`~hrc.errors.UsageError` or a located
    :class:`~hrc.errors.TreeError` for a profile that cannot be read, is of another model, or has
    the name of another one."""
    module = _module(name)
    n = module.SEEDS["quick" if quick else "full"] if seeds is None else seeds
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= MAX_SEEDS:
        raise UsageError(f"--seeds: expected a whole number from 1 to {MAX_SEEDS}, got {n!r}")
    files = [profiles_dir() / f"{p}.yaml" for p in module.PROFILES] if participants is None else participants
    if not files:
        raise UsageError(f"experiment {name} needs at least one participant profile")
    chosen: list[ParticipantFile] = []
    for entry in files:
        path = Path(entry)
        chosen_file = participant_file(path)
        model = chosen_file.model
        if model != module.MODEL:
            raise TreeError(
                [
                    Diagnostic(
                        Location(str(path), 1, 1),
                        f"experiment {name} runs '{module.MODEL}' participants; this profile is "
                        f"of model {model!r}",
                        f"give profiles with 'model: {module.MODEL}'",
                    )
                ]
            )
        for other in chosen:
            if other.name == chosen_file.name:
                raise UsageError(
                    f"--participants: {shown(path)} and {shown(other.file)} are both "
                    f"named {chosen_file.name!r}; an experiment reports per name"
                )
        chosen.append(chosen_file)
    return Setup(quick, tuple(seed + k for k in range(n)), tuple(chosen))


def run_experiment(
    name: str,
    out: Path,
    quick: bool = False,
    seed: int = 0,
    progress: Progress | None = None,
    *,
    seeds: int | None = None,
    participants: Sequence[str | Path] | None = None,
    backend: Local | Ray | None = None,
    resume: bool = False,
) -> dict[str, Any]:
    """Run experiment ``name`` into folder ``out`` (created if missing); returns its figures.

    ``seeds``: how many seeds, from ``seed`` on (default: the experiment's); ``participants``:
    the profile files to run on (default: its shipped profiles), see :func:`make_setup`;
    ``backend``: where its units run (default: this machine's cores); ``resume``: go on with the
    run in ``out`` (its settings are read from ``out/units/run.json``, the arguments above are
    not used; see :func:`resumed_arguments`)."""
    wall_start = time.perf_counter()
    out = Path(out)
    if resume:
        asked = resumed_arguments(name, out)
        quick, seed, seeds, participants = asked["quick"], asked["seed"], len(asked["seeds"]), asked["files"]
    setup = make_setup(name, quick, seed, seeds, participants)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise FileError(f"cannot write in {out}: {exc.strerror or 'not a folder'}") from None
    ctx = ExperimentRun(name, out, setup, progress or (lambda stage, fraction: None), backend, resume)
    ctx.start(
        {
            "quick": setup.quick,
            "seed": setup.seed,
            "seeds": list(setup.seeds),
            "participants": setup.provenance(),
        }
    )
    module = _module(name)
    mode = QUICK_RUN.set(setup.quick)
    try:
        figures = ctx.finish(module.run(ctx), time.perf_counter() - wall_start)
    finally:
        QUICK_RUN.reset(mode)
    save_figures(out / "figures.json", figures)
    return figures


def resumed_arguments(name: str, out: Path) -> dict[str, Any]:
    """What the run in ``out`` was asked (``out/units/run.json``): ``quick``, ``seed``, ``seeds``
    and the participant ``files``. Raises :class:`~hrc.errors.UsageError` when there is no run of
    experiment ``name`` there."""
    record = Path(out) / "units" / "run.json"
    if not record.is_file():
        raise UsageError(f"--resume {shown(out)}: no run to go on with there ({shown(record)} is missing)")
    try:
        asked = json.loads(read_bytes(record, MAX_FILE_BYTES, "run record"))
        experiment = asked["experiment"]
        arguments = {
            "quick": bool(asked["quick"]),
            "seed": int(asked["seed"]),
            "seeds": [int(s) for s in asked["seeds"]],
            "files": [Path(p["file"]) for p in asked["participants"]],
        }
    except (ValueError, KeyError, TypeError) as exc:
        raise UsageError(f"--resume {shown(out)}: {shown(record)} is not a run record ({exc})") from None
    if experiment != name:
        raise UsageError(
            f"--resume {shown(out)}: the run there is of experiment {experiment!r}, not {name!r}"
        )
    return arguments


def summary(name: str, figures: dict[str, Any]) -> list[str]:
    """What experiment ``name`` says of its ``figures`` in a few lines (``hrc experiment`` prints them)."""
    lines: list[str] = _module(name).summary(figures)
    return lines


def scene_world(tree: TreeSpec, physics: str = "kinematic", period_s: float | None = None) -> World:
    """The world of the experiment's shipped tree, in its own scene (``period_s``: the control
    period, the world's default when None)."""
    if tree.scene is None:
        raise UsageError(f"{tree.file}: the experiment's tree names no 'scene:'")
    if period_s is None:
        return open_world(tree.scene, physics=physics)
    return open_world(tree.scene, physics=physics, control_period_s=period_s)


def drive(
    runner: Runner,
    seed: int,
    go_on: Callable[[EpisodeResult], bool],
    start: Callable[[], None] | None = None,
    most: int = 10_000,
) -> None:
    """Run episodes of one run until ``go_on`` says stop, as :meth:`Runner.run` runs them (the
    same seeds, sessions and signal handling), but for as long as the experiment needs.
    ``start`` runs once the run's sessions have started (its policies exist), before the first
    episode. An episode that does not finish (an error, a stop) raises."""
    with STOP.deferred():  # a stop (a signal) is raised in the tick loop only
        for session in runner.sessions:
            session.start_run(seed)
        try:
            if start is not None:
                start()
            index = 0
            while STOP.requested is None:
                result = runner.run_episode(index, seed)
                if runner.save_error is not None:  # what the phase learned could not be kept
                    raise FileError(runner.save_error)
                if result.stop_reason != "finished":
                    raise RuntimeError(
                        f"{runner.tree.name}: episode {index} {result.stop_reason}: {result.error}"
                    )
                index += 1
                if not go_on(result):
                    break
                if index > most:
                    raise RuntimeError(f"{runner.tree.name}: the phase did not end in {most} episodes")
        finally:
            runner.world.close()
            for session in runner.sessions:
                session.end_run()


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


#: Whether the plots being drawn are a quick run's (set by :func:`run_experiment` for its run).
QUICK_RUN: ContextVar[bool] = ContextVar("QUICK_RUN", default=False)
#: The mark of a quick run's plot: its figures are not the protocol's.
QUICK_MARK = "QUICK RUN: a reduced protocol for CI, not the paper's numbers"


def clipped(means: Sequence[float | None], sds: Sequence[float | None], low: float = 0.0,
            high: float = 1.0) -> np.ndarray:  # fmt: skip
    """Error bars ``mean ± sd`` cut at what the quantity allows (a rate: 0 and 1; a count or a
    time: 0 and ``inf``), as matplotlib's ``yerr`` (two rows: below, above)::

        >>> clipped([0.9, 0.1], [0.2, 0.05]).round(2).tolist()
        [[0.2, 0.05], [0.1, 0.05]]
    """
    m = np.array([np.nan if v is None else v for v in means], float)
    s = np.array([0.0 if v is None else v for v in sds], float)
    return np.vstack([np.clip(np.minimum(s, m - low), 0, None), np.clip(np.minimum(s, high - m), 0, None)])


def save_figure(fig: Any, path: Path, note: str = "") -> None:
    """Write ``fig`` as a PNG to ``path`` and as an SVG beside it, through
    :func:`hrc.files.write_bytes` (atomic, safe; a signal waits until they are written). ``note``
    (the sample size and what the error bars are) is printed under the plot, and a quick run's
    plot is marked as such (:data:`QUICK_RUN`)."""
    if QUICK_RUN.get():
        fig.text(0.5, 0.5, "QUICK RUN", fontsize=40, color="red", alpha=0.12, ha="center", va="center",
                 rotation=20, weight="bold")  # fmt: skip
        note = f"{QUICK_MARK}. {note}" if note else QUICK_MARK
    if note:
        fig.supxlabel(note, fontsize=7, color="0.25", wrap=True)
    import matplotlib

    for fmt, target in (("png", path), ("svg", path.with_suffix(".svg"))):
        buffer = io.BytesIO()
        with matplotlib.rc_context({"svg.fonttype": "none"}):  # the SVG's text stays text, to edit
            fig.savefig(buffer, format=fmt, metadata={"Date": None} if fmt == "svg" else None)
        with STOP.deferred():
            write_bytes(target, buffer.getvalue(), what="plot")


def save_figures(path: Path, figures: dict[str, Any]) -> None:
    """Write an experiment's ``figures.json`` (strict JSON, atomic); a signal waits until it is written."""
    with STOP.deferred():
        write_json_atomic(path, figures)


def policy_variant(tree: TreeSpec, policy: str, kind: str | None = None, **params: Any) -> TreeSpec:
    """The tree with its policy ``policy`` of ``kind`` (the tree's own when None), with ``params``
    over the tree's own (which a different kind does not keep)."""
    spec = policy_specs(tree)[policy]
    merged = {**(dict(spec.params) if kind in (None, spec.kind) else {}), **params}
    return PoliciesSection.replaced(
        tree, {policy: PolicySpec(policy, kind or spec.kind, spec.loc, spec.kind_loc, merged)}
    )


def policy_config(tree: TreeSpec, policy: str) -> dict[str, Any]:
    """Every parameter of the tree's policy ``policy`` as it runs (the tree's over its kind's
    defaults) and its ``kind``: what ``figures.json``'s ``hyperparameters`` record of a learner."""
    spec = policy_specs(tree)[policy]
    return {"kind": spec.kind, **policy_kinds()[spec.kind](None, **spec.params).config}


def copy_state(state: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of a policy's state that later learning cannot change (its arrays copied)."""
    return {k: (np.array(v, copy=True) if isinstance(v, np.ndarray) else v) for k, v in state.items()}


def sd(values: Sequence[float]) -> float:
    """The sample standard deviation (0 for fewer than two values)."""
    return float(np.std(values, ddof=1)) if len(values) > 1 else 0.0


def stats(values: Sequence[float]) -> dict[str, Any]:
    """``{"mean", "sd", "n"}`` of ``values`` (at least one)."""
    return {"mean": float(np.mean(values)), "sd": sd(values), "n": len(values)}


def stats_or_none(values: Sequence[float]) -> dict[str, Any]:
    """:func:`stats`, or ``{"mean": None, "sd": None, "n": 0}`` of no values."""
    return stats(values) if values else {"mean": None, "sd": None, "n": 0}


def keyed_stats(
    runs: Sequence[Mapping[str, Any]],
    people: Sequence[str],
    measure: Callable[[Mapping[str, Any]], Any],
    field: str,
    groups: Sequence[str],
) -> dict[str, Any]:
    """A figure of ``measure`` by the runs' ``field`` (a learner, a condition): for each group its
    mean and sd over participants and seeds, and the same per participant beside it; a run the
    measure gives None for is left out::

        {"dqfd": {"mean": .., "sd": .., "n": ..}, ..., "per_participant": {"tlpc_01": {"dqfd": ..}}}
    """

    def of(group: str, person: str | None) -> dict[str, Any]:
        mine = [r for r in runs if r[field] == group and (person is None or r["person"] == person)]
        return stats_or_none([v for v in map(measure, mine) if v is not None])

    out: dict[str, Any] = {group: of(group, None) for group in groups}
    out["per_participant"] = {name: {group: of(group, name) for group in groups} for name in people}
    return out
