"""The MRLC experiment's rounds (:mod:`hrc.orchestrator.experiments.mrlc` runs them): one
learning run of the tree with a person, its policy's state kept at each budget (:func:`learn`),
one test phase with the policy frozen (:func:`test`), naive Bayes fitted to the questionnaires
(:func:`fitted_naive_bayes`), and the shipped tree's names (``TREE``, its policy ``POLICY``)::

    tree = load_tree(TREE)
    learned = learn(tree, person, seed=0, budgets=(50, 100))
    print(test(tree, person, seed=10_000, state=learned["snapshots"][100], tests=20)["success"])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hrc.errors import UsageError
from hrc.orchestrator.experiments import ParticipantFile, copy_state, drive, policy_variant, scene_world
from hrc.orchestrator.hri.mrlc_participant import MrlcParticipant, questionnaire
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import policy_specs, run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.policies.ddqn import INTENTIONS, without_memory
from hrc.policies.naive_bayes import NaiveBayes

TREE = "jenga_tower"
POLICY = "intent"  # the tree's choose policy


def variant(tree: TreeSpec, kind: str | None = None, frozen: bool = False, **params: Any) -> TreeSpec:
    """The tree with its policy of ``kind`` (the tree's own when None), learning or frozen, with
    ``params`` over the tree's own."""
    return policy_variant(tree, POLICY, kind, **({"frozen": True} if frozen else {}), **params)


def _runner(tree: TreeSpec, person: ParticipantFile, physics: str, period_s: float) -> Runner:
    participant = person.open()
    if not isinstance(participant, MrlcParticipant):
        raise UsageError(f"the mrlc experiment needs mrlc participants, got {type(participant).__name__}")
    return Runner(
        tree,
        world=scene_world(tree, physics, period_s),
        provide={PARTICIPANT: participant},
        time_limit_s=3600.0,
    )


def learn(
    tree: TreeSpec,
    person: ParticipantFile,
    seed: int,
    budgets: Sequence[int],
    start: Mapping[str, Any] | None = None,
    period_s: float = 0.1,
    memory: str = "kept",
) -> dict[str, Any]:
    """Towers with ``person`` until the policy has learned ``max(budgets)`` steps (from ``start``,
    a policy state, or from scratch; ``memory="emptied"``: a ddqn ``start`` without its replay
    memory, a new run of Algorithm 1); returns its state at each budget (``snapshots``) and what
    the learning run saw."""
    if start is not None and memory == "emptied" and "memory_s" in start:
        start = without_memory(start)
    runner = _runner(tree, person, "kinematic", period_s)
    snapshots: dict[int, dict[str, Any]] = {}
    steps = [0]
    rounds: list[dict[str, Any]] = []

    def hook() -> None:
        policy = run_policies(runner)[POLICY].policy
        if start:
            policy.load(start)
        if 0 in budgets:
            snapshots[0] = copy_state(policy.state())
        original = policy.learn

        def counted(decision: Any, reward: float, next_observation: Any = None) -> dict[str, Any]:
            info = original(decision, reward, next_observation)
            steps[0] += 1
            if steps[0] in budgets:
                snapshots[steps[0]] = copy_state(policy.state())
            return info

        policy.learn = counted  # type: ignore[method-assign]

    def go_on(result: EpisodeResult) -> bool:
        rounds.extend(result.record.get("feedback", []))
        return steps[0] < max(budgets)

    drive(runner, seed, go_on, start=hook)
    return {"snapshots": snapshots, "steps": steps[0], "learning_success": _rate(rounds, "right")}


def test(
    tree: TreeSpec,
    person: ParticipantFile,
    seed: int,
    state: Mapping[str, Any],
    tests: int,
    physics: str = "kinematic",
    period_s: float = 0.1,
) -> dict[str, Any]:
    """``tests`` rounds with the policy frozen at ``state``; success = it acted on what the person meant."""
    runner = _runner(variant(tree, frozen=True), person, physics, period_s)
    rounds: list[dict[str, Any]] = []

    def hook() -> None:
        if state:
            run_policies(runner)[POLICY].policy.load(state)

    def go_on(result: EpisodeResult) -> bool:
        rounds.extend(result.record.get("feedback", []))
        return len(rounds) < tests

    drive(runner, seed, go_on, start=hook)
    rounds = rounds[:tests]
    return {
        "tests": len(rounds),
        "success": _rate(rounds, "right"),
        "feedback_positive": float(np.mean([r["reward"] > 0 for r in rounds])),
        "meant": _counts(r["meant"] for r in rounds),
        "wrong": _counts(f"{r['meant']}->{r['done']}" for r in rounds if not r["right"]),
    }


def fitted_naive_bayes(tree: TreeSpec, people: Sequence[ParticipantFile]) -> dict[str, Any]:
    """The state of the tree's naive Bayes fitted to ``people``'s questionnaires (one answer per
    intention each, :func:`~hrc.orchestrator.hri.mrlc_participant.questionnaire`), with the tree's
    keyword table and the policy's own parameters."""
    keywords = tree.blackboard.get("keywords") or {}
    examples = []
    for person in people:
        participant = person.open()
        if not isinstance(participant, MrlcParticipant):
            raise UsageError(f"the mrlc experiment needs mrlc participants, got {type(participant).__name__}")
        examples += questionnaire(participant.profile, keywords)
    spec = policy_specs(tree)[POLICY]
    params = {k: v for k, v in spec.params.items() if k in {p.name for p in NaiveBayes.params}}
    nb = NaiveBayes(np.random.default_rng(0), **params)
    nb.fit(examples, INTENTIONS)
    return nb.state()


def _test_seed(seed: int, k: int) -> int:
    return 10_000 + 1000 * seed + k  # a test's seeds are apart from every learning run's


def _rate(rounds: Sequence[Mapping[str, Any]], key: str) -> float | None:
    return float(np.mean([bool(r[key]) for r in rounds])) if rounds else None


def _counts(items: Any) -> dict[str, int]:
    out: dict[str, int] = {}
    for item in items:
        out[item] = out.get(item, 0) + 1
    return dict(sorted(out.items()))
