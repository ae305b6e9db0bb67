"""Running the ``hrc`` command in-process from a test::

from cli_run import hrc

code, out, err = hrc(capsys, "validate", "trees/assembly_demo.yaml")
"""

from __future__ import annotations

import json
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from hrc.orchestrator.cli import main


def hrc(capsys: Any, *args: str) -> tuple[int, str, str]:
    """The exit code, standard output and standard error of ``hrc ARGS`` (argparse's exits too)."""
    try:
        code = main(list(args))
    except SystemExit as exc:  # argparse usage errors
        code = exc.code if isinstance(exc.code, int) else 2
    out = capsys.readouterr()
    return code, out.out, out.err


def tiny_experiment(
    experiment: ModuleType, settings: dict[str, Any], out: Path, participants: list[Path], *flags: str
) -> tuple[int, Path, dict[str, Any]]:
    """``hrc experiment NAME --quick`` with the quick settings replaced by ``settings``: the exit
    code, the output folder and its figures.json."""
    name = experiment.__name__.rsplit(".", 1)[-1]
    with pytest.MonkeyPatch.context() as patch:
        patch.setitem(experiment.SETTINGS, "quick", settings)
        people = [str(p) for p in participants]
        code = main(["experiment", name, "--quick", *flags, "--out", str(out), "--participants", *people])
    return code, out, json.loads((out / "figures.json").read_text())
