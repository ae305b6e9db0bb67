"""``python -m hrc`` and the ``hrc`` command: :func:`launch`.

SIGINT, SIGTERM and SIGHUP are caught before anything slow starts (importing the CLI takes
seconds): a signal then stops ``hrc`` with its exit code (130, 143, 129) and no traceback. Once the
command has ended they are ignored, so a late second signal cannot change the exit code.
"""

import signal
import sys

_SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGHUP)
_early: list[int] = []


def _record(signum: int, frame: object) -> None:
    if not _early:
        _early.append(signum)


def launch() -> int:
    """Run ``hrc`` with the process's arguments; its exit code."""
    for signum in _SIGNALS:
        signal.signal(signum, _record)
    from .orchestrator.cli import main

    try:
        return main(early=_early)  # read by main once its own handlers are in place
    finally:
        for signum in _SIGNALS:  # exiting: a signal from now on changes nothing
            signal.signal(signum, signal.SIG_IGN)


if __name__ == "__main__":
    sys.exit(launch())
