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

The experiment is this module (its settings, ``run``, ``summary`` and the unit it runs) and three
beside it, whose names it re-exports: :mod:`~hrc.orchestrator.experiments.eirl_phases` (learning,
test and the handling-time trials in the tree, the file's stated preference),
:mod:`~hrc.orchestrator.experiments.eirl_figures` (the figures over seeds, the targets) and
:mod:`~hrc.orchestrator.experiments.eirl_plots`. From Python::

    from hrc.orchestrator.experiments import run_experiment
    figures = run_experiment("eirl", Path("out"), quick=True)
"""

from __future__ import annotations

import dataclasses
import shutil
from pathlib import Path
from typing import Any

from hrc.orchestrator.experiments import headline
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.policyset import PoliciesSection, policy_specs
from hrc.orchestrator.treefile import load_tree

from .eirl_figures import _figures, one_vector_ceiling
from .eirl_phases import (
    KINDS,
    MISSES,
    POLICY,
    STEPS,
    TIMED_KIND,
    TREE,
    Settings,
    StatedPreference,
    _learn_and_test,
    _trials,
)
from .eirl_plots import _plot_profiles, _plot_test, _plot_times

__all__ = [
    "KINDS",
    "MISSES",
    "MODEL",
    "POLICY",
    "PROFILES",
    "SEEDS",
    "SETTINGS",
    "STEPS",
    "TIMED_KIND",
    "TREE",
    "Settings",
    "StatedPreference",
    "one_vector_ceiling",
    "run",
    "summary",
]


MODEL = "eirl"  # the participant model of its profiles
PROFILES = ("alex", "blair", "casey", "devon", "emery")  # the shipped ones it runs on by default
SEEDS = {"quick": 2, "full": 5}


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


#: The worked example of the measure beside this module, run with its own by ``doctest.testmod``.
__test__ = {f.__name__: f for f in (one_vector_ceiling,)}
