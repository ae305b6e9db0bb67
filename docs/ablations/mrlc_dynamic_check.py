"""The dynamic sample of `hrc experiment mrlc`, again, paired: the same learned parameters and
the same test seed in kinematic and in dynamic physics, so that only the physics differs.

    python docs/ablations/mrlc_dynamic_check.py          # about 10 minutes on 2 cores

It relearns the three learners the full run tests in dynamic physics (seed 0; the runs are
deterministic, so they are the full run's), tests each 100 times in both physics on the seed of
the full run's kinematic test, and prints the success rates and the intentions meant."""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor

from hrc.orchestrator.experiments import ParticipantFile, mrlc
from hrc.orchestrator.hri.participant import profiles_dir
from hrc.orchestrator.treefile import load_tree

FULL = mrlc.SETTINGS["full"]


def person(name: str) -> ParticipantFile:
    return ParticipantFile(name, profiles_dir() / f"{name}.yaml", "")


def case(which: str) -> dict:
    tree = load_tree(mrlc.TREE)
    p = FULL["period_s"]
    if which == "budgets":  # (a): mrlc_01, seed 0, 1000 steps; its kinematic test seed
        state = mrlc.learn(tree, person("mrlc_01"), 0, (1000,), period_s=p)["snapshots"][1000]
        who, seed = person("mrlc_01"), mrlc._test_seed(0, 4)
    elif which == "new_user":  # (b): mrlc_01 800 steps, then mrlc_02 1000 steps
        base = mrlc.learn(tree, person("mrlc_01"), 0, (800,), period_s=p)["snapshots"][800]
        state = mrlc.learn(
            tree,
            person("mrlc_02"),
            100,
            (0, 400, 600, 800, 1000),
            start=base,
            period_s=p,
            memory=FULL["new_user_memory"],
        )["snapshots"][1000]
        who, seed = person("mrlc_02"), mrlc._test_seed(0, 14)
    else:  # (c): ddqn, mrlc_01 700 steps, then mrlc_02 700 steps
        tree = mrlc.variant(tree, "ddqn")
        first = mrlc.learn(tree, person("mrlc_01"), 0, (300, 500, 700), period_s=p)["snapshots"][700]
        state = mrlc.learn(
            tree,
            person("mrlc_02"),
            500,
            (300, 500, 700),
            start=first,
            period_s=p,
            memory=FULL["new_user_memory"],
        )["snapshots"][700]
        who, seed = person("mrlc_02"), mrlc._test_seed(0, 62)
    kinematic = mrlc.test(tree, who, seed, state, 100, period_s=p)
    dynamic = mrlc.test(tree, who, seed, state, 100, physics="dynamic", period_s=0.02)
    return {"case": which, "kinematic": kinematic, "dynamic": dynamic}


if __name__ == "__main__":
    with ProcessPoolExecutor(2) as pool:
        for result in pool.map(case, ["budgets", "new_user", "compare"]):
            print(json.dumps(result))
