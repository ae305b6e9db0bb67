"""Reading an event log written by ``hrc run --log FILE``, for ``hrc replay FILE --monitor``.

Every line must be one event as the runner writes it: a JSON object (strict JSON: no ``NaN``)
with ``event`` (text), ``t`` (a number), ``tick`` and ``episode`` (whole numbers); a ``status``
event also has ``path`` and ``to``. A line that is not is reported at FILE:LINE:COL, and reading
stops after :data:`MAX_PROBLEMS` of them::

    log = read_log("events.jsonl")       # raises LogError (a LocatedError: exit 2 in the CLI)
    log.tree, log.episodes, len(log.events)

The lines are kept as the text they are (each checked by parsing it once), to be sent to the
page as they were written.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from hrc.errors import Diagnostic, LocatedError, Location, shown
from hrc.files import read_bytes

#: The largest log that is read whole (the page holds every event of it).
MAX_LOG_BYTES = 256 * 1024 * 1024
MAX_PROBLEMS = 20
_HEAD = (("event", str, "text"), ("t", (int, float), "a number"), ("tick", int, "a whole number"))


class LogError(LocatedError):
    """An event log that cannot be replayed; ``diagnostics`` name each bad line."""


@dataclass
class EventLog:
    """A log read for a replay: its events as JSON text, and what they say of the run."""

    file: str
    events: list[str] = field(default_factory=list)
    tree: str | None = None  # the tree's name, from the first episode_start
    episodes: int = 0
    paths: set[str] = field(default_factory=set)  # every node path a status event names


def _refuse_constant(name: str) -> Any:
    raise ValueError(f"{name} is not JSON (the runner writes null for a non-finite number)")


def _problem(event: Any) -> str | None:
    """What is wrong with one parsed line, or None."""
    if not isinstance(event, dict):
        return f"expected an event object {{...}}, got {type(event).__name__}"
    for key, kind, what in (*_HEAD, ("episode", int, "a whole number")):
        value = event.get(key)
        if value is None:
            return f"the event has no '{key}'; is this a log written by 'hrc run --log'?"
        if not isinstance(value, kind) or isinstance(value, bool):
            return f"'{key}' should be {what}, got {shown(json.dumps(value))}"
    if event["event"] == "status":
        for key in ("path", "to"):
            if not isinstance(event.get(key), str):
                return f"a status event needs '{key}' as text, got {shown(json.dumps(event.get(key)))}"
    return None


def read_log(path: str | Path) -> EventLog:
    """Read and check the event log at ``path`` (see the module docstring)."""
    file = str(path)
    data = read_bytes(path, MAX_LOG_BYTES, what="event log")
    log = EventLog(file)
    problems: list[Diagnostic] = []
    for number, raw in enumerate(data.split(b"\n"), start=1):
        if len(problems) >= MAX_PROBLEMS:
            break
        if not raw.strip():
            continue
        try:
            text = raw.decode("utf-8")
        except UnicodeDecodeError as exc:
            problems.append(Diagnostic(Location(file, number, exc.start + 1), "not UTF-8 text"))
            continue
        try:
            event = json.loads(text, parse_constant=_refuse_constant)
        except json.JSONDecodeError as exc:
            problems.append(Diagnostic(Location(file, number, exc.colno), f"not JSON: {exc.msg}"))
            continue
        except ValueError as exc:
            problems.append(Diagnostic(Location(file, number, 1), str(exc)))
            continue
        except RecursionError:  # deeper than the interpreter's stack: no run writes that
            problems.append(Diagnostic(Location(file, number, 1), "not an event: JSON nested too deeply"))
            continue
        problem = _problem(event)
        if problem is not None:
            problems.append(Diagnostic(Location(file, number, 1), problem))
            continue
        log.events.append(text.strip())
        kind = event["event"]
        if kind == "episode_start":
            log.episodes += 1
            if log.tree is None and isinstance(event.get("tree"), str):
                log.tree = event["tree"]
        elif kind == "status":
            log.paths.add(event["path"])
    if not problems and not log.events:
        hint = "write one with 'hrc run TREE --log FILE'"
        problems.append(Diagnostic(Location(file, 1, 1), "the file has no events", hint))
    if problems:
        raise LogError(problems)
    return log
