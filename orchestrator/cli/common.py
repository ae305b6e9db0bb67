"""What the commands of ``hrc`` share: the exit codes and the ways they print.

::

    say("episode 0: SUCCESS after 8.16 s simulated")   # stdout; a terminal gone never stops a run
    print_diagnostics(exc)                             # FILE:LINE:COL: error: ... on stderr
    write_out(args.out, text)                          # --out FILE, or the terminal
"""

from __future__ import annotations

import logging
import sys
from typing import TYPE_CHECKING

from hrc.errors import LocatedError, printable

if TYPE_CHECKING:
    from hrc.orchestrator.experiments.units import UnitsFailed

DEFAULT_TREE = "pick_and_handover"
EXIT_OK, EXIT_FAILED, EXIT_INVALID, EXIT_INTERRUPTED = 0, 1, 2, 130


class WarningPrinter(logging.Handler):
    """Prints the library's warnings (it logs, never prints) as ``hrc: warning: ...`` on stderr."""

    def emit(self, record: logging.LogRecord) -> None:
        print(printable(f"hrc: {record.levelname.lower()}: {record.getMessage()}"), file=sys.stderr)


def print_warnings() -> None:
    """Route the warnings of every ``hrc.*`` logger to the terminal (once per process)."""
    logger = logging.getLogger("hrc")
    if not any(isinstance(h, WarningPrinter) for h in logger.handlers):
        logger.addHandler(WarningPrinter(logging.WARNING))


#: The most diagnostics printed of one error: a file of 100,000 bad nodes is told in a screen.
MAX_DIAGNOSTICS_SHOWN = 100


def print_diagnostics(exc: LocatedError) -> None:
    """Print an error's diagnostics (``FILE:LINE:COL: error: ...``) and their count on stderr."""
    for diagnostic in exc.diagnostics[:MAX_DIAGNOSTICS_SHOWN]:
        print(printable(str(diagnostic)), file=sys.stderr)
    n = len(exc.diagnostics)
    if n > MAX_DIAGNOSTICS_SHOWN:
        print(f"... and {n - MAX_DIAGNOSTICS_SHOWN} more", file=sys.stderr)
    print(f"{n} error{'s' if n != 1 else ''}", file=sys.stderr)


def write_out(path: str | None, text: str) -> None:
    """Write ``text`` (ended by a newline) to the file ``path`` (``-``: stdout), or to stdout."""
    from hrc.files import write_text  # tempfile and shutil: not for every command's start

    if path is None:
        sys.stdout.write(text if text.endswith("\n") else text + "\n")
        return
    write_text(path, text if text.endswith("\n") else text + "\n", dash=True)


def say(line: str) -> None:
    """Print a progress line; a terminal that is gone (SIGHUP: EIO) never stops the run or its report."""
    try:
        print(printable(line), flush=True)
    except BrokenPipeError:  # `hrc run | head`: the reader has had enough (main exits 0)
        raise
    except OSError:
        pass


def units_failed(failed: UnitsFailed, what: str, resume: str) -> int:
    """Say which units of a run failed (each with the last lines of its traceback), how many were
    kept, and the command that goes on; returns the exit code (1)."""
    for failure in failed.failures:
        print(printable(f"hrc: {failure.line()}"), file=sys.stderr)
        for line in failure.trace.rstrip().splitlines()[-3:]:
            print(printable(f"    {line}"), file=sys.stderr)
    print(
        printable(
            f"hrc: {what}: {len(failed.failures)} unit(s) failed, {failed.kept} kept in {failed.folder}; "
            f"fix the cause and run '{resume}'"
        ),
        file=sys.stderr,
    )
    return EXIT_FAILED
