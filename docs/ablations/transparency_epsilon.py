"""`hrc experiment transparency` with the exploration rate falling linearly to 0 over the
session's 100 actions (`epsilon_schedule: linear`, `epsilon_horizon: 100`) instead of the
default's x 0.95 per action, everything else as in the full run. Also: `--teachers-never-err`
runs the default schedule with every teacher's `wrong_feedback` set to 0.

    python docs/ablations/transparency_epsilon.py OUT                        # about 9 minutes on 2 cores
    python docs/ablations/transparency_epsilon.py OUT --teachers-never-err

It runs the full protocol (five teachers, seeds 0-4, the four conditions) and writes
OUT/figures.json and the plots, keyed as the experiment's."""

from __future__ import annotations

import sys
from pathlib import Path

from hrc.orchestrator.experiments import make_setup, transparency
from hrc.orchestrator.hri.participant import profiles_dir


def main() -> None:
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    out = Path(args[0] if args else "transparency_epsilon")
    out.mkdir(parents=True, exist_ok=True)
    people = None
    if "--teachers-never-err" in sys.argv:
        folder = out / "teachers"
        folder.mkdir(exist_ok=True)
        people = []
        for name in transparency.PROFILES:
            lines = (profiles_dir() / f"{name}.yaml").read_text().splitlines()
            text = "\n".join(
                "wrong_feedback: 0.0" if ln.startswith("wrong_feedback:") else ln for ln in lines
            )
            (folder / f"{name}.yaml").write_text(text + "\n")
            people.append(folder / f"{name}.yaml")
    else:
        transparency.SETTINGS["full"] = {
            **transparency.SETTINGS["full"],
            "td_expressive": {"epsilon_schedule": "linear", "epsilon_horizon": 100},
        }
    figures = transparency.run(out, make_setup("transparency", participants=people), lambda s, f: None)
    print("\n".join(transparency.summary(figures)))


if __name__ == "__main__":
    main()
