"""The experiment runner: an experiment's units, run on this machine's cores or on a Ray cluster,
each kept in a file of its own the moment it ends, so that a run stopped, crashed or half failed
goes on with ``--resume`` from where it got.

An experiment's ``run(ctx)`` declares its units and merges their results into its figures; the
:class:`ExperimentRun` ``ctx`` does the rest::

    def run(ctx: ExperimentRun) -> dict[str, Any]:
        units = [
            Unit(f"{p.name}-seed{s}", one_session, (p, s, settings), participant=p.name, seed=s)
            for p in ctx.setup.participants
            for s in ctx.setup.seeds
        ]
        results = ctx.run_units(units)  # in unit order, each a dict
        return {"hyperparameters": ..., "per_participant": merge(results)}

A unit is one call ``fn(*args) -> dict``: a module-level function (a worker process or a Ray task
imports it by name) of plain arguments, seeded by them alone, so that the same unit gives the same
result wherever it runs. Its file ``DIR/units/KEY.json`` holds the result in a typed JSON
(:func:`encode`: arrays, tuples and non-text keys kept exactly; nothing is pickled) with the
digest of its inputs; a unit whose file is there with the same digest is not run again. Every
result the experiment merges is read back through the same codec, fresh or resumed, so that a
resumed run's figures are the fresh run's.

``DIR/units/run.json`` records what the run was asked (the experiment, quick or full, the seeds,
the participant files and their SHA-256); ``--resume DIR`` reads it and runs the units missing.
A unit that raises is reported with its participant and seed once the other units of its stage
have finished (:class:`UnitsFailed`); a stop (a signal) keeps every finished unit.
"""

from __future__ import annotations

import base64
import hashlib
import json
import math
import multiprocessing
import os
import signal
import socket
import time
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import FileError, UsageError, shown
from hrc.files import read_bytes
from hrc.orchestrator.runner import write_json_atomic
from hrc.orchestrator.stopping import STOP, Stopped

Progress = Callable[[str, float], None]

#: The tag of a typed value in a unit's file (a dict with this one key).
TAG = "$hrc"
#: The file name a unit's key must make (it is the file's stem).
KEY_CHARS = set("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.-")
#: A unit file larger than this is not read back (the largest, an MRLC learner's weights, is ~1 MB).
MAX_UNIT_BYTES = 256 * 1024 * 1024


# -- the typed JSON of a unit's result ----------------------------------------------------------


def encode(value: Any) -> Any:
    """``value`` as strict JSON that :func:`decode` turns back into an equal value: ``None``,
    ``bool``, ``int``, ``float`` (NaN and infinities too), ``str``, lists, tuples, dicts (of any
    hashable keys this codec knows), numpy arrays and scalars. Raises ``TypeError`` for anything
    else (a unit returns data, not objects)::

        >>> decode(encode({"q": np.zeros((2, 3)), (1, "a"): (0.5, float("nan"))}))["q"].shape
        (2, 3)
    """
    if value is None or isinstance(value, (bool, str)):
        return value
    if isinstance(value, (int, np.integer)) and not isinstance(value, np.bool_):
        return int(value)
    if isinstance(value, (float, np.floating)):
        f = float(value)
        return f if math.isfinite(f) else {TAG: "float", "v": repr(f)}
    if isinstance(value, np.bool_):
        return {TAG: "npbool", "v": bool(value)}
    if isinstance(value, np.ndarray):
        if value.dtype.kind not in "biuf":
            raise TypeError(f"an array of {value.dtype} cannot be kept in a unit's file")
        data = np.ascontiguousarray(value)
        return {
            TAG: "array",
            "dtype": data.dtype.str,
            "shape": list(data.shape),
            "data": base64.b64encode(data.tobytes()).decode("ascii"),
        }
    if isinstance(value, list):
        return [encode(v) for v in value]
    if isinstance(value, tuple):
        return {TAG: "tuple", "v": [encode(v) for v in value]}
    if isinstance(value, dict):
        if all(isinstance(k, str) for k in value) and TAG not in value:
            return {k: encode(v) for k, v in value.items()}
        return {TAG: "dict", "v": [[encode(k), encode(v)] for k, v in value.items()]}
    raise TypeError(f"a {type(value).__name__} cannot be kept in a unit's file")


def decode(value: Any) -> Any:
    """The value :func:`encode` made ``value`` of."""
    if isinstance(value, list):
        return [decode(v) for v in value]
    if not isinstance(value, dict):
        return value
    tag = value.get(TAG)
    if tag is None:
        return {k: decode(v) for k, v in value.items()}
    if tag == "float":
        return float(value["v"])
    if tag == "npbool":
        return np.bool_(value["v"])
    if tag == "tuple":
        return tuple(decode(v) for v in value["v"])
    if tag == "dict":
        return {_hashable(decode(k)): decode(v) for k, v in value["v"]}
    if tag == "array":
        raw = base64.b64decode(value["data"], validate=True)
        return np.frombuffer(raw, dtype=np.dtype(value["dtype"])).reshape(value["shape"]).copy()
    raise ValueError(f"unknown tag {tag!r}")


def _hashable(key: Any) -> Any:
    return tuple(_hashable(k) for k in key) if isinstance(key, (list, tuple)) else key


def digest(value: Any, root: Path | None = None) -> str:
    """The SHA-256 of a unit's inputs: its function's name and its arguments, a participant by
    its name and its file's SHA-256, a path inside ``root`` (the run's folder) relative to it."""
    text = json.dumps(_canonical(value, root), sort_keys=True, separators=(",", ":"))
    return hashlib.sha256(text.encode()).hexdigest()


def _canonical(value: Any, root: Path | None) -> Any:
    if callable(value) and hasattr(value, "__qualname__"):
        return {"fn": f"{value.__module__}.{value.__qualname__}"}
    if hasattr(value, "sha256") and hasattr(value, "name"):  # a ParticipantFile
        return {"participant": value.name, "sha256": value.sha256}
    if isinstance(value, Path):
        if root is not None and value.resolve().is_relative_to(root.resolve()):
            return {"in_run": value.resolve().relative_to(root.resolve()).as_posix()}
        return {"path": value.as_posix()}
    if isinstance(value, (list, tuple)):
        return [_canonical(v, root) for v in value]
    if isinstance(value, Mapping):
        items = sorted(value.items(), key=lambda kv: repr(kv[0]))
        return [[_canonical(k, root), _canonical(v, root)] for k, v in items]
    if hasattr(value, "__dataclass_fields__"):
        return {type(value).__name__: _canonical(vars(value), root)}
    return encode(value)


# -- units ----------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Unit:
    """One call ``fn(*args)`` of an experiment: its ``key`` (unique in the run, letters, digits,
    ``_ . -``: its file's name), and the participant and seed it runs (for the reports)."""

    key: str
    fn: Callable[..., dict[str, Any]]
    args: tuple[Any, ...]
    participant: str | None = None
    seed: int | None = None

    def __post_init__(self) -> None:
        if not self.key or not set(self.key) <= KEY_CHARS or self.key.startswith("."):
            raise ValueError(f"unit key {self.key!r}: letters, digits and '_ . -' only")

    @property
    def who(self) -> str:
        """``participant cautious, seed 3`` (what it has of the two)."""
        parts = [f"participant {self.participant}"] if self.participant else []
        parts += [f"seed {self.seed}"] if self.seed is not None else []
        return ", ".join(parts) or "no participant"


@dataclass
class Failure:
    """A unit that raised: the unit, the exception's one-line text and its traceback."""

    unit: Unit
    error: str
    trace: str

    def line(self) -> str:
        return f"unit {self.unit.key} ({self.unit.who}) raised {self.error}"


class UnitsFailed(Exception):
    """Some units raised (the others of their stage finished and are kept)."""

    def __init__(self, failures: Sequence[Failure], kept: int, folder: Path):
        self.failures, self.kept, self.folder = list(failures), kept, folder
        super().__init__(f"{len(self.failures)} unit(s) failed")


@dataclass
class Tally:
    """What a run's units did: how many, how many were read back from an earlier run, and each
    run unit's wall time (``runner`` in ``figures.json``)."""

    units: int = 0
    resumed: int = 0
    unit_wall_s: list[float] = field(default_factory=list)

    def figures(self, backend: Any) -> dict[str, Any]:
        walls = self.unit_wall_s
        nodes = getattr(backend, "nodes", None)
        return {
            "backend": backend.name,
            **({"nodes": len(nodes)} if nodes is not None else {}),
            "units": self.units,
            "resumed": self.resumed,
            "ran": len(walls),
            "unit_wall_s": {
                "mean": round(float(np.mean(walls)), 3) if walls else None,
                "max": round(max(walls), 3) if walls else None,
                "total": round(sum(walls), 3),
            },
        }


# -- where units run ------------------------------------------------------------------------------


Outcome = tuple[int, Any, str | None, str, float]  # index, encoded result, error, trace, wall s


def _call(fn: Callable[..., dict[str, Any]], args: tuple[Any, ...]) -> tuple[Any, str | None, str, float]:
    """Run one unit: its encoded result or its error, and its wall time."""
    start = time.perf_counter()
    try:
        result = encode(fn(*args))
    except Exception as exc:  # reported with the unit's participant and seed; the others go on
        return None, f"{type(exc).__name__}: {exc}", traceback.format_exc(), time.perf_counter() - start
    return result, None, "", time.perf_counter() - start


class Local:
    """This machine's cores: forked worker processes (in this process when one core or one unit)."""

    def __init__(self, workers: int | None = None):
        self.workers = workers or os.cpu_count() or 1

    @property
    def name(self) -> str:
        return f"local ({self.workers} processes)"

    def run(self, units: Sequence[Unit], running: Callable[[int], None]) -> Iterator[Outcome]:
        workers = min(len(units), self.workers)
        if workers <= 1:
            for k, unit in enumerate(units):
                running(1)
                result, error, trace, wall = _call(unit.fn, unit.args)
                yield k, result, error, trace, wall
            return
        pool = ProcessPoolExecutor(
            workers, mp_context=multiprocessing.get_context("fork"), initializer=_worker_start
        )
        try:
            pending: dict[Future[Any], int] = {
                pool.submit(_job, u.fn, u.args): k for k, u in enumerate(units)
            }
            while pending:
                running(min(workers, len(pending)))
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for future in sorted(done, key=pending.__getitem__):
                    result, error, trace, wall = future.result()
                    yield pending.pop(future), result, error, trace, wall
        except BaseException:  # a stop (a signal to this process), or the loop left early
            _stop_workers(pool)
            raise
        pool.shutdown()


class Ray:
    """Ray tasks, one CPU each, on the cluster at ``address`` (``None``: the Ray this machine
    runs, else one started here for the run; ``auto``: the cluster this machine's ``ray start``
    joined). Needs ``pip install
    'hrc-orchestrator[ray]'``; every node needs the same hrc and, for the experiments whose
    units write beside their results (ERAO, eIRL: policy tables and event logs), the same folder
    (a shared file system)."""

    def __init__(self, address: str | None = None):
        try:
            import ray
        except ImportError:
            raise UsageError(
                "--ray needs Ray: pip install 'hrc-orchestrator[ray]' (or pip install 'ray==2.60.*')"
            ) from None
        _answers(address)
        self.ray, self.address = ray, address
        self.nodes: set[str] = set()  # the Ray nodes that ran a unit

    @property
    def name(self) -> str:
        return f"ray ({self.address or 'local'})"

    def run(self, units: Sequence[Unit], running: Callable[[int], None]) -> Iterator[Outcome]:
        ray = self.ray
        started_here = not ray.is_initialized()
        if started_here:
            try:
                ray.init(
                    address=self.address,
                    include_dashboard=False,
                    log_to_driver=False,
                    logging_level="ERROR",
                    configure_logging=False,
                )
            except (ConnectionError, ValueError, RuntimeError) as exc:
                raise UsageError(f"--ray {self.address or ''}: {exc}".replace("  ", " ")) from None
        remote = ray.remote(num_cpus=1, max_retries=0)(_ray_call)
        refs = {remote.remote(u.fn, u.args): k for k, u in enumerate(units)}
        try:
            while refs:
                cpus = int(ray.cluster_resources().get("CPU", 1))
                running(min(cpus, len(refs)))
                done, _ = ray.wait(list(refs), num_returns=1)
                for ref in done:
                    result, error, trace, wall, node = ray.get(ref)
                    self.nodes.add(node)
                    yield refs.pop(ref), result, error, trace, wall
        finally:
            for ref in refs:  # a stop: the units still out are cancelled
                ray.cancel(ref, force=True)
            if started_here:
                ray.shutdown()


def _answers(address: str | None, timeout_s: float = 5.0) -> None:
    """Raise :class:`~hrc.errors.UsageError` when nothing listens at ``address`` (HOST:PORT):
    Ray's own client would wait for it for minutes."""
    if address is None or address == "auto" or "://" in address:
        return
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit():
        raise UsageError(
            f"--ray {address}: expected HOST:PORT (the head's 'ray start --head --port'), or 'auto'"
        )
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=timeout_s).close()
    except OSError as exc:
        raise UsageError(
            f"--ray {address}: no Ray cluster answers there ({exc.strerror or exc}); start one with "
            f"'ray start --head --port {port}' on {host}"
        ) from None


def _ray_call(
    fn: Callable[..., dict[str, Any]], args: tuple[Any, ...]
) -> tuple[Any, str | None, str, float, str]:
    """Run one unit as a Ray task: :func:`_call`'s answer and the node that ran it."""
    import ray

    result, error, trace, wall = _call(fn, args)
    return result, error, trace, wall, ray.get_runtime_context().get_node_id()


def _worker_start() -> None:
    """A local worker: Ctrl-C and a hangup reach every process of the terminal's group, and the
    experiment's own process decides (it stops the workers); SIGTERM, which :func:`_stop_workers`
    sends, is recorded and raised in the unit's next tick (:data:`STOP`)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGHUP, signal.SIG_IGN)
    STOP.immediate = False  # between units a signal is only recorded


def _job(fn: Callable[..., dict[str, Any]], args: tuple[Any, ...]) -> tuple[Any, str | None, str, float]:
    """Run one unit in a local worker; a stop ends the worker once the unit's run has closed its
    episode (nothing to hand back: the experiment is ending)."""
    try:
        return _call(fn, args)
    except Stopped as stop:
        os._exit(stop.exit_code)


def _stop_workers(pool: ProcessPoolExecutor, grace_s: float = 0.5) -> None:
    """End ``pool`` now: its waiting units are cancelled, its workers, which a signal to this
    process alone does not reach, get SIGTERM (each closes the episode it runs, as a run stopped
    by a signal does) and, still there after ``grace_s``, SIGKILL."""
    processes = list(getattr(pool, "_processes", {}).values())  # the executor keeps no public list
    pool.shutdown(wait=False, cancel_futures=True)
    for process in processes:
        if process.is_alive():
            process.terminate()
    deadline = time.monotonic() + grace_s
    for process in processes:
        process.join(max(0.0, deadline - time.monotonic()))
        if process.is_alive():
            process.kill()
            process.join(1.0)


# -- the run ----------------------------------------------------------------------------------------


def _eta(seconds: float) -> str:
    if seconds < 60:
        return f"{seconds:.0f} s"
    if seconds < 3600:
        return f"{seconds / 60:.0f} min"
    return f"{seconds / 3600:.1f} h"


class ExperimentRun:
    """One run of an experiment into ``out``: its setup, where its units run (``backend``:
    :class:`Local` or :class:`Ray`), its unit files, its progress and its tally. ``resume``: the
    units already in ``out/units`` are read back, not run (a fresh run refuses a folder that has
    an earlier run's units)."""

    def __init__(
        self,
        name: str,
        out: Path,
        setup: Any,
        progress: Progress,
        backend: Local | Ray | None = None,
        resume: bool = False,
    ):
        self.name, self.out, self.setup, self.progress = name, Path(out), setup, progress
        self.backend = backend or Local()
        self.resume = resume
        self.tally = Tally()
        self.folder = self.out / "units"

    def start(self, asked: Mapping[str, Any]) -> None:
        """Record what the run was asked (``run.json``); a fresh run into a folder with an earlier
        run's units is refused, so that nothing kept is overwritten."""
        record = self.folder / "run.json"
        if not self.resume and any(self.folder.glob("*.json")):
            raise UsageError(
                f"{shown(self.folder)} has the units of an earlier run: finish it with "
                f"'hrc experiment {self.name} --resume {shown(self.out)}', or give another --out"
            )
        try:
            self.folder.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise FileError(f"cannot write in {shown(self.folder)}: {exc.strerror}") from None
        if not (self.resume and record.exists()):
            with STOP.deferred():
                write_json_atomic(record, {"experiment": self.name, **asked})

    def run_units(self, units: Sequence[Unit], low: float = 0.0, high: float = 1.0) -> list[dict[str, Any]]:
        """Run ``units`` (those not kept already), each result written to its file as it ends;
        their results in unit order. Raises :class:`UnitsFailed` when some raised, once the others
        have finished."""
        keys = [u.key for u in units]
        if len(set(keys)) != len(keys):
            raise ValueError(f"{self.name}: two units have one key")
        results: list[Any] = [None] * len(units)
        todo: list[int] = []
        for k, unit in enumerate(units):
            kept = self._kept(unit)
            if kept is None:
                todo.append(k)
            else:
                results[k] = kept
                self.tally.resumed += 1
        self.tally.units += len(units)
        failures: list[Failure] = []
        done, now = len(units) - len(todo), [0]
        started = time.perf_counter()

        def tell(running: int) -> None:
            now[0] = running
            finished = done - (len(units) - len(todo))
            left = len(units) - done
            rate = (time.perf_counter() - started) / finished if finished else None
            eta = f", ETA {_eta(rate * left)}" if rate is not None and left else ""
            self.progress(
                f"{self.name}: {done}/{len(units)} units, {running} running{eta}",
                low + (high - low) * done / max(1, len(units)),
            )

        tell(0)
        for k, result, error, trace, wall in self.backend.run([units[k] for k in todo], tell):
            unit = units[todo[k]]
            if error is not None:
                failures.append(Failure(unit, error, trace))
            else:
                self._keep(unit, result, wall)
                results[todo[k]] = decode(result)
                self.tally.unit_wall_s.append(wall)
            done += 1
            tell(now[0])
        if failures:
            kept = sum(1 for r in results if r is not None)
            raise UnitsFailed(failures, kept, self.folder)
        return results

    def _file(self, unit: Unit) -> Path:
        return self.folder / f"{unit.key}.json"

    def _kept(self, unit: Unit) -> Any:
        """A unit's result read back from an earlier run of this folder, or None."""
        path = self._file(unit)
        if not self.resume or not path.is_file():
            return None
        try:
            kept = json.loads(read_bytes(path, MAX_UNIT_BYTES, "unit result"))
            same = kept["digest"] == digest((unit.fn, unit.args), self.out)
            result = decode(kept["result"])
        except (ValueError, KeyError, TypeError):  # a file cut short or not of this runner: run again
            return None
        if not same:
            raise UsageError(
                f"{shown(path)}: unit {unit.key} was run on other inputs (a participant file or "
                "the settings changed since); resume it with the same ones, or give another --out"
            )
        return result

    def _keep(self, unit: Unit, result: Any, wall: float) -> None:
        record = {
            "key": unit.key,
            "participant": unit.participant,
            "seed": unit.seed,
            "digest": digest((unit.fn, unit.args), self.out),
            "wall_s": round(wall, 3),
            "result": result,
        }
        with STOP.deferred():  # a signal waits until the unit's file is written
            write_json_atomic(self._file(unit), record)

    def finish(self, figures: dict[str, Any], wall_s: float) -> dict[str, Any]:
        """The experiment's figures with what every experiment's have: the experiment, the mode,
        the seeds, the participants (their files' SHA-256), the wall time and the runner's tally."""
        if "hyperparameters" not in figures:  # only the experiment knows its learners' settings
            raise ValueError(f"{self.name}: an experiment's figures must record its 'hyperparameters'")
        setup = self.setup
        return {
            "experiment": self.name,
            "mode": setup.mode,
            "seed": setup.seed,
            "seeds": list(setup.seeds),
            "participants": setup.provenance(),
            **figures,
            "wall_time_s": round(wall_s, 3),
            "runner": self.tally.figures(self.backend),
        }
