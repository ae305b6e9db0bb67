"""What ERAO's settings did during the online phase of an ``hrc experiment erao`` run, per
participant over its seeds: docs/experiments.md's table of why a target was missed.

Reads ``DIR/figures.json`` (each session's ``handover_log``: minute, true emotion, speed,
drop-off, delay; each participant's ``reachable_settings``) and prints, per participant and
window: the share of handovers in a setting with no negative emotion and the negative rate
there and elsewhere; how often a handover in such a setting was followed by another in the same
setting; the share with the speed off its default; the minute of each seed's first change of
speed::

    hrc experiment erao --out DIR
    python docs/erao_drift.py DIR
"""

from __future__ import annotations

import itertools
import json
import sys
from pathlib import Path
from typing import Any

NEGATIVE = {"anger", "disgust", "fear", "sadness"}
SPEED = {"stop": "stop", 0.3: "slow", 0.6: "default"}
DELAY = {0.0: "no_delay", 1.0: "slight_delay", 3.0: "heavy_delay"}


def setting(handover: list[Any]) -> tuple[str, str, str]:
    """``(movement_speed, drop_off_distance, reaction_time)`` of a ``handover_log`` row."""
    _, _, speed, drop_off, delay = handover
    return SPEED[speed], drop_off, DELAY[delay]


def drift(figures: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Per participant, the figures the module docstring lists."""
    out: dict[str, dict[str, Any]] = {}
    for name, person in figures["per_participant"].items():
        suiting = {
            (s["movement_speed"], s["drop_off_distance"], s["reaction_time"])
            for s in person["reachable_settings"]
        }
        logs = [run["online"]["erao"]["handover_log"] for run in figures["sessions"][name]]
        windows = []
        for lo, hi in person["online_windows_minutes"]:
            rows = [h for log in logs for h in log if lo <= h[0] < hi]
            good = [h for h in rows if setting(h) in suiting]
            bad = [h for h in rows if setting(h) not in suiting]
            windows.append(
                {
                    "minutes": [lo, hi],
                    "handovers": len(rows),
                    "in_a_suiting_setting": len(good) / len(rows) if rows else None,
                    "negative_there": sum(h[1] in NEGATIVE for h in good) / len(good) if good else None,
                    "negative_elsewhere": sum(h[1] in NEGATIVE for h in bad) / len(bad) if bad else None,
                    "speed_off_default": sum(h[2] != 0.6 for h in rows) / len(rows) if rows else None,
                }
            )
        kept = left = 0
        for log in logs:
            for a, b in itertools.pairwise(log):
                if setting(a) in suiting:
                    kept += setting(b) == setting(a)
                    left += setting(b) != setting(a)
        first_speed_change = [next((h[0] for h in log if h[2] != 0.6), None) for log in logs]
        out[name] = {
            "suiting_settings": len(suiting),
            "windows": windows,
            "after_a_suiting_setting_kept": kept,
            "after_a_suiting_setting_left": left,
            "first_speed_change_minute": first_speed_change,
        }
    return out


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    if len(args) != 1:
        print("usage: python docs/erao_drift.py DIR (the --out of hrc experiment erao)", file=sys.stderr)
        return 2
    path = Path(args[0]) / "figures.json"
    try:
        figures = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        print(f"{path}: cannot read the figures ({exc})", file=sys.stderr)
        return 2
    print(json.dumps(drift(figures), indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
