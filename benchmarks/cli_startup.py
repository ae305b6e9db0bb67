"""How long the ``hrc`` command takes to start (issue 28): each figure is a fresh process, timed
from just before it is started, the best of several runs (5; ``quick``: 1).

- ``cli_help_s``: ``hrc --help`` to its exit: the interpreter, the package, the parser. Every
  command pays this before it does anything; the target is at most 0.3 s.
- ``cli_validate_all_s``: ``hrc validate`` of every shipped tree (``trees/*.yaml``, ``*.yml``,
  ``*.xml``) in one call, to its exit (it must exit 0); the target is at most 1.5 s.
- ``cli_first_tick_s``: ``hrc run`` (the default tree, in its scene) to its first tick. The run
  writes its event log to a pseudo-terminal (``--log -``, which a run then writes line by line):
  the first event of tick 1 (its first node starting) is written during the first tick, and the
  time is taken when it is read. The run is then interrupted (SIGINT). The target is at most 2 s.
- ``cli_startup_s``: the issue's name for the figure: ``cli_help_s``.

The command is the ``hrc`` script beside this Python (``python -m hrc`` if there is none), run in
the repository root. Run on a loaded machine, every figure grows (2x with two experiments running
on two cores): compare figures of one machine in the same state.
"""

from __future__ import annotations

import json
import os
import pty
import select
import signal
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
GUARD_S = 120.0  # a run that shows no tick in this long is broken: an error, not a figure


def _hrc() -> list[str]:
    """The command a user types, ``hrc``: the script installed beside this interpreter."""
    script = Path(sys.executable).with_name("hrc")
    return [str(script)] if script.is_file() else [sys.executable, "-m", "hrc"]


def shipped_trees() -> list[str]:
    """Every tree file the package ships (its package data: ``trees/*.yaml``, ``*.yml``, ``*.xml``)."""
    return sorted(
        str(p.relative_to(ROOT)) for ext in ("yaml", "yml", "xml") for p in ROOT.glob(f"trees/*.{ext}")
    )


def _timed(args: list[str]) -> float:
    """Wall seconds of ``hrc ARGS``, from its start to its exit (which must be 0)."""
    start = time.perf_counter()
    done = subprocess.run([*_hrc(), *args], cwd=ROOT, capture_output=True, text=True, timeout=GUARD_S)
    elapsed = time.perf_counter() - start
    if done.returncode != 0:
        raise RuntimeError(f"hrc {' '.join(args)} exited {done.returncode}: {done.stderr[-2000:]}")
    return elapsed


def _first_tick() -> float:
    """Wall seconds from starting ``hrc run`` to reading the first event of its first tick."""
    master, slave = pty.openpty()
    with tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        proc = subprocess.Popen(
            [*_hrc(), "run", "--quiet", "--log", "-"],
            cwd=ROOT,
            stdin=subprocess.DEVNULL,
            stdout=slave,  # a terminal: the log is written line by line
            stderr=err,
        )
        os.close(slave)
        try:
            elapsed = _read_until_tick(master, start)
            if elapsed is None:
                proc.wait(timeout=GUARD_S)
                err.seek(0)
                why = err.read().decode(errors="replace")[-2000:]
                raise RuntimeError(f"hrc run exited {proc.returncode} before its first tick: {why}")
            proc.send_signal(signal.SIGINT)
            while _read(master):  # the run halts and says so: read on, or it could block on a full pty
                pass
            proc.wait(timeout=GUARD_S)
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
            os.close(master)
    return elapsed


def _read(fd: int) -> bytes:
    """What the run wrote next (b"" once it has closed the terminal); waits at most GUARD_S."""
    ready, _, _ = select.select([fd], [], [], GUARD_S)
    if not ready:
        raise RuntimeError(f"hrc run wrote nothing for {GUARD_S:g} s")
    try:
        return os.read(fd, 65536)
    except OSError:  # EIO: every process holding the terminal has closed it
        return b""


def _read_until_tick(fd: int, start: float) -> float | None:
    """Seconds from ``start`` until a line of the log with ``"tick" >= 1`` is read, or None if the
    run ended first."""
    pending = b""
    while chunk := _read(fd):
        pending += chunk
        *lines, pending = pending.split(b"\n")
        for line in lines:
            text = line.strip()
            if text.startswith(b"{") and json.loads(text).get("tick", 0) >= 1:
                return time.perf_counter() - start
    return None


def measure(quick: bool) -> dict[str, float | int]:
    runs = 1 if quick else 5
    trees = shipped_trees()
    if not trees:
        raise RuntimeError(f"no shipped trees in {ROOT / 'trees'}")
    help_s = min(_timed(["--help"]) for _ in range(runs))
    validate_s = min(_timed(["validate", *trees]) for _ in range(runs))
    first_tick_s = min(_first_tick() for _ in range(runs))
    return {
        "cli_help_s": help_s,
        "cli_validate_all_s": validate_s,
        "cli_first_tick_s": first_tick_s,
        "cli_startup_s": help_s,
    }


if __name__ == "__main__":
    print(json.dumps(measure(quick="--quick" in sys.argv), indent=2))
