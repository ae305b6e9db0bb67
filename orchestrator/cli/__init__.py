"""The ``hrc`` command line (also ``python -m hrc``).

::

    hrc run                              # the default tree, headless
    hrc run trees/assembly_demo.yaml --episodes 3 --seed 7 --log events.jsonl --report report.json
    hrc run --video run.mp4 --video-quality high --video-size 1280x720   # needs '.[video]'
    hrc validate trees/*.yaml            # FILE:LINE:COL: error: ... ; exit code 2 on any problem
    hrc show trees/assembly_demo.yaml --format btcpp > demo.xml    # open it in Groot2
    hrc list --json
    hrc schema --out hrc-tree.schema.json
    hrc experiment erao --out results/erao --quick   # a paper's protocol (erao, eirl, mrlc)
    hrc run box_assembly --monitor --monitor-speed 1  # watch it in a browser (prints the URL)
    hrc replay events.jsonl --monitor                # a logged run, with a timeline to scrub

From Python: ``main(["validate", "trees/assembly_demo.yaml"])`` returns the exit code.

Progress bars (tqdm) go to stderr only when it is a terminal: ``hrc run`` with several episodes
or a video, and ``hrc experiment``.

Exit codes: 0 success; 1 an episode failed; 2 invalid input or usage, or a file that cannot be
written; 130 interrupted (Ctrl-C, SIGINT), 143 terminated (SIGTERM), 129 hung up (SIGHUP): the
tree was halted, the episode closed in the log and the report still written.

One module a command, each imported when its command runs, so that ``hrc --help`` does not load
the simulator, the motion stack, the experiments or the monitor:

- :mod:`.parser`: :func:`build_parser`, every command's options (light modules only);
- :mod:`.args`: the options' value types (``--seed``, ``--period``, ``--video-size``, ...);
- :mod:`.run`, :mod:`.replay`, :mod:`.experiment`, :mod:`.sweep`: those commands;
  :mod:`.validate`: ``validate``, ``show``, ``convert``, ``list`` and ``schema``;
- :mod:`.monitor_options`: the live monitor's options and server (``run``, ``replay``);
- :mod:`.progress`: the progress bars; :mod:`.common`: the exit codes and the printing.
"""

from __future__ import annotations

import argparse
import importlib
import sys
import types
from collections.abc import Callable, Sequence
from typing import TYPE_CHECKING, Any

from hrc.errors import HrcError, InputError, LocatedError, printable

from ..stopping import STOP, Stopped
from .common import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_INVALID, EXIT_OK, print_diagnostics, print_warnings
from .parser import build_parser

if TYPE_CHECKING:
    from .progress import ExperimentProgress, RunProgress


def _run(args: argparse.Namespace) -> int:
    from .run import cmd_run

    return cmd_run(args)


def _replay(args: argparse.Namespace) -> int:
    from .replay import cmd_replay

    return cmd_replay(args)


def _validate(args: argparse.Namespace) -> int:
    from .validate import cmd_validate

    return cmd_validate(args)


def _show(args: argparse.Namespace) -> int:
    from .validate import cmd_show

    return cmd_show(args)


def _convert(args: argparse.Namespace) -> int:
    from .validate import cmd_convert

    return cmd_convert(args)


def _list(args: argparse.Namespace) -> int:
    from .validate import cmd_list

    return cmd_list(args)


def _schema(args: argparse.Namespace) -> int:
    from .validate import cmd_schema

    return cmd_schema(args)


def _experiment(args: argparse.Namespace) -> int:
    from .experiment import cmd_experiment

    return cmd_experiment(args)


def _sweep(args: argparse.Namespace) -> int:
    from .sweep import cmd_sweep

    return cmd_sweep(args)


#: Command -> what runs it (its module is imported then).
COMMANDS: dict[str, Callable[[argparse.Namespace], int]] = {
    "run": _run,
    "replay": _replay,
    "validate": _validate,
    "show": _show,
    "convert": _convert,
    "list": _list,
    "schema": _schema,
    "experiment": _experiment,
    "sweep": _sweep,
}


def main(argv: Sequence[str] | None = None, early: Sequence[int] = ()) -> int:
    """Entry point of ``hrc``; returns the exit code. SIGINT, SIGTERM and SIGHUP are handled for
    the whole command (:data:`STOP`): a signal stops it with the signal's exit code, and a second
    one while it stops changes nothing. ``early``: the signals that came before (while ``hrc``
    was importing, see ``hrc.__main__``; read once the handlers are in place), which stop it
    before anything starts."""
    with STOP.handling(immediate=True):
        try:
            if early:
                raise Stopped(early[0])
            return _command(argv)
        except Stopped as stop:  # after the command's own handling: it had ended
            print(f"hrc: {stop.reason} ({stop.signal_name})", file=sys.stderr)
            return stop.exit_code
        finally:
            STOP.immediate = False  # from here on a signal is recorded, never raised


def _command(argv: Sequence[str] | None) -> int:
    print_warnings()
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return EXIT_INVALID
    try:
        return COMMANDS[args.command](args)
    except LocatedError as exc:
        print_diagnostics(exc)
        return EXIT_INVALID
    except InputError as exc:
        print(printable(f"hrc: error: {exc}"), file=sys.stderr)
        return EXIT_INVALID
    except HrcError as exc:  # a failure that is not bad input (none is expected to get here)
        print(printable(f"hrc: error: {exc}"), file=sys.stderr)
        return EXIT_FAILED
    except KeyboardInterrupt:
        print("hrc: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Stopped as stop:  # a signal outside a run's episodes, in code that stops at once
        print(f"hrc: {stop.reason} ({stop.signal_name})", file=sys.stderr)
        return stop.exit_code
    except BrokenPipeError:  # `hrc show ... | head`
        return EXIT_OK


def _moved(module: str, name: str) -> property:
    """A name this package had when it was one module, now ``name`` of its module ``module``:
    reading it imports that module; setting it (a test's ``monkeypatch.setattr(cli, "Runner",
    ...)``) sets it there, where the command reads it."""

    def get(package: types.ModuleType) -> Any:
        return getattr(importlib.import_module(f"{__name__}.{module}"), name)

    def set_(package: types.ModuleType, value: Any) -> None:
        setattr(importlib.import_module(f"{__name__}.{module}"), name, value)

    return property(get, set_)


class _Package(types.ModuleType):
    ExperimentProgress = _moved("progress", "ExperimentProgress")
    RunProgress = _moved("progress", "RunProgress")
    _parse_set = _moved("run", "parse_set")
    Runner = _moved("run", "Runner")
    open_stream = _moved("run", "open_stream")


sys.modules[__name__].__class__ = _Package

__all__ = [
    "COMMANDS",
    "EXIT_FAILED",
    "EXIT_INTERRUPTED",
    "EXIT_INVALID",
    "EXIT_OK",
    "ExperimentProgress",
    "RunProgress",
    "build_parser",
    "main",
]
