"""The transparency teachers calibrated to what paper 003 measured of its teachers (issue 26):
Fig. 6's mean feedback per sub-action and Sec. V-B's use of the stick, from the shipped profiles
replayed on what the shipped tree showed them (tests/data/td_cues.json, recorded by
docs/calibration/td_teacher_fig6.py)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from hrc.orchestrator.experiments import transparency as tr
from hrc.orchestrator.hri.participant import open_participant

CUES = json.loads((Path(__file__).parent / "data" / "td_cues.json").read_text())
OLD = Path(__file__).parents[1] / "docs" / "ablations" / "profiles" / "td_before_26"
USE = {"right_0_25": 0.65, "right_75_100": 0.30, "wrong_-25_0": 0.59, "wrong_-100_-75": 0.33}


def measured(profiles):
    transparent, mechanical = {}, []
    for name, profile in profiles.items():
        acts = CUES[name]["transparent"]
        transparent[name] = [
            {**a, "readings": r} for a, r in zip(acts, tr.replay(profile, acts, 1), strict=True)
        ]
        acts = CUES[name]["mechanical"]
        mechanical += [{**a, "readings": r} for a, r in zip(acts, tr.replay(profile, acts, 2), strict=True)]
    return tr.fig6(transparent), tr._use(mechanical)


def test_the_shipped_teachers_give_fig6s_feedback_within_three_standard_errors():
    windows, use = measured({n: open_participant(n).profile for n in tr.PROFILES})
    for key, cell in windows.items():
        z = (cell["mean"] - cell["paper"]["mean"]) / cell["paper"]["se"]
        assert abs(z) < 3.0, (key, cell["mean"], cell["paper"]["mean"])
    for key, want in USE.items():
        assert use[key] == pytest.approx(want, abs=0.08), key


def test_the_teachers_before_issue_26_do_not():
    """The check can fail: the old teachers answer a certain action's gaze at once, 42 below the
    paper's near-zero feedback on a wrong one."""
    windows, _ = measured({f.stem: open_participant(str(f)).profile for f in sorted(OLD.glob("td_*.yaml"))})
    cell = windows["certain.gaze.wrong"]
    assert (cell["mean"] - cell["paper"]["mean"]) / cell["paper"]["se"] < -5.0


def test_the_compact_cues_give_back_what_the_teacher_saw_at_every_reading():
    """cue_segments keeps every reading's cues: gaze then pointing at one ball, a hover that
    moves from ball to ball and comes back."""
    balls = ["ball_red"] * 30 + ["ball_blue"] * 20 + ["ball_red"] * 10
    seen = [
        (5.0 + k / 100, {"step": 3, "gaze": None, "pointing": None, "hand": b}) for k, b in enumerate(balls)
    ]
    for k in range(80):
        pointing = "ball_red" if k > 40 else None
        seen.append((5.6 + k / 100, {"step": 3, "gaze": "ball_red", "pointing": pointing, "hand": None}))
    cues = tr.cue_segments(seen)
    assert cues["n"] == 140 and cues["t0"] == 5.0 and len(cues["runs"]) == 5
    for k, (_, want) in enumerate(seen):
        got = {"step": 3, "gaze": None, "pointing": None, "hand": None}
        got.update({kind: ball for kind, ball, first, last in cues["runs"] if first <= k <= last})
        assert got == want, k
