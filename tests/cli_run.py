"""Running the ``hrc`` command in-process from a test::

from cli_run import hrc

code, out, err = hrc(capsys, "validate", "trees/assembly_demo.yaml")
"""

from __future__ import annotations

from typing import Any

from hrc.orchestrator.cli import main


def hrc(capsys: Any, *args: str) -> tuple[int, str, str]:
    """The exit code, standard output and standard error of ``hrc ARGS`` (argparse's exits too)."""
    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse usage errors
        code = exc.code if isinstance(exc.code, int) else 2
    out = capsys.readouterr()
    return code, out.out, out.err
