"""The eIRL paper's evaluation (papers/002, Sect. 5 and Fig. 6) on ``trees/box_assembly.yaml``.

``hrc experiment eirl --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs, headless in
the kinematic MuJoCo world, every teaching profile given (default: alex, blair, casey, devon,
emery; ``orchestrator/hri/eirl_teacher.py``) on each seed (full: 5, quick: 2). Per participant
and seed:

1. **Learning** (Fig. 6b): ``executions`` runs of the assembly (full: 5, the paper's number;
   quick: 3) with deviations introduced at random: every robot step (heater, tray, ring) gets one
   deviation in one of the executions, of a random kind (out of reach, taken away, slipping
   grasp), and each further step of each execution one with probability ``extra_chance``
   (0.3). The teacher chooses when asked and likes or dislikes every handling, with their
   profile's mistake rate, dislike rate and change of mind. What the robot learned is kept in
   ``DIR/profiles/<name>/seed<S>/deviations.npz`` (the profile store: atomic, versioned, no
   pickle) from one run to the next.

2. **Test**: every learning execution in which something was taught is run again (same
   deviations, shuffled order), the robot still learning and the teacher still judging. Each
   deviation met there at a *taught situation* — the same known state, step, deviation and
   proposed actions as a liked handling of the learning phase — counts: the questions asked
   there (``test_queries_per_situation``: their mean over those situations), and whether the
   action the robot took on its own is what the profile *file* states the user wants among the
   actions proposed (``match_rate``; a situation where the robot asked counts as no match). The
   stated preference is read from the file by this module, not by the participant model, and is
   the one in force at that test run (after ``change.after_runs`` runs, the changed one).
   Situations met in the test that were never taught are counted apart (``untaught_in_test``).

3. **Handling time** (Fig. 6a): for each step, a slipping grasp there (the deviation after which
   every handling action of Fig. 5 is feasible: 4, 3 and 2 actions at steps 2, 3 and 4), met by
   a robot that has not learned anything yet, in successive executions until a handling is
   liked (at most ``max_tries``). The simulated seconds spent on it (questions, handling actions,
   failed ones, the like / dislike), summed over those executions: with eIRL (the user is asked)
   and with the baseline of Fig. 6a (``kind: eirl_explore``: no questions, it tries the proposed
   actions it has not tried, at random, and stops at the first one the user likes).

``figures.json``: ``per_participant`` (mean and sd over seeds of each figure, and every seed's
value), ``pooled`` beside it, ``targets`` (issue 11's, judged per participant), ``seeds``,
``participants`` (the files and their SHA-256) and ``hyperparameters``. Plots: ``fig6b_profiles.png``
(Fig. 6b), ``fig6a_handling_time.png`` (Fig. 6a), ``test.png``.
"""

from __future__ import annotations

import dataclasses
import shutil
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import (
    Setup,
    clipped,
    figure,
    headline,
    save_figure,
    scene_world,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import PoliciesSection, policy_specs, run_policies
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.treefile import load_tree
from hrc.policies.eirl import DeviationQ, ExploreHandling
from hrc.source import load_yaml_file

TREE = "box_assembly"
POLICY = "deviations"
MODEL = "eirl"  # the participant model of its profiles
PROFILES = ("alex", "blair", "casey", "devon", "emery")  # the shipped ones it runs on by default
SEEDS = {"quick": 2, "full": 5}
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


SETTINGS = {
    "quick": Settings(
        executions=3, extra_chance=0.3, max_tries=12, timed_seeds=None, time_trials=1
    ),  # CI: < 40 s
    "full": Settings(executions=5, extra_chance=0.3, max_tries=12, timed_seeds=None, time_trials=4),
}


def run(ctx: ExperimentRun) -> dict[str, Any]:
    """Run the protocol (a unit per participant and seed) into ``ctx.out``; returns the figures."""
    setup, out = ctx.setup, ctx.out
    settings = SETTINGS[setup.mode]
    if not ctx.resume:  # a new experiment starts from untaught users
        for folder in (out / "profiles", out / "handling"):
            shutil.rmtree(folder, ignore_errors=True)
    people, seeds = list(setup.participants), list(setup.seeds)
    sessions = [(person, u, i, seed) for u, person in enumerate(people) for i, seed in enumerate(seeds)]
    units = [
        Unit(f"{p.name}-seed{s}", _session, (p, u, i, s, settings, out), p.name, s) for p, u, i, s in sessions
    ]
    per_seed: dict[str, list[dict[str, Any]]] = {}
    for (person, *_), session in zip(sessions, ctx.run_units(units), strict=True):
        per_seed.setdefault(person.name, []).append(session)
    figures = _figures(setup, settings, per_seed)
    _plot_profiles(out / "fig6b_profiles.png", per_seed)
    _plot_times(out / "fig6a_handling_time.png", figures["per_participant"])
    _plot_test(out / "test.png", figures["per_participant"])
    return figures


def _session(person: Any, u: int, i: int, seed: int, settings: Settings, out: Path) -> dict[str, Any]:
    """One participant (the ``u``-th) on one seed (the ``i``-th): learning and test, then the
    handling-time trials; a job of its own (its seeds and folders are its own)."""
    tree = load_tree(TREE)
    explore_tree = PoliciesSection.replaced(
        tree, {POLICY: dataclasses.replace(policy_specs(tree)[POLICY], kind="eirl_explore")}
    )
    folder = out / "profiles" / person.name / f"seed{seed}"
    learning, test = _learn_and_test(tree, person, StatedPreference(person.file), u, seed, settings, folder)
    timed = settings.timed_seeds is None or i < settings.timed_seeds
    timing = (
        None
        if not timed
        else {
            s: {
                mode: _trials(t, mode, person, s, u, seed, settings, out / "handling")
                for mode, t in (("assisted", tree), ("exploration", explore_tree))
            }
            for s in STEPS
        }
    )
    return {"seed": seed, "learning": learning, "test": test, "timing": timing}


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures: per participant, then the targets (and any ``headline`` keys)."""
    lines = []
    for name, p in figures.get("per_participant", {}).items():
        by = p["handling_by_step"]
        steps = ", ".join(
            f"{s} ({by[s]['actions']:.0f}) "
            f"{by[s]['assisted_s']['mean']:.1f}/{by[s]['exploration_s']['mean']:.1f} s"
            for s in STEPS
        )
        lines.append(
            f"  {name}: queries/situation {p['test_queries_per_situation']['mean']:.2f}, "
            f"match {p['match_rate']['mean']:.2f} ± {p['match_rate']['sd'] or 0.0:.2f} "
            f"(learned best action {p['learned_match_rate']['mean']:.2f}, one-vector ceiling "
            f"{p['match_ceiling_one_vector']['mean']:.2f}); "
            f"assisted/exploring: {steps}"
        )
    targets = figures.get("targets", {})
    verdicts = ("queries_at_most_one", "match_at_least_0.9", "learned_match_at_least_0.9", "assisted_faster")
    lines += headline(targets, verdicts)
    return lines + headline(figures, figures.get("headline", ()))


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


# -- learning and test -------------------------------------------------------------------------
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


# -- Fig. 6a -----------------------------------------------------------------------------------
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


# -- figures -----------------------------------------------------------------------------------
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


# -- plots -------------------------------------------------------------------------------------
def _plot_profiles(path: Path, per_seed: dict[str, list[dict[str, Any]]]) -> None:
    names = list(per_seed)
    fig, ax = figure(2.2 * len(names) + 1.5, 3.0)
    ax.axis("off")
    cells = [[str(per_seed[n][0]["learning"]["learned_profile"].get(s) or "-") for n in names] for s in STEPS]
    table = ax.table(
        cellText=cells,
        rowLabels=[f"step {i + 2}: {s}" for i, s in enumerate(STEPS)],
        colLabels=names,
        loc="center",
        cellLoc="center",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1, 2.5)
    ax.set_title(
        f"Fig. 6b: learned handling at the optimal sequence's states, seed {per_seed[names[0]][0]['seed']}"
    )
    save_figure(
        fig, path, "One seed's learned profile per participant (the first seed); '-': no handling learned"
    )


def _plot_times(path: Path, per_participant: dict[str, Any]) -> None:
    fig, ax = figure(6.5, 3.8)
    x = np.arange(len(STEPS))
    names = list(per_participant)

    def pooled(mode: str, s: str) -> tuple[float, float]:
        means = [per_participant[n]["handling_by_step"][s][mode]["mean"] for n in names]
        return float(np.mean(means)), float(np.std(means))

    for dx, mode, label in (
        (-0.2, "assisted_s", "with the user's help (eIRL)"),
        (0.2, "exploration_s", "exploring (no cards)"),
    ):
        stats = [pooled(mode, s) for s in STEPS]
        means = [m for m, _ in stats]
        bars = clipped(means, [sd for _, sd in stats], 0.0, np.inf)
        ax.bar(x + dx, means, 0.4, yerr=bars, capsize=3, label=label)
    actions = [per_participant[names[0]]["handling_by_step"][s]["actions"] for s in STEPS]
    ax.set_xticks(x, [f"step {i + 2}: {s}\n({actions[i]:.0f} actions)" for i, s in enumerate(STEPS)])
    ax.set(
        ylabel="time until a liked handling (simulated s)", title="Fig. 6a: time to handle a slipped grasp"
    )
    ax.legend(fontsize=8)
    save_figure(
        fig, path, f"n = {len(names)} participants (each the mean over its seeds and trials); "
        "error bars: ± 1 sd across participants, clipped at 0",
    )  # fmt: skip


def _plot_test(path: Path, per_participant: dict[str, Any]) -> None:
    fig, axes = figure(8, 3.4, ncols=2)
    names = list(per_participant)
    x = np.arange(len(names))
    for ax, key, label, line in (
        (axes[0], "test_queries_per_situation", "test questions per taught situation", 1.0),
        (axes[1], "match_rate", "match with the file's preference", 0.9),
    ):
        means = [per_participant[n][key]["mean"] for n in names]
        high = 1.0 if key == "match_rate" else np.inf
        ax.bar(
            x,
            means,
            yerr=clipped(means, [per_participant[n][key]["sd"] for n in names], 0.0, high),
            capsize=3,
        )
        ax.axhline(line, color="k", lw=0.8, ls="--", label=f"target {line:g}")
        ax.set_xticks(x, names)
        ax.set(
            title=label, ylabel="questions per situation" if high == np.inf else "share of test situations"
        )
        ax.legend(fontsize=8)
    seeds = len(per_participant[names[0]]["match_rate"]["seeds"])
    save_figure(
        fig, path, f"n = {seeds} seeds per participant; error bars: ± 1 sd over seeds, clipped to the range"
    )
