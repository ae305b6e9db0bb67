"""What a run gives: each episode's :class:`EpisodeResult` and the run's :class:`RunResult`,
whose ``report()`` is what ``hrc run --report`` writes (:data:`REPORT_FORMAT`), and the strict
JSON that the report and the event log are written in (:func:`dumps_json`, :func:`dumps_event`,
:func:`write_json_atomic`). :mod:`hrc.orchestrator.runner` makes them and re-exports them::

    from hrc.orchestrator import load_tree, run

    result = run(load_tree("trees/assembly_demo.yaml"), episodes=2, seed=7)
    print(result.report()["summary"]["success_rate"], result.episodes[0].outcomes)
    result.write_report("report.json")
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hrc.files import write_text

from .spec import TreeSpec
from .stopping import SIGNALS

REPORT_FORMAT = "hrc-report/1"


# -- strict JSON -----------------------------------------------------------------------------------


def _json_default(value: Any) -> Any:
    """numpy scalars and arrays, sets and paths in events and reports become plain JSON."""
    if hasattr(value, "tolist"):
        return value.tolist()
    if isinstance(value, set | frozenset | tuple):
        return list(value)
    return str(value)


def dumps_json(data: Any, **options: Any) -> str:
    """``data`` as strict JSON: a non-finite number (a NaN reward, an infinite distance) is written
    as ``null``, and in a mapping a flag ``"<key>_nonfinite": true`` beside it says so; never
    ``NaN``, which is not JSON."""
    try:
        return json.dumps(data, default=_json_default, allow_nan=False, **options)
    except ValueError:  # only in the rare record with a NaN: the common path costs nothing
        return json.dumps(_json_safe(data), default=_json_default, allow_nan=False, **options)


#: One compact encoder for every event (json.dumps with options makes a new one per call).
_EVENT_ENCODER = json.JSONEncoder(separators=(",", ":"), default=_json_default, allow_nan=False)


def dumps_event(event: dict[str, Any]) -> str:
    """An event as one line of the event log: compact, strict JSON (see :func:`dumps_json`)."""
    try:
        return _EVENT_ENCODER.encode(event)
    except ValueError:  # a non-finite number, in the rare event that has one
        return dumps_json(event, separators=(",", ":"))


def _json_safe(value: Any, depth: int = 0) -> Any:
    if depth > 100:
        return str(value)
    if hasattr(value, "tolist") and not isinstance(value, float | int):  # numpy scalars and arrays
        value = value.tolist()
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        out: dict[Any, Any] = {}
        for key, item in value.items():
            safe = _json_safe(item, depth + 1)
            out[key] = safe
            if safe is None and item is not None and isinstance(key, str):
                out[f"{key}_nonfinite"] = True
        return out
    if isinstance(value, list | tuple | set | frozenset):
        return [_json_safe(item, depth + 1) for item in value]
    return value


def _finite(value: float) -> float | None:
    return value if math.isfinite(value) else None


# -- the results -----------------------------------------------------------------------------------


@dataclass
class EpisodeResult:
    """The outcome of one episode. ``outcomes`` counts finishes by node type:
    ``{"pick": {"SUCCESS": 3, "FAILURE": 1, "halted": 0, "reasons": {"unreachable": 1}}}``."""

    episode: int
    seed: int
    status: str  # "SUCCESS" or "FAILURE"
    stop_reason: str  # "finished", "time_limit", "error", or "interrupted", "terminated", "hangup"
    sim_time_s: float
    wall_time_s: float
    ticks: int
    outcomes: dict[str, dict[str, Any]]
    error: str | None = None
    #: Of a failed episode: the node whose failure failed the root (the deepest one that failed
    #: in the tick the root did, else the root), its reason and its message.
    failed_node: str | None = None
    failure_reason: str | None = None
    failure_message: str | None = None
    blackboard: dict[str, Any] = field(default_factory=dict, repr=False)
    record: dict[str, Any] = field(default_factory=dict, repr=False)

    @property
    def ok(self) -> bool:
        return self.status == "SUCCESS"

    def report(self) -> dict[str, Any]:
        """This episode's entry in the report."""
        out: dict[str, Any] = {
            "episode": self.episode,
            "seed": self.seed,
            "status": self.status,
            "stop_reason": self.stop_reason,
            "sim_time_s": round(self.sim_time_s, 9),
            "wall_time_s": self.wall_time_s,
            "ticks": self.ticks,
            "outcomes": self.outcomes,
        }
        if self.error is not None:
            out["error"] = self.error
        if self.failed_node is not None:  # which node failed the episode, and why
            out["failure"] = {
                "node": self.failed_node,
                "reason": self.failure_reason,
                "message": self.failure_message,
            }
        out.update(self.record)
        return out


@dataclass
class RunResult:
    """All episodes of a run; ``report()`` is what ``hrc run --report`` writes."""

    tree: TreeSpec
    seed: int
    episodes: list[EpisodeResult]
    world: dict[str, Any]
    time_limit_s: float
    interrupted: bool = False
    #: What stopped the run early: "interrupted" (SIGINT, Ctrl-C), "terminated" (SIGTERM) or
    #: "hangup" (SIGHUP); None when it was not stopped.
    stopped_by: str | None = None
    #: Why the event log stopped logging (a write failed: a full disk...), then the run stopped
    #: at the end of that episode; None when every event was written.
    log_error: str | None = None
    #: Why what the run keeps between episodes could not be saved (the profile folder on a full
    #: disk...): the folder keeps the last set saved whole, and the run stopped at the end of
    #: that episode; None when every save was written.
    save_error: str | None = None
    #: Why the run stopped on bad data for a learner: the PolicyError a policy raised in a tick
    #: (the node that asked it, the policy and its kind, the message), then the run stopped at the
    #: end of that episode; None when no policy refused its data.
    policy_error: str | None = None

    def __post_init__(self) -> None:
        if self.interrupted and self.stopped_by is None:
            self.stopped_by = "interrupted"
        self.interrupted = self.stopped_by is not None

    @property
    def ok(self) -> bool:
        """True when every episode's root succeeded."""
        return bool(self.episodes) and all(e.ok for e in self.episodes) and not self.interrupted

    @property
    def exit_code(self) -> int:
        """0 when every episode succeeded, 1 when any failed (a learner's bug included); 130, 143
        or 129 when stopped by SIGINT, SIGTERM or SIGHUP; 2 when the event log or a save could not
        be written, or a policy refused its data (a ``PolicyError`` in a tick: bad input)."""
        if self.stopped_by is not None:
            return _EXIT_OF_STOP[self.stopped_by]
        if self.log_error is not None or self.save_error is not None or self.policy_error is not None:
            return 2
        return 0 if self.ok else 1

    def report(self) -> dict[str, Any]:
        n = len(self.episodes)
        succeeded = sum(e.ok for e in self.episodes)
        sim = sum(e.sim_time_s for e in self.episodes)
        wall = sum(e.wall_time_s for e in self.episodes)
        return {
            "format": REPORT_FORMAT,
            "tree": self.tree.name,
            "file": self.tree.file,
            "seed": self.seed,
            "world": self.world,
            "time_limit_s": self.time_limit_s,
            "episodes": [e.report() for e in self.episodes],
            "summary": {
                "episodes": n,
                "succeeded": succeeded,
                "failed": n - succeeded,
                "success_rate": succeeded / n if n else 0.0,
                "interrupted": self.interrupted,
                **({"stopped_by": self.stopped_by} if self.stopped_by else {}),
                **({"log_error": self.log_error} if self.log_error else {}),
                **({"save_error": self.save_error} if self.save_error else {}),
                **({"policy_error": self.policy_error} if self.policy_error else {}),
                # the outputs a failure left incomplete ("log": cut at its last whole line;
                # "profile": the last set saved whole); the report itself is complete if read
                "incomplete_outputs": [
                    output
                    for output, error in (("log", self.log_error), ("profile", self.save_error))
                    if error
                ],
                "sim_time_s": round(sim, 9),
                "wall_time_s": wall,
                "ticks": sum(e.ticks for e in self.episodes),
                "rtf": _finite(sim / wall) if wall > 0 else None,
                "outcomes": merge_outcomes(e.outcomes for e in self.episodes),
            },
        }

    def write_report(self, path: str | Path) -> None:
        write_json_atomic(path, self.report())


_EXIT_OF_STOP = dict(SIGNALS.values())


def merge_outcomes(many: Any) -> dict[str, dict[str, Any]]:
    """Add up per-type outcome counts of several episodes."""
    total: dict[str, dict[str, Any]] = {}
    for outcomes in many:
        for type_name, counts in outcomes.items():
            into = total.setdefault(type_name, {"SUCCESS": 0, "FAILURE": 0, "halted": 0, "reasons": {}})
            for k in ("SUCCESS", "FAILURE", "halted"):
                into[k] += counts[k]
            for reason, n in counts["reasons"].items():
                into["reasons"][reason] = into["reasons"].get(reason, 0) + n
    return dict(sorted(total.items()))


def write_json_atomic(path: str | Path, data: Any) -> None:
    """Write JSON to ``path`` atomically through :func:`hrc.files.write_text`, so a crash never
    leaves half a file (``/dev/null`` discards)."""
    write_text(path, dumps_json(data, indent=2) + "\n", what="report")
