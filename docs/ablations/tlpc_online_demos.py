"""`hrc experiment tlpc`'s DQfD with the demonstrations only a starting point: the re-training
between fetches draws none of its samples from the demonstration buffer
(`online_demo_fraction: 0`, the tree's default 0.5), everything else as in the full run.

    python docs/ablations/tlpc_online_demos.py OUT     # about 15 minutes on 2 cores

It runs the full protocol (five teachers, seeds 0-4) for the `dqfd` learner alone and writes
OUT/figures.json and OUT/learning_curves.png, keyed `dqfd` as the experiment's."""

from __future__ import annotations

import sys
from pathlib import Path

from hrc.orchestrator.experiments import make_setup, tlpc


def main() -> None:
    out = Path(sys.argv[1] if len(sys.argv) > 1 else "tlpc_online_demos")
    out.mkdir(parents=True, exist_ok=True)
    tlpc.SETTINGS["full"] = {**tlpc.SETTINGS["full"], "dqfd": {"online_demo_fraction": 0.0}}
    tlpc.LEARNERS = ("dqfd",)
    figures = tlpc.run(out, make_setup("tlpc"), lambda stage, fraction: None)
    print("\n".join(tlpc.summary(figures)))


if __name__ == "__main__":
    main()
