"""The MRLC experiment's figures (:mod:`hrc.orchestrator.experiments.mrlc` merges its units'
results with them): the paper's (``PAPER``), per participant and pooled over seeds at each budget
(:func:`_per_participant`, :func:`_pooled_budgets`), the new user (:func:`_new_user`), the
learners compared (:func:`_comparison`), the Bayes ceilings (:func:`_ceilings`) and every setting
that shaped them (:func:`_hyperparameters`)::

    figures["success_rate"] = _pooled_budgets(budgets_runs, settings["budgets"])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import ParticipantFile, stats
from hrc.orchestrator.hri.mrlc_participant import MrlcParticipant, bayes_ceiling
from hrc.orchestrator.hri.policyset import policy_specs
from hrc.orchestrator.spec import TreeSpec
from hrc.policies.ddqn import Ddqn
from hrc.policies.naive_bayes import NaiveBayes

from .mrlc_learning import POLICY, TREE

#: The paper's figures (Sec. 4.4): Fig. 9 / Table 4 at 850 and 1000 (mean of its two users'
#: failures out of 100), Table 5 at 800, Fig. 11's user #2 at 700.
PAPER = {
    "success_rate_at_850": 0.92,
    "success_rate_at_1000": 0.815,
    "new_user_success_rate_at_800": 0.93,
    "ddqn_accuracy_at_700": 0.907,
    "naive_bayes_accuracy_at_700": 0.643,
}
LEARNERS = ("ddqn", "naive_bayes")


def _short(kind: str) -> str:
    return "ddqn" if kind == "ddqn" else "naive_bayes"


def _without_state(run: Mapping[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in run.items() if k != "last_state"}


def _ablations(settings: Mapping[str, Any]) -> tuple[tuple[str, str], ...]:
    """(c)'s ablations: the ddqn with the other memory reading, naive Bayes trained the other way."""
    return (
        ("ddqn", settings["memory_ablation"]),
        *(("naive_bayes", h) for h in settings["naive_bayes_ablation"]),
    )


def _ceilings(
    tree: TreeSpec, people: Sequence[ParticipantFile], runs: Sequence[Mapping[str, Any]], budget: int
) -> dict[str, dict[str, Any]]:
    """Per person, the Bayes ceiling (:func:`~hrc.orchestrator.hri.mrlc_participant.bayes_ceiling`)
    of each seed's test at ``budget``, with the intentions they meant in it, over the seeds."""
    keywords = tree.blackboard.get("keywords") or {}
    by_name = {p.name: p for p in people}
    out: dict[str, list[float]] = {}
    for r in runs:
        participant = by_name[r["person"]].open()
        assert isinstance(participant, MrlcParticipant)
        meant = r["tests"][str(budget)]["meant"]
        out.setdefault(r["person"], []).append(bayes_ceiling(participant.profile, keywords, meant))
    return {name: stats(values) for name, values in out.items()}


def _per_participant(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in dict.fromkeys(r["person"] for r in runs):
        mine = [r for r in runs if r["person"] == name]
        out[name] = {
            "success": {str(b): stats([r["tests"][str(b)]["success"] for r in mine]) for b in budgets},
            "feedback_positive": {
                str(b): stats([r["tests"][str(b)]["feedback_positive"] for r in mine]) for b in budgets
            },
            "learning_success": stats([r["learning_success"] for r in mine]),
        }
    return out


def _pooled_budgets(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    """Over people: each seed's mean over the people, then mean and sd over the seeds."""
    out = {}
    seeds = sorted({r["seed"] for r in runs})
    for b in budgets:
        per_seed = [np.mean([r["tests"][str(b)]["success"] for r in runs if r["seed"] == s]) for s in seeds]
        out[str(b)] = stats([float(v) for v in per_seed])
    return out


def _new_user(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    per_person: dict[str, dict[str, list[float]]] = {}
    for r in runs:
        for name, tests in r["new_users"].items():
            for b in budgets:
                per_person.setdefault(name, {}).setdefault(str(b), []).append(tests[str(b)]["success"])
    pooled = {}
    for b in budgets:
        per_seed = [np.mean([t[str(b)]["success"] for t in r["new_users"].values()]) for r in runs]
        pooled[str(b)] = stats([float(v) for v in per_seed])
    return {
        "memory": next((r["memory"] for r in runs), None),
        "budgets": list(budgets),
        "pooled": pooled,
        "per_participant": {
            name: {b: stats(v) for b, v in cells.items()} for name, cells in per_person.items()
        },
        "first_users": {str(r["seed"]): r["first"] for r in runs},
    }


def _comparison(
    runs: Sequence[Mapping[str, Any]], budgets: Sequence[int], kinds: Sequence[str] = LEARNERS
) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind in kinds:
        mine = [r for r in runs if r["kind"] == kind]
        out[kind] = {}
        for u in (0, 1):
            cells = {}
            for b in budgets:
                seeds = sorted({r["seed"] for r in mine})
                per_seed = [
                    float(np.mean([r["tests"][u][str(b)]["success"] for r in mine if r["seed"] == s]))
                    for s in seeds
                ]
                cells[str(b)] = stats(per_seed)
            out[kind][f"user_{u + 1}"] = cells
    out["pairs"] = sorted({tuple(r["users"]) for r in runs})
    out["how"] = {kind: next((r["how"] for r in runs if r["kind"] == kind), None) for kind in kinds}
    return out


def _hyperparameters(tree: TreeSpec, settings: Mapping[str, Any]) -> dict[str, Any]:
    spec = policy_specs(tree)[POLICY]
    learners = {}
    for cls in (Ddqn, NaiveBayes):
        given = spec.params if cls.kind == spec.kind else {}
        learners[cls.kind] = {p.name: given.get(p.name, p.default) for p in cls.params}
    return {
        "tree": TREE,
        "policy": POLICY,
        "learners": learners,
        "protocol": {k: list(v) if isinstance(v, tuple) else v for k, v in settings.items()},
        "physics": "kinematic (learning and tests); dynamic for the dynamic_check sample, period 0.02 s",
        "eq2_reward": 10.0,
        "eq2_neutral": "positive (spoken_feedback's 'neutral': Fig. 7 reads 'That is it', VADER 0.5, "
        "as positive)",
    }
