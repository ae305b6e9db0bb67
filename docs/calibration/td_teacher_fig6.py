"""Calibrate the transparency teachers' timing to what the paper measured of its teachers.

papers/003 reports, of its 23 teachers, the mean joystick feedback in each sub-action of the
robot's movement (Fig. 6 and Sec. V-B, line 236: the gaze of a certain action, the hesitation and
the gaze of an uncertain one, right and wrong) and how they used the stick (line 240: about 65 %
of the readings on right actions within [0, 25], 30 % within [75, 100]; 59 % and 33 % on wrong
ones). This script fits the teacher model's three timing habits (``gaze_reaction_s``: how long
they take to answer an anticipatory gaze; ``reverse_s``: how much longer to turn the stick from
negative to positive; ``carry``: how often a move is held into the next action) and the
hesitation feedback to those numbers, the same for every teacher, and prints the fit.

Nothing of the learning is fitted: the robot's learning, its rewards and the wrong-sign rate of
Eq. 10 are not in the score (the experiment measures them afterwards).

How: one session per shipped teacher and condition (mechanical, transparent) of the shipped
tree records what the teacher sees at every 100 Hz reading (the robot's gaze, pointing and hand
cues); each candidate teacher is then replayed on those recordings, which gives its readings of
every action without running the robot again (the cues do not depend on the teacher's stick
within an action). The score is the sum over Fig. 6's eight numbers of ((ours - paper) / the
paper's standard error, sd / sqrt 23)^2, plus ((ours - paper) / 0.05)^2 over the four shares of
the stick's use::

    python docs/calibration/td_teacher_fig6.py OUT      # about 6 minutes on 2 cores

writes OUT/cues.json (what each teacher saw of each action) and OUT/fit.json (every candidate's
window means and score, the best first) and prints the best ten.
"""

from __future__ import annotations

import copy
import dataclasses
import itertools
import json
import sys
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import ParticipantFile, drive, participant_file, policy_variant
from hrc.orchestrator.experiments import transparency as tr
from hrc.orchestrator.hri.participant import profiles_dir
from hrc.orchestrator.hri.td_teacher import TdTeacher, TdTeacherProfile
from hrc.orchestrator.runner import EpisodeResult
from hrc.orchestrator.treefile import load_tree
from hrc.policies.policy import Decision

EPOCHS = 20
SEED = 0
GRID = {  # a first, coarser grid (gaze 0.6-2.4 s, carry up to 0.5) put the best at 2.4 s, carry 0
    "gaze_reaction_s": [(2.4, 0.7), (2.4, 1.4), (2.8, 0.8), (2.8, 1.7), (3.2, 1.0), (3.2, 1.9), (3.6, 1.1)],
    "reverse_s": [0.6, 1.2],
    "carry": [0.0, 0.1, 0.2],
    "hesitation": [(-5.0, -8.0), (-6.0, -12.0)],
}
USE = {"right_0_25": 0.65, "right_75_100": 0.30, "wrong_-25_0": 0.59, "wrong_-100_-75": 0.33}


class Recording(TdTeacher):
    """A teacher that keeps what it sees at every reading, per action."""

    def __init__(self, profile: TdTeacherProfile):
        super().__init__(profile)
        self.seen: list[list[tuple[float, dict[str, Any]]]] = []

    def joystick_begin(self, t: float) -> None:
        self.seen.append([])
        super().joystick_begin(t)

    def joystick(self, seen: Mapping[str, Any], t: float) -> float:
        self.seen[-1].append((t, dict(seen)))
        return super().joystick(seen, t)


def record(person: ParticipantFile, condition: str) -> list[dict[str, Any]]:
    """One session of ``condition`` with ``person``: every action's cues, as the tree showed them."""
    settings = tr.SETTINGS["full"]
    teacher = Recording(person.open().profile)  # type: ignore[attr-defined]
    spec = policy_variant(load_tree(tr.TREE), tr.POLICY, None)
    runner = tr._runner(spec, tr.blackboard_for(condition, settings), teacher, settings["period_s"])
    decisions: list[Decision] = []
    actions: list[dict[str, Any]] = []

    def go_on(result: EpisodeResult) -> bool:
        mine, decisions[:] = list(decisions), []
        actions.extend(tr.actions_of(result, mine, teacher.profile.sequence))
        return len(actions) < EPOCHS * 5

    drive(runner, SEED, go_on, start=lambda: tr.record_decisions(runner, decisions))
    for action, seen in zip(actions, teacher.seen, strict=True):
        action["cues"] = tr.cue_segments(seen)
        del action["readings"]
    return actions


def replay(
    profile: TdTeacherProfile, actions: Sequence[Mapping[str, Any]], seed: int
) -> list[dict[str, Any]]:
    """The recorded ``actions`` with the readings ``profile`` gives them."""
    readings = tr.replay(profile, actions, seed)
    return [{**a, "readings": r} for a, r in zip(actions, readings, strict=True)]


def score(profiles: Mapping[str, TdTeacherProfile], recordings: Mapping[str, Any]) -> dict[str, Any]:
    """Fig. 6's window means and the stick's use of ``profiles`` on the recordings, and the score."""
    transparent = {name: replay(p, recordings[name]["transparent"], 1) for name, p in profiles.items()}
    mechanical = [a for name, p in profiles.items() for a in replay(p, recordings[name]["mechanical"], 2)]
    windows = tr.fig6(transparent)
    use = tr._use(mechanical)
    total = 0.0
    for cell in windows.values():
        if cell["mean"] is not None:
            total += ((cell["mean"] - cell["paper"]["mean"]) / cell["paper"]["se"]) ** 2
    for key, want in USE.items():
        if use[key] is not None:
            total += ((use[key] - want) / 0.05) ** 2
    return {"score": total, "fig6": {k: v["mean"] for k, v in windows.items()}, "use": use}


def main() -> None:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "td_teacher_fig6")
    out.mkdir(parents=True, exist_ok=True)
    people = [participant_file(profiles_dir() / f"{name}.yaml") for name in tr.PROFILES]
    saved = out / "cues.json"  # tests/data/td_cues.json is one of these
    if saved.is_file():
        recordings = json.loads(saved.read_text())
    else:
        recordings = {p.name: {c: record(p, c) for c in ("mechanical", "transparent")} for p in people}
        saved.write_text(json.dumps(recordings))
    base = {p.name: p.open().profile for p in people}  # type: ignore[attr-defined]
    results = []
    for gaze, reverse, carry, hesitation in itertools.product(*GRID.values()):
        chosen = {"gaze_reaction_s": gaze, "reverse_s": reverse, "carry": carry, "hesitation": hesitation}
        profiles = {
            name: dataclasses.replace(
                copy.deepcopy(p), gaze_reaction_s=gaze, reverse_s=reverse, carry=carry,
                hesitation=hesitation,
            )
            for name, p in base.items()
        }  # fmt: skip
        results.append({"params": chosen, **score(profiles, recordings)})
    results.sort(key=lambda r: r["score"])
    shipped = score(base, recordings)
    (out / "fit.json").write_text(json.dumps({"shipped": shipped, "candidates": results}, indent=1))
    print(f"shipped profiles: score {shipped['score']:.1f}")
    for r in results[:10]:
        cells = ", ".join(f"{k} {v:+.1f}" for k, v in r["fig6"].items() if v is not None)
        print(f"{r['score']:8.1f}  {r['params']}\n          {cells}\n          {r['use']}")
    paper = ", ".join(f"{'.'.join(k)} {v[0]:+.2f}" for k, v in tr.PAPER_FIG6.items())
    print(f"paper: {paper}\n       {USE}")
    print(f"best: {np.round(results[0]['score'], 1)}")


if __name__ == "__main__":
    main()
