"""What the transparency experiment's teachers said through the joystick
(:mod:`hrc.orchestrator.experiments.transparency` reports it): Fig. 5's feedback over the action
(:func:`_over_time`), Fig. 6's sub-action windows beside the paper's (:func:`windows_of`,
:func:`window_mean`, :func:`fig6`), when the feedback began (:func:`_onsets`), how the stick was
used (:func:`_use`), wrong rewards (:func:`_wrong_rate`); and a teacher replayed on the cues an
action showed, without the robot (:func:`cue_segments`, :func:`replay`)::

    readings = replay(open_participant("td_01").profile, recorded_actions, seed=1)
    windows = fig6({"td_01": [{**a, "readings": r} for a, r in zip(recorded_actions, readings)]})
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import stats
from hrc.orchestrator.hri.td_teacher import TdTeacher, TdTeacherProfile

#: The kinds of action Fig. 5 tells apart.
KINDS = ("mechanical", "certain", "uncertain")
RATE_HZ = 100.0  # the joystick's (the tree's joystick node reads at it)
BIN_S = 0.1


def _kind(condition: str, action: Mapping[str, Any]) -> str:
    return "mechanical" if condition.startswith("mechanical") else str(action["movement"])


def _wrong_rate(run: Mapping[str, Any]) -> float:
    acts = [a for e in run["epochs"] for a in e["actions"]]
    wrong = sum(1 for a in acts if (a["reward"] > 0) != a["right"])
    return wrong / len(acts)


def _over_time(actions: Sequence[Mapping[str, Any]], condition: str, horizon_s: float) -> dict[str, Any]:
    """Fig. 5: per kind of action and right / wrong, the joystick's mean and sd in 0.1 s bins."""
    per = round(BIN_S * RATE_HZ)
    bins = round(horizon_s / BIN_S)
    out: dict[str, Any] = {}
    for kind in KINDS:
        mine = [a for a in actions if _kind(condition, a) == kind]
        if not mine:
            continue
        entry: dict[str, Any] = {
            "gaze_s": _mean([a["gaze_s"] for a in mine]),
            "hesitate_s": _mean([a["hesitate_s"] for a in mine]),
            "point_s": _mean([a["point_s"] for a in mine]),
        }
        for verdict, right in (("right", True), ("wrong", False)):
            series = [a["readings"] for a in mine if a["right"] == right]
            means, sds = [], []
            for b in range(bins):
                values = [v for s in series for v in s[b * per : (b + 1) * per]]
                means.append(round(float(np.mean(values)), 3) if values else None)
                sds.append(round(float(np.std(values)), 3) if values else None)
            entry[verdict] = {"mean": means, "sd": sds, "actions": len(series)}
        out[kind] = entry
    return out


#: Fig. 6 and Sec. V-B (papers/003 line 236): the mean feedback of the paper's 23 teachers in a
#: window of the action, and its sd over them: (kind, window, right/wrong) -> (mean, sd).
PAPER_FIG6: dict[tuple[str, str, str], tuple[float, float]] = {
    ("certain", "gaze", "right"): (6.81, 16.25),
    ("certain", "gaze", "wrong"): (0.65, 14.68),
    ("certain", "gaze_to_pointing", "wrong"): (-5.58, 26.6),  # "from second 2.5 to the second 3.5"
    ("uncertain", "hesitation", "right"): (-4.86, 17.9),
    ("uncertain", "hesitation", "wrong"): (-6.59, 28.62),
    ("uncertain", "gaze", "right"): (1.41, 35.2),
    ("uncertain", "gaze", "wrong"): (-21.24, 40.29),
    ("uncertain", "gaze_second_half", "right"): (4.69, 34.38),
}
PAPER_TEACHERS = 23


def windows_of(action: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    """The sub-actions of Fig. 6 of one action, as [start, end) in seconds from its start: the
    hesitation (uncertain), the gaze, its second half, a second either side of the pointing's
    start, and the pointing to the end.

    >>> a = {"hesitate_s": 0.0, "gaze_s": 5.0, "point_s": 7.0, "readings": [0.0] * 1200}
    >>> windows_of(a)["gaze_second_half"], windows_of(a)["pointing"]
    ((6.0, 7.0), (7.0, 12.0))
    """
    end = len(action["readings"]) / RATE_HZ
    gaze, point, hesitate = action.get("gaze_s"), action.get("point_s"), action.get("hesitate_s")
    out: dict[str, tuple[float, float]] = {}
    if point is not None:
        out["pointing"] = (point, end)
        out["gaze_to_pointing"] = (max(0.0, point - 0.5), min(end, point + 0.5))
    if gaze is not None and point is not None and gaze < point:
        out["gaze"] = (gaze, point)
        out["gaze_second_half"] = ((gaze + point) / 2, point)
    if hesitate is not None and gaze is not None and hesitate < gaze:
        out["hesitation"] = (hesitate, gaze)
    return out


def window_mean(action: Mapping[str, Any], window: str) -> float | None:
    """The mean joystick reading of ``action`` in its sub-action ``window`` (None: it has none)."""
    span = windows_of(action).get(window)
    if span is None:
        return None
    a, b = round(span[0] * RATE_HZ), round(span[1] * RATE_HZ)
    values = action["readings"][a:b]
    return float(np.mean(values)) if values else None


def fig6(groups: Mapping[str, Sequence[Mapping[str, Any]]], condition: str = "transparent") -> dict[str, Any]:
    """Fig. 6's window means measured: for every (kind, window, verdict) the paper reports, the
    mean of each group's (a teacher's, or a session's) mean over its actions, their sd over the
    groups, and the paper's mean, sd and standard error (sd / sqrt 23) beside it."""
    out: dict[str, Any] = {}
    for (kind, window, verdict), (mean, spread) in PAPER_FIG6.items():
        means = []
        for actions in groups.values():
            values = [
                window_mean(a, window)
                for a in actions
                if _kind(condition, a) == kind and a["right"] == (verdict == "right")
            ]
            known = [v for v in values if v is not None]
            if known:
                means.append(float(np.mean(known)))
        out[f"{kind}.{window}.{verdict}"] = {
            **(stats(means) if means else {"mean": None, "sd": None, "n": 0}),
            "paper": {"mean": mean, "sd": spread, "se": spread / PAPER_TEACHERS**0.5},
        }
    return out


def cue_segments(seen: Sequence[tuple[float, Mapping[str, Any]]]) -> dict[str, Any]:
    """What a teacher saw of one action, compactly: the step, the first reading's time, the
    number of readings (at :data:`RATE_HZ`), and each cue's runs as ``[kind, ball, first, last]``
    (reading indices; ``seen`` is the action's ``(t, {"step", "gaze", "pointing", "hand"})``).

    >>> seen = [(0.0, {"step": 2, "gaze": None}), (0.01, {"step": 2, "gaze": "ball_red"}),
    ...         (0.02, {"step": 2, "gaze": "ball_red"})]
    >>> cue_segments(seen)
    {'step': 2, 't0': 0.0, 'n': 3, 'runs': [['gaze', 'ball_red', 1, 2]]}
    """
    runs: list[list[Any]] = []
    for k, (_, cues) in enumerate(seen):
        for kind in ("gaze", "pointing", "hand"):
            ball = cues.get(kind)
            if not isinstance(ball, str):
                continue
            run = next((r for r in reversed(runs) if r[0] == kind), None)
            if run is not None and run[1] == ball and run[3] == k - 1:
                run[3] = k
            else:
                runs.append([kind, ball, k, k])
    return {"step": seen[0][1].get("step"), "t0": seen[0][0], "n": len(seen), "runs": runs}


def replay(profile: TdTeacherProfile, actions: Sequence[Mapping[str, Any]], seed: int) -> list[list[float]]:
    """The readings a teacher of ``profile`` gives to recorded ``actions`` (each with ``cues``, from
    :func:`cue_segments`), in turn, the stick carried from one to the next; the robot is not run."""
    teacher = TdTeacher(profile)
    teacher.reset(seed)
    out = []
    for action in actions:
        cues = action["cues"]
        teacher.joystick_begin(cues["t0"])
        readings = []
        for k in range(cues["n"]):
            seen: dict[str, Any] = {"step": cues["step"], "gaze": None, "pointing": None, "hand": None}
            for kind, ball, first, last in cues["runs"]:
                if first <= k <= last:
                    seen[kind] = ball
            readings.append(teacher.joystick(seen, cues["t0"] + k / RATE_HZ))
        out.append(readings)
    return out


def _mean(values: Sequence[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return round(float(np.mean(known)), 3) if known else None


def _onsets(actions: Sequence[Mapping[str, Any]], condition: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind in KINDS:
        times = []
        for a in actions:
            if _kind(condition, a) != kind or a["point_s"] is None:
                continue
            first = next((k for k, v in enumerate(a["readings"]) if abs(v) >= 50.0), None)
            if first is not None:
                times.append(first / RATE_HZ - a["point_s"])
        if times:
            out[kind] = stats(times)
    return out


def _use(actions: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    right = np.array([v for a in actions if a["right"] for v in a["readings"]])
    wrong = np.array([v for a in actions if not a["right"] for v in a["readings"]])

    def share(values: np.ndarray, low: float, high: float) -> float | None:
        return float(np.mean((values >= low) & (values <= high))) if values.size else None

    return {
        "right_0_25": share(right, 0.0, 25.0),
        "right_75_100": share(right, 75.0, 100.0),
        "wrong_-25_0": share(wrong, -25.0, 0.0),
        "wrong_-100_-75": share(wrong, -100.0, -75.0),
    }
