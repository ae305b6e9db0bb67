"""The test phase of `hrc experiment tlpc` in dynamic physics, paired with the kinematic one: the
same learned parameters, the same test seed and the same drawn orderings, so that only the
physics differs.

    python docs/ablations/tlpc_dynamic_check.py          # a few minutes on 2 cores

It relearns tlpc_01's DQfD of seed 0 up to the end of its pre-training (the run is
deterministic, so it is the full run's), tests it on the full run's first test seed in
kinematic physics (0.1 s) and in dynamic physics (0.02 s), and prints the accept rates and the
verdicts that differ."""

from __future__ import annotations

import json
from concurrent.futures import ProcessPoolExecutor

from hrc.orchestrator.experiments import ParticipantFile, tlpc
from hrc.orchestrator.hri.participant import profiles_dir
from hrc.orchestrator.treefile import load_tree

FULL = tlpc.SETTINGS["full"]
PERSON = ParticipantFile("tlpc_01", profiles_dir() / "tlpc_01.yaml", "")


def test(physics: str) -> dict:
    tree = load_tree(tlpc.TREE)
    learned = tlpc.learn(tree, PERSON, "dqfd", 0, {**FULL, "after_switch": 0})
    state = learned["snapshots"]["after_pretraining"]
    period = 0.02 if physics == "dynamic" else FULL["period_s"]
    return tlpc.test(tree, PERSON, "dqfd", tlpc._test_seed(0, 0), state, FULL, physics, period)


def main() -> None:
    with ProcessPoolExecutor(2) as pool:
        kinematic, dynamic = pool.map(test, ("kinematic", "dynamic"))
    out = {}
    for name, result in (("kinematic", kinematic), ("dynamic", dynamic)):
        out[name] = {part: result[part] for part in ("from_start", "jump_in")}
        out[name]["failed_fetches"] = sum(r["failed_fetches"] for r in result["runs"])
    pairs = zip(kinematic["runs"], dynamic["runs"], strict=True)
    out["collaborations_that_differ"] = [
        k for k, (a, b) in enumerate(pairs) if (a["word"], a["rejections"]) != (b["word"], b["rejections"])
    ]
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
