"""What one unit of each experiment costs, and so what a sweep of 1,000 participants would (issue
25): one unit of each experiment at its full size (``quick``: at its quick size), the first shipped
participant, seed 0, timed in this process.

Figures, for each experiment ``E``:

- ``unit_wall_s_E``: wall seconds of that one unit (erao: a participant's session, after its
  seed's pre-training, which is timed apart as ``unit_wall_s_erao_pretrain``; eirl: a participant's
  session; mrlc: a participant's learning budgets and their tests, the protocol's commonest unit;
  tlpc: one learner, dqfd; transparency: one condition, transparent);
- ``units_per_participant_E``: the units one participant brings to the full protocol (per seed
  times the protocol's five seeds: mrlc two, the state's two forms; tlpc three learners;
  transparency four conditions);
- ``sweep_1000_participants_core_h_E``: 1,000 participants x those units x the unit time, in
  core-hours (divide by the cluster's cores for its wall time; mrlc's new-user chains and
  compared pairs, a few units per seed, not per participant, are left out).
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

from hrc.orchestrator.experiments import eirl, erao, make_setup, mrlc, tlpc, transparency

SEEDS = 5  # every experiment's full protocol runs five seeds
PARTICIPANTS = 1000


def _timed(fn: Any, *args: Any) -> float:
    start = time.perf_counter()
    fn(*args)
    return time.perf_counter() - start


def measure(quick: bool) -> dict[str, float | int]:
    mode = "quick" if quick else "full"
    out: dict[str, float | int] = {}
    with tempfile.TemporaryDirectory() as folder:
        where = Path(folder)
        person = make_setup("erao", quick).participants[0]
        settings: Any = erao.SETTINGS[mode]
        out["unit_wall_s_erao_pretrain"] = _timed(erao._pretrain_seed, where, 0, settings)
        times = {
            "erao": (_timed(erao._session, person, 0, settings, where), 1),
            "eirl": (
                _timed(
                    eirl._session,
                    make_setup("eirl", quick).participants[0],
                    0,
                    0,
                    0,
                    eirl.SETTINGS[mode],
                    where,
                ),
                1,
            ),
            "mrlc": (
                _timed(mrlc._budgets_job, make_setup("mrlc", quick).participants[0], 0, mrlc.SETTINGS[mode]),
                2,
            ),
            "tlpc": (
                _timed(tlpc._job, make_setup("tlpc", quick).participants[0], "dqfd", 0, tlpc.SETTINGS[mode]),
                3,
            ),
            "transparency": (
                _timed(
                    transparency.session,
                    make_setup("transparency", quick).participants[0],
                    "transparent",
                    0,
                    transparency.SETTINGS[mode],
                ),
                len(transparency.CONDITIONS),
            ),
        }
    for name, (wall, per_seed) in times.items():
        units = per_seed * SEEDS
        out[f"unit_wall_s_{name}"] = round(wall, 3)
        out[f"units_per_participant_{name}"] = units
        out[f"sweep_1000_participants_core_h_{name}"] = round(PARTICIPANTS * units * wall / 3600.0, 1)
    out["unit_wall_s_erao_pretrain"] = round(float(out["unit_wall_s_erao_pretrain"]), 3)
    return out
