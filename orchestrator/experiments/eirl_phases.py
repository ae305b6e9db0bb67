"""The eIRL experiment's phases in the tree (:mod:`hrc.orchestrator.experiments.eirl` runs
them): learning with deviations introduced at random and the test that meets the taught
situations again (:func:`_learn_and_test`, each handling judged against the profile file's
:class:`StatedPreference` by :func:`_judged`), and Fig. 6a's handling-time trials
(:func:`_trials`); the shipped tree's names, the protocol's size (:class:`Settings`) and the
deviations' kinds::

    stated = StatedPreference(profiles_dir() / "alex.yaml")
    print(stated.wanted("tray", "slip", ["retry", "giveup"], runs_over=0))
"""

from __future__ import annotations

import dataclasses
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import scene_world
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.policies.eirl import DeviationQ
from hrc.source import load_yaml_file

TREE = "box_assembly"
POLICY = "deviations"
STEPS = ("heater", "tray", "ring")
KINDS = ("slip", "out_of_reach", "taken")
#: Why the robot's action in a test situation was not the stated one (see _why_taught_other).
MISSES = ("asked", "tie", "other_situation", "after_failure", "changed_mind", "taught_other")
TIMED_KIND = "slip"  # Fig. 6a: the deviation after which all of Fig. 5's handling actions are feasible


@dataclass(frozen=True)
class Settings:
    """The protocol's size."""

    executions: int  # learning executions per participant and seed (the paper: 5 per user)
    extra_chance: float  # the chance of a further deviation at each step of each execution
    max_tries: int  # Fig. 6a: executions at most until a handling is liked
    timed_seeds: int | None  # Fig. 6a is timed on the first this many seeds (None: all)
    time_trials: int  # Fig. 6a: trials per step and seed, each with a robot that knows nothing yet


# -- the ground truth: the preference the profile file states ----------------------------------


class StatedPreference:
    """What a teaching profile *file* says the user wants, read here from the YAML (not through
    the participant model, so that the verdict never rests on the code that answered): per step
    (and per deviation where ``by_deviation`` says so) the actions best first, replaced by
    ``change.handling`` once ``change.after_runs`` runs are over; of the actions proposed, the
    first of that list (none proposed: the first proposed)."""

    def __init__(self, file: Path):
        doc = load_yaml_file(file)
        self.handling = {str(k): list(v) for k, v in dict(doc.get("handling") or {}).items()}
        by = dict(doc.get("by_deviation") or {})
        self.by_deviation = {str(s): {str(d): list(a) for d, a in dict(t).items()} for s, t in by.items()}
        change = dict(doc.get("change") or {})
        self.after = change.get("after_runs")
        self.changed = {str(k): list(v) for k, v in dict(change.get("handling") or {}).items()}

    def wanted(self, step: str, deviation: str, options: Sequence[str], runs_over: int) -> str:
        order = self.by_deviation.get(step, {}).get(deviation) or self.handling.get(step, [])
        if self.after is not None and runs_over >= self.after and step in self.changed:
            order = self.changed[step]
        return next((a for a in order if a in options), options[0])


# -- learning and test -----------------------------------------------------------------------------


def _seed(*parts: int) -> int:
    return int(np.random.SeedSequence(list(parts)).generate_state(1)[0])


def _runner(tree: TreeSpec, person: Any, folder: Path | None) -> Runner:
    """A runner of the tree with a fresh participant of ``person``'s file."""
    return Runner(tree, world=scene_world(tree), profile_dir=folder, provide={PARTICIPANT: person.open()})


def _random_plans(rng: np.random.Generator, executions: int, extra: float) -> list[dict[str, str]]:
    """Per execution {step: kind}: each step once for sure (in a random execution), more by chance."""
    plans: list[dict[str, str]] = [{} for _ in range(executions)]
    for s in STEPS:
        plans[int(rng.integers(executions))][s] = KINDS[int(rng.integers(len(KINDS)))]
    for plan in plans:
        for s in STEPS:
            if s not in plan and rng.random() < extra:
                plan[s] = KINDS[int(rng.integers(len(KINDS)))]
    return plans


def _situation(entry: dict[str, Any]) -> tuple:
    """A deviation as met: the known state, the step, the deviation and the actions proposed."""
    options = entry["decisions"][0]["options"] if "decisions" in entry else entry["options"]
    return (tuple(entry["state"]), entry["step"], str(entry["deviation"]), tuple(options))


def _learn_and_test(
    tree: TreeSpec, person: Any, stated: StatedPreference, u: int, seed: int, settings: Settings, folder: Path
) -> tuple[dict[str, Any], dict[str, Any]]:
    rng = np.random.default_rng(np.random.SeedSequence([seed, 21, u]))
    plans = _random_plans(rng, settings.executions, settings.extra_chance)
    runner = _runner(tree, person, folder)
    runs = 0
    learning: list[dict[str, Any]] = []
    teaching_plans: list[dict[str, str]] = []
    for k, plan in enumerate(plans):
        runner.blackboard = {"deviation_plan": plan}
        record = runner.run(1, _seed(seed, 22, u, k)).episodes[0].record
        entries = record.get("deviations", [])
        for e in entries:
            learning.append(_judged(e, stated, runs))
        if any(e["liked"] for e in entries) and plan not in teaching_plans:
            teaching_plans.append(plan)
        runs += 1
    taught = {_situation(e) for e in learning if e["liked"]}
    order = rng.permutation(len(teaching_plans))
    test: list[dict[str, Any]] = []
    for j in order:
        runner.blackboard = {"deviation_plan": teaching_plans[int(j)]}
        record = runner.run(1, _seed(seed, 23, u, int(j))).episodes[0].record
        for e in record.get("deviations", []):
            test.append({**_judged(e, stated, runs), "taught": _situation(e) in taught})
        runs += 1
    _why_taught_other(learning + test, stated)
    policy = run_policies(runner)[POLICY].policy
    assert isinstance(policy, DeviationQ), f"policy '{POLICY}' is a {type(policy).__name__}, not eIRL's"
    normal = {s: "+".join(["base", *STEPS[:i]]) + "|" + s for i, s in enumerate(STEPS)}
    learned = policy.learned()
    summary_learning = {
        "plans": plans,
        "deviations": learning,
        "queries": sum(e["queries"] for e in learning),
        "taught_situations": len(taught),
        "wrong_cards": sum(e["wrong_cards"] for e in learning),
        "dislikes": sum(not e["liked"] for e in learning),
        "taught_after_failed_handling": sum(e["after_failure"] for e in learning),
        "learned_profile": {s: learned.get(pair) for s, pair in normal.items()},
        "vectors": {pair: dict(v) for pair, v in policy.vectors.items()},
    }
    return summary_learning, {"plans": [teaching_plans[int(j)] for j in order], "deviations": test}


def _why_taught_other(entries: list[dict[str, Any]], stated: StatedPreference) -> None:
    """Split the misses where the robot did an action it had been taught (``taught_other``) by
    where that teaching came from, from the last liked handling of the same (state, step) pair:
    ``after_failure`` (liked once the first action had failed: the issue's hidden loss),
    ``changed_mind`` (what the user wanted there then, not now), or ``other_situation`` (what the
    user wanted in another situation of the same pair — another deviation, other actions
    feasible: one vector per pair holds one best action)."""
    last: dict[tuple, dict[str, Any]] = {}
    for e in entries:  # in the order they happened: learning, then test
        pair = (tuple(e["state"]), e["step"])
        if e["miss"] == "taught_other":
            source = last.get(pair)
            if source is None or source["action"] != e["first_action"]:
                e["miss"] = "taught_other"
            elif source["after_failure"]:
                e["miss"] = "after_failure"
            elif (
                stated.wanted(source["step"], source["deviation"], source["options"], e["runs_over"])
                != source["action"]
            ):
                e["miss"] = "changed_mind"
            else:
                e["miss"] = "other_situation"
        if e["liked"]:
            last[pair] = e


def _judged(entry: dict[str, Any], stated: StatedPreference, runs_over: int) -> dict[str, Any]:
    """A report entry with its verdict against the file's stated preference."""
    first = entry["decisions"][0]
    wanted = stated.wanted(entry["step"], str(entry["deviation"]), first["options"], runs_over)
    own = not first["asked"]
    wrong_cards = sum(
        d["asked"]
        and d["action"] != stated.wanted(entry["step"], str(entry["deviation"]), d["options"], runs_over)
        for d in entry["decisions"]
    )
    return {
        "state": list(entry["state"]),
        "step": entry["step"],
        "deviation": str(entry["deviation"]),
        "options": list(first["options"]),
        "first_action": first["action"],
        "robot_chose": own,
        "stated": wanted,
        "match": own and first["action"] == wanted,
        "mistake": own and first["action"] != wanted,
        # why the robot did not do what the file states: it asked (its vector held zeros), its
        # best entry was not proposed now and line 17 broke a tie of zeros, or it had been taught
        # another action (a wrong card, a changed mind, an action chosen after a failure)
        "miss": None
        if own and first["action"] == wanted
        else "asked"
        if not own
        else "tie"
        if len(set(first["values"].values())) == 1
        else "taught_other",
        "wrong_cards": int(wrong_cards),
        "queries": int(entry["asked"]),
        "action": entry["action"],
        "liked": bool(entry["liked"]),
        "after_failure": bool(entry["after_failure"]),
        "failed_actions": list(entry["failed_actions"]),
        "handling_time_s": entry["handling_time_s"],
        "runs_over": runs_over,
    }


# -- Fig. 6a ---------------------------------------------------------------------------------------


def _trials(
    tree: TreeSpec, mode: str, person: Any, s: str, u: int, seed: int, settings: Settings, out: Path
) -> dict[str, Any]:
    """``time_trials`` trials of :func:`_time_to_liked`; their mean time and every trial."""
    trials = [
        _time_to_liked(tree, mode, person, s, u, seed * 100 + k, settings.max_tries, out)
        for k in range(settings.time_trials)
    ]
    return {
        "handling_time_s": round(float(np.mean([t["handling_time_s"] for t in trials])), 6),
        "executions": float(np.mean([t["executions"] for t in trials])),
        "liked": all(t["liked"] for t in trials),
        "options": max(t["options"] for t in trials),
        "trials": trials,
    }


def _up_to(tree: TreeSpec, s: str) -> TreeSpec:
    """The tree whose root sequence ends with the recover node of step ``s``: what follows the
    handling timed does not count in Fig. 6a, and need not run."""
    assert tree.root is not None
    children = tree.root.children
    last = next(i for i, c in enumerate(children) if c.type == "recover" and c.params.get("step") == s)
    return dataclasses.replace(tree, root=dataclasses.replace(tree.root, children=children[: last + 1]))


def _time_to_liked(
    tree: TreeSpec, mode: str, person: Any, s: str, u: int, seed: int, max_tries: int, out: Path
) -> dict[str, Any]:
    """Executions with a slipping grasp at step ``s`` (the earlier steps without deviations, so
    that the known state is the optimal sequence's) until the handling is liked, a robot that
    knew nothing at first; what it learns is kept from one execution to the next."""
    folder = out / f"{person.name}_trial{seed}_{s}_{mode}"  # seed: the trial's own
    shutil.rmtree(folder, ignore_errors=True)
    runner = _runner(_up_to(tree, s), person, folder)
    runner.blackboard = {"deviation_plan": {s: TIMED_KIND}}
    total, tries, liked, questions, actions, options = 0.0, 0, False, 0, [], 0
    for k in range(max_tries):
        record = runner.run(1, _seed(seed, 31, u, STEPS.index(s), k, len(mode))).episodes[0].record
        entries = [e for e in record.get("deviations", []) if e["step"] == s]
        if not entries:
            break
        first = entries[0]  # the deviation at the optimal sequence's known state
        tries += 1
        total += first["handling_time_s"]
        questions += first["asked"]
        actions.append(first["action"])
        options = max(options, len(first["decisions"][0]["options"]))
        if first["liked"]:
            liked = True
            break
    return {
        "handling_time_s": round(total, 6),
        "executions": tries,
        "liked": liked,
        "questions": questions,
        "actions": actions,
        "options": options,
    }
