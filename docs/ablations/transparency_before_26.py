"""`hrc experiment transparency` with what issue 26 changed put back, one change at a time or all:

- ``--teachers``: the teachers before issue 26 (docs/ablations/profiles/td_before_26: deliberate
  sign errors 0.05-0.25 of actions, no gaze reaction, no carry-over, no slower reversal);
- ``--schedule``: epsilon falling x 0.95 per action (``epsilon_schedule: exponential``) instead
  of linearly over the session's 100 actions;
- ``--timing``: the robot's gaze of 2 s and hesitation of 5 s instead of Fig. 5's 3 s and 6 s.

Everything else is the full run (five teachers, seeds 0-4, the four conditions)::

    python docs/ablations/transparency_before_26.py OUT --teachers --schedule --timing   # ~10 min on 2 cores
    python docs/ablations/transparency_before_26.py OUT --schedule

It writes OUT/figures.json and the plots, keyed as the experiment's, and prints its summary."""

from __future__ import annotations

import sys
from pathlib import Path

from hrc.orchestrator.experiments import run_experiment, summary, transparency

OLD = Path(__file__).parent / "profiles" / "td_before_26"


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = Path(args[0] if args else "transparency_before_26")
    people = sorted(OLD.glob("td_*.yaml")) if "--teachers" in sys.argv else None
    if "--schedule" in sys.argv:
        transparency.SETTINGS["full"] = {
            **transparency.SETTINGS["full"],
            "td_expressive": {"epsilon_schedule": "exponential"},
        }
    if "--timing" in sys.argv:
        transparency.SETTINGS["full"] = {
            **transparency.SETTINGS["full"],
            "blackboard": {"gaze_hold_s": 2.0, "hesitation_s": 5.0},
        }
    figures = run_experiment("transparency", out, participants=people)
    print("\n".join(summary("transparency", figures)))


if __name__ == "__main__":
    main()
