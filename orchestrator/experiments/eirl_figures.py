"""The eIRL experiment's figures (:mod:`hrc.orchestrator.experiments.eirl` merges its units'
results with them): per participant over seeds and pooled (:func:`_figures`), issue 11's targets
(:func:`_targets`), the best match one deviation vector per pair could get
(:func:`one_vector_ceiling`) and every setting that shaped them (:func:`_hyperparameters`)::

    >>> one_vector_ceiling([("p", ["retry", "tray"], "retry")])
    1.0
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import Setup
from hrc.orchestrator.hri.policyset import policy_specs
from hrc.orchestrator.treefile import load_tree
from hrc.policies.eirl import DeviationQ, ExploreHandling

from .eirl_phases import KINDS, MISSES, POLICY, STEPS, TIMED_KIND, TREE, Settings


def _stat(values: Sequence[float]) -> dict[str, Any]:
    array = np.asarray(values, dtype=float)
    return {
        "mean": round(float(array.mean()), 6) if array.size else None,
        "sd": round(float(array.std(ddof=1)), 6) if array.size > 1 else None,  # one seed: no spread
        "seeds": [round(float(v), 6) for v in array],
    }


def one_vector_ceiling(situations: Sequence[tuple[Any, Sequence[str], str]]) -> float:
    """The best match any fixed deviation vector per (s_t, a_ti) could get on ``situations``.

    Each situation is ``(pair, proposed actions, stated action)``. A vector taught by a like holds
    r_max at one action and 0 elsewhere (Fig. 3, lines 20-28), so the robot takes that action
    where it is proposed and breaks a tie of zeros at random among the proposed ones where it is
    not (line 17; expected match 1 / the number proposed); a vector of zeros asks, which is no
    match. The ceiling picks, per pair, the one action that matches most of that pair's
    situations, and returns the mean over all of them (0.0 for none). It is what the learner
    could reach at best with teachers who never err, so a target above it cannot be met by one
    vector per pair on these situations::

        >>> one_vector_ceiling([("p", ["retry", "tray"], "retry"), ("p", ["tray", "giveup"], "tray")])
        0.75
    """
    if not situations:
        return 0.0
    by_pair: dict[Any, list[tuple[Sequence[str], str]]] = {}
    for pair, options, wanted in situations:
        by_pair.setdefault(pair, []).append((options, wanted))
    total = 0.0
    for cases in by_pair.values():
        candidates = {a for options, _ in cases for a in options}
        total += max(
            sum(
                (wanted == a) if a in options else (wanted in options) / len(options)
                for options, wanted in cases
            )
            for a in candidates
        )
    return total / len(situations)


def _per_seed_figures(r: dict[str, Any]) -> dict[str, Any]:
    taught = [e for e in r["test"]["deviations"] if e["taught"]]
    untaught = [e for e in r["test"]["deviations"] if not e["taught"]]
    timing = r["timing"]
    out = {
        "queries": sum(e["queries"] for e in taught) / len(taught) if taught else 0.0,
        "max_queries": max((e["queries"] for e in taught), default=0),
        "match": sum(e["match"] for e in taught) / len(taught) if taught else 0.0,
        # of the taught situations the robot handled on its own (it did not ask), the share where
        # its learned best action was the stated one: a question is counted by "queries" instead
        "learned_match": (
            sum(e["match"] for e in taught if e["robot_chose"]) / n_own
            if (n_own := sum(e["robot_chose"] for e in taught))
            else 0.0
        ),
        "ceiling": one_vector_ceiling(
            [((tuple(e["state"]), e["step"]), e["options"], e["stated"]) for e in taught]
        ),
        "mistakes": sum(e["mistake"] for e in taught),
        "misses": {m: sum(e["miss"] == m for e in taught) for m in MISSES},
        "situations": len(taught),
        "untaught": len(untaught),
        "untaught_queries": sum(e["queries"] for e in untaught),
    }
    if timing is not None:
        out["assisted"] = float(np.mean([timing[s]["assisted"]["handling_time_s"] for s in STEPS]))
        out["exploration"] = float(np.mean([timing[s]["exploration"]["handling_time_s"] for s in STEPS]))
    return out


def _figures(setup: Setup, settings: Settings, per_seed: dict[str, list[dict[str, Any]]]) -> dict[str, Any]:
    per_participant: dict[str, Any] = {}
    for name, runs in per_seed.items():
        f = [_per_seed_figures(r) for r in runs]
        timed = [r for r in runs if r["timing"] is not None]
        by_step = {
            s: {
                "actions": float(np.mean([r["timing"][s]["assisted"]["options"] for r in timed])),
                "assisted_s": _stat([r["timing"][s]["assisted"]["handling_time_s"] for r in timed]),
                "exploration_s": _stat([r["timing"][s]["exploration"]["handling_time_s"] for r in timed]),
                "assisted_executions": _stat([r["timing"][s]["assisted"]["executions"] for r in timed]),
                "exploration_executions": _stat([r["timing"][s]["exploration"]["executions"] for r in timed]),
                "all_liked": all(
                    r["timing"][s][m]["liked"] for r in timed for m in ("assisted", "exploration")
                ),
                "timed_seeds": [r["seed"] for r in timed],
            }
            for s in STEPS
        }
        per_participant[name] = {
            "test_queries_per_situation": _stat([x["queries"] for x in f]),
            "test_max_queries_at_a_situation": max(x["max_queries"] for x in f),
            "match_rate": _stat([x["match"] for x in f]),
            # the best match any one vector per (s_t, a_ti) could get on the same test situations
            "match_ceiling_one_vector": _stat([x["ceiling"] for x in f]),
            "learned_match_rate": _stat([x["learned_match"] for x in f]),
            "test_mistakes": _stat([x["mistakes"] for x in f]),
            "test_misses_summed_over_seeds": {m: sum(x["misses"][m] for x in f) for m in MISSES},
            "test_situations": _stat([x["situations"] for x in f]),
            "untaught_in_test": _stat([x["untaught"] for x in f]),
            "untaught_in_test_queries": _stat([x["untaught_queries"] for x in f]),
            "handling_time_assisted_s": _stat([x["assisted"] for x in f if "assisted" in x]),
            "handling_time_exploration_s": _stat([x["exploration"] for x in f if "exploration" in x]),
            "handling_by_step": by_step,
            "learning_queries": _stat([r["learning"]["queries"] for r in runs]),
            "learning_wrong_cards": _stat([r["learning"]["wrong_cards"] for r in runs]),
            "learning_dislikes": _stat([r["learning"]["dislikes"] for r in runs]),
            "taught_after_failed_handling": _stat(
                [r["learning"]["taught_after_failed_handling"] for r in runs]
            ),
            "learned_profile": {str(r["seed"]): r["learning"]["learned_profile"] for r in runs},
        }
    targets = _targets(per_participant)
    all_taught = [
        e for runs in per_seed.values() for r in runs for e in r["test"]["deviations"] if e["taught"]
    ]
    pooled = {
        "test_queries_per_situation": sum(e["queries"] for e in all_taught) / max(1, len(all_taught)),
        "match_rate": sum(e["match"] for e in all_taught) / max(1, len(all_taught)),
        "test_situations": len(all_taught),
        "handling_time_assisted_s": float(
            np.mean([p["handling_time_assisted_s"]["mean"] for p in per_participant.values()])
        ),
        "handling_time_exploration_s": float(
            np.mean([p["handling_time_exploration_s"]["mean"] for p in per_participant.values()])
        ),
    }
    return {
        "hyperparameters": _hyperparameters(setup, settings),
        "per_participant": per_participant,
        "pooled": pooled,
        "targets": targets,
        "runs": per_seed,
        "figures": ["fig6b_profiles.png", "fig6a_handling_time.png", "test.png"],
    }


def _targets(per_participant: dict[str, Any]) -> dict[str, Any]:
    """Issue 11's targets, per participant: at most one query at every taught situation of the
    test (``queries_at_most_one``, strict: no situation of any seed asked twice; the mean per
    situation is beside it, ``mean_queries_at_most_one``), a match of at least 0.9 (mean over
    seeds; ``match_at_least_0.9`` counts a situation where the robot asked as no match,
    ``learned_match_at_least_0.9`` judges the learned best action where the robot acted on its
    own, the question being counted by the first target), and assisted handling faster than
    exploring at every step with three or more actions (means over seeds)."""
    verdict: dict[str, Any] = {}
    for name, p in per_participant.items():
        faster = {
            s: row["assisted_s"]["mean"] < row["exploration_s"]["mean"]
            for s, row in p["handling_by_step"].items()
            if row["actions"] >= 3
        }
        verdict[name] = {
            "queries_at_most_one": p["test_max_queries_at_a_situation"] <= 1,
            "mean_queries_at_most_one": max(p["test_queries_per_situation"]["seeds"], default=0.0) <= 1.0,
            "match_at_least_0.9": p["match_rate"]["mean"] >= 0.9,
            "learned_match_at_least_0.9": p["learned_match_rate"]["mean"] >= 0.9,
            "assisted_faster": all(faster.values()),
            "faster_by_step": faster,
        }
    return {
        **verdict,
        "queries_at_most_one": all(v["queries_at_most_one"] for v in verdict.values()),
        "mean_queries_at_most_one": all(v["mean_queries_at_most_one"] for v in verdict.values()),
        "match_at_least_0.9": all(v["match_at_least_0.9"] for v in verdict.values()),
        "learned_match_at_least_0.9": all(v["learned_match_at_least_0.9"] for v in verdict.values()),
        "assisted_faster": all(v["assisted_faster"] for v in verdict.values()),
    }


def _hyperparameters(setup: Setup, settings: Settings) -> dict[str, Any]:
    tree = load_tree(TREE)
    spec = policy_specs(tree)[POLICY]
    teachers = {}
    for p in setup.participants:
        profile = p.open().profile  # type: ignore[attr-defined]
        teachers[p.name] = {
            "mistake_rate": profile.mistake_rate,
            "dislike_rate": profile.dislike_rate,
            "choice_time_s": profile.choice_time_s,
            "judge_time_s": profile.judge_time_s,
            "change_after_runs": profile.change_after_runs,
            "changed_handling": profile.changed_handling,
        }
    return {
        "tree": TREE,
        "learner": {"kind": spec.kind, "params": {**_defaults(DeviationQ), **spec.params}},
        "baseline": {"kind": "eirl_explore", "params": {**_defaults(ExploreHandling), **spec.params}},
        "teachers": teachers,
        "protocol": {
            **dataclasses.asdict(settings),
            "deviation_kinds": list(KINDS),
            "one_deviation_per_step_in_some_execution": True,
            "timed_deviation": TIMED_KIND,
            "test": "every learning execution that taught something, run again once, shuffled",
            "physics": "kinematic",
        },
    }


def _defaults(kind: type[DeviationQ]) -> dict[str, Any]:
    return {p.name: p.default for p in kind.params}
