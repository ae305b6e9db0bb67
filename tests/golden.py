"""The figures an experiment's CI-sized run gave before a change, kept to compare against.

The experiment tests call :func:`same_as_saved` with their run's ``figures.json``; the figures
are those saved in ``tests/data/experiments/NAME.json`` (everything but what depends on the
machine or the folder: the wall time and the profile files' paths). ``HRC_SAVE_FIGURES=1`` saves
the run's figures there instead, for a change that means to change them (say so in the commit)::

    HRC_SAVE_FIGURES=1 python -m pytest tests/test_experiment_erao.py -k saved
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

SAVED = Path(__file__).parent / "data" / "experiments"
#: Top-level keys that depend on the machine or on when the run was made, and the list of plot
#: files (named after the paper's figures since: a file name, not a figure).
MACHINE_KEYS = ("wall_time_s", "runner", "figures")


def normalised(figures: dict[str, Any]) -> dict[str, Any]:
    """``figures`` without what depends on the machine, the folder or the clock."""
    out = {k: v for k, v in figures.items() if k not in MACHINE_KEYS}
    out["participants"] = [
        {k: v for k, v in p.items() if k != "file" and not (k == "calibration" and v == [])}
        for p in figures["participants"]
    ]  # a profile's departures from its model's calibration (issue 26) are compared when there are any
    return out


def _differences(got: Any, want: Any, where: str, out: list[str]) -> None:
    if isinstance(want, dict) and isinstance(got, dict):
        for key in want:
            if key not in got:
                out.append(f"{where}.{key}: missing")
            else:
                _differences(got[key], want[key], f"{where}.{key}", out)
        out.extend(f"{where}.{key}: new" for key in got if key not in want)
    elif isinstance(want, list) and isinstance(got, list) and len(want) == len(got):
        for k, (g, w) in enumerate(zip(got, want, strict=True)):
            _differences(g, w, f"{where}[{k}]", out)
    elif isinstance(want, float) and isinstance(got, (int, float)) and not isinstance(got, bool):
        if not math.isclose(got, want, rel_tol=1e-9, abs_tol=1e-12):
            out.append(f"{where}: {got!r}, saved {want!r}")
    elif got != want or type(got) is not type(want):
        out.append(f"{where}: {got!r}, saved {want!r}")


def same_as_saved(name: str, figures: dict[str, Any]) -> list[str]:
    """Where ``figures`` differ from the figures saved as ``name`` (none: the same)."""
    path = SAVED / f"{name}.json"
    got = normalised(figures)
    if os.environ.get("HRC_SAVE_FIGURES") == "1":
        path.write_text(json.dumps(got, indent=1, sort_keys=True) + "\n")
        return []
    out: list[str] = []
    saved = json.loads(path.read_text())
    _differences(got, {k: v for k, v in saved.items() if k not in MACHINE_KEYS}, name, out)
    return out


def never_flipping_teacher(folder: Path) -> Path:
    """The teacher of the saved transparency figures: the shipped td_01 without deliberate sign
    errors (``wrong_feedback: 0.0``), written into ``folder``."""
    from hrc.orchestrator.hri.participant import profiles_dir

    lines = (profiles_dir() / "td_01.yaml").read_text().splitlines()
    person = folder / "td_01.yaml"
    person.write_text(
        "\n".join("wrong_feedback: 0.0" if ln.startswith("wrong_feedback:") else ln for ln in lines)
    )
    return person
