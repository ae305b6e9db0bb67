"""The ERAO paper's protocol (papers/000), measured the way the paper measures it: pre-training
(Fig. 5), personalisation online over 30 minutes of assembly with the Q-tables kept at about 15
and 30 minutes (Fig. 6), the negative emotions over the assembly ("improve human satisfaction,
measured by increased neutral and happy responses", Sec. V-A), and a fair test beside.

``hrc experiment erao --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs, headless
and in the kinematic MuJoCo world, on every participant profile and every seed:

1. **Pre-training on random emotions** (Fig. 5), once per seed: the four low layers, with the
   options, the designer's ``prior`` and the alpha / gamma of ``trees/birdhouse_handover.yaml``,
   then the high layer over them, by :func:`hrc.policies.erao.pretrain` on the pre-training
   schedule of Eq. 3 (:data:`PRETRAIN_SCHEDULE`), :data:`SETTINGS` ``pretrain_episodes`` episodes
   per phase. The reading of "randomly generated emotions" is :data:`PRETRAIN_READING` (random
   emotions are the *states*; Eq. 1 rewards the action against the prior); the other reading
   (the reaction is random too, whatever the robot did) is run beside it on the same seed and
   reported, not used. ``fig5_pretraining.png``; the states are saved under
   ``profiles/pretrained/seed_<S>/``.
2. **Online, as the paper measures** ("the Q-tables ... are updated in real time"; "trained
   Q-tables were recorded after approximately 15 and 30 minutes"): per participant and seed, the
   tree runs birdhouse after birdhouse from the pre-trained tables, learning throughout, until the
   *simulated* clock passes the last of ``snapshot_minutes`` (full: 15 and 30). Each handover is
   timed (the simulated clock at the person's reaction), and the share of handovers after which
   the person *truly* felt a negative emotion (anger, disgust, fear, sadness) is taken over each
   window (0-15 and 15-30 min). The non-adaptive default (every policy ``kind: fixed``: default
   speed, middle drop-off, no delay, the correct part) runs the same 30 minutes on the same person
   and seed. The high layer's Q-table at the end of the birdhouse during which the clock passes
   each mark is Fig. 6 (``fig6_q_<profile>_<M>min.png``, the first seed's).
3. **A fair test** (beside the online figure): learning frozen and choices greedy; every emotion
   is re-injected as the person's current state (:meth:`EraoParticipant.assume`)
   ``test_handovers_per_emotion`` times, each situation one handover that starts — for ERAO and
   for the default alike — from the same settings, the tree's own (the default's). The emotions
   the person never truly showed during that seed's online phase are reported apart from those
   they did.
4. **What each profile can reach** (:func:`reachable`): every setting the action set can put in
   force (speed x drop-off x delay, 27), one birdhouse of ``reach_handovers`` handovers each with
   the robot changing nothing, and the chance of a negative emotion in each from the profile's own
   equations (P1-P8, its noise). The targets apply only to a profile for which some setting has no
   negative emotion (noise aside).
5. **Judged against the profile file**, which no learner reads: the person's true emotion and the
   tolerances their profile states (``test_within_stated_tolerances_rate``).

The targets (issue 23), per participant: the default *suits* when its 15-30 min rate is below
:data:`DEFAULT_SUITS_BELOW`. Where it does not, ERAO's 15-30 min rate is below both its own
0-15 min rate and the default's 15-30 min rate, each by more than the larger sd; where it suits,
ERAO's 15-30 min rate is not above the default's by more than the larger sd.

``figures.json``: ``per_participant`` (per profile: ``online_negative_rate_{erao,default}_{0_15,
15_30}`` as ``{mean, sd, seeds}``, ``default_suits``, ``target``, ``target_met``, the test phase's
figures with the shown and the unshown emotions apart, ``reachable_settings``), ``seeds``,
``participants`` (the files and their SHA-256), ``hyperparameters`` (every learner parameter as
the tree declares it, Eq. 1's outcome mapping, the pre-training reading, schedule and episodes,
the phase lengths, each profile's recogniser and carry-over, the default's options), the
pre-training curves and where they settle for both readings, and every session's details.

The experiment is this module (its settings, ``run``, ``summary`` and the units it runs) and four
beside it, whose names it re-exports: :mod:`~hrc.orchestrator.experiments.erao_phases` (the
phases in the tree and the tree's constants), :mod:`~hrc.orchestrator.experiments.erao_people`
(the participant as the experiment watches it, the profile's equations),
:mod:`~hrc.orchestrator.experiments.erao_figures` (the figures over seeds and the target) and
:mod:`~hrc.orchestrator.experiments.erao_plots`. From Python::

    from hrc.orchestrator.experiments import run_experiment
    figures = run_experiment("erao", Path("out"), quick=True)
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import headline
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.policyset import policy_specs
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.treefile import load_tree
from hrc.policies.erao import PRETRAIN_REWARDS
from hrc.policies.store import save_state

from .erao_figures import (
    DEFAULT_SUITS_BELOW,
    PAPER_BAND,
    _hyperparameters,
    _settling,
    _summarise,
    online_target,
    seed_stats,
)
from .erao_people import Observed, Reinjected, _script, negative_chances, within_stated
from .erao_phases import (
    DEFAULT_OPTIONS,
    HIGH,
    LEAVE_AS_IT_IS,
    PRETRAIN_READING,
    PRETRAIN_SCHEDULE,
    SETTING_TYPES,
    TREE,
    _copy_states,
    _online,
    _pretrain,
    _reward_table,
    _test,
    _tree_options,
    fixed,
    frozen_tree,
    reachable,
    window_rates,
    windows,
)
from .erao_plots import _plot_online, _plot_pretrain, _plot_q, _plot_test

__all__ = [
    "DEFAULT_OPTIONS",
    "DEFAULT_SUITS_BELOW",
    "HIGH",
    "LEAVE_AS_IT_IS",
    "MODEL",
    "PAPER_BAND",
    "PRETRAIN_READING",
    "PRETRAIN_SCHEDULE",
    "PROFILES",
    "SEEDS",
    "SETTINGS",
    "SETTING_TYPES",
    "TREE",
    "Observed",
    "Reinjected",
    "fixed",
    "frozen_tree",
    "negative_chances",
    "online_target",
    "reachable",
    "run",
    "seed_stats",
    "summary",
    "window_rates",
    "windows",
    "within_stated",
]


MODEL = "erao"  # the participant model of its profiles
PROFILES = ("cautious", "impatient", "indifferent")  # the shipped ones it runs on by default
SEEDS = {"quick": 2, "full": 5}
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {
        "pretrain_episodes": 2000,
        "snapshot_minutes": (2.0, 4.0),
        "test_handovers_per_emotion": 1,
        "reach_handovers": 2,
    },
    "full": {
        "pretrain_episodes": 2000,
        "snapshot_minutes": (15.0, 30.0),
        "test_handovers_per_emotion": 4,
        "reach_handovers": 8,
    },
}


def run(ctx: ExperimentRun) -> dict[str, Any]:
    """Run the protocol into ``ctx.out``: pre-training per seed and what each person can reach
    (a unit each), then a unit per participant and seed; returns the figures."""
    setup, out = ctx.setup, ctx.out
    settings = SETTINGS[setup.mode]
    minutes = tuple(float(m) for m in settings["snapshot_minutes"])
    seeds = list(setup.seeds)
    tree = load_tree(TREE)
    options = _tree_options(tree)
    types = options[HIGH]
    specs = policy_specs(tree)
    outcome = _reward_table(tree)

    # 1. Pre-training (Fig. 5) per seed, and what each person can reach: a job each.
    first = [Unit(f"pretrain-seed{s}", _pretrain_seed, (out, s, settings), None, s) for s in seeds]
    first += [Unit(f"reachable-{p.name}", _reachable_job, (p, settings), p.name) for p in setup.participants]
    done = ctx.run_units(first, 0.0, 0.25)
    readings: dict[int, dict[str, Any]] = dict(zip(seeds, done[: len(seeds)], strict=True))
    reach = {p.name: r["settings"] for p, r in zip(setup.participants, done[len(seeds) :], strict=True)}
    _plot_pretrain(out / "fig5_pretraining.png", readings[seeds[0]])

    # 2-3. Per participant and seed (a job each): ERAO and the default online, then the fair test.
    sessions: dict[str, list[dict[str, Any]]] = {}
    pairs = [(person, s) for person in setup.participants for s in seeds]
    units = [Unit(f"{p.name}-seed{s}", _session, (p, s, settings, out), p.name, s) for p, s in pairs]
    for (person, _), session in zip(pairs, ctx.run_units(units, 0.25, 1.0), strict=True):
        sessions.setdefault(person.name, []).append(session)
    per_participant: dict[str, Any] = {}
    for person in setup.participants:
        runs = sessions[person.name]
        per_participant[person.name] = _summarise(runs, minutes, reach[person.name])
        for i, m in enumerate(minutes):  # Fig. 6: the first seed's, as the paper shows one person's
            q = np.array(runs[0]["online"]["erao"]["q_high"][i])
            _plot_q(
                out / f"fig6_q_{person.name}_{m:g}min.png",
                q,
                types,
                f"Fig. 6: {person.name}, high layer after {m:g} min",
            )
    _plot_online(out / "online_negative_rate.png", per_participant, minutes, len(seeds))
    _plot_test(out / "test_negative_rate.png", per_participant, len(seeds))

    pretraining = {
        reading: _settling([r[reading] for r in readings.values()]) for reading in PRETRAIN_REWARDS
    }
    chosen = pretraining[PRETRAIN_READING]
    figures = {
        "hyperparameters": _hyperparameters(tree, specs, outcome, settings, setup),
        "per_participant": per_participant,
        "targets_met": all(p["target_met"] is not False for p in per_participant.values()),
        "pretrain_reading": PRETRAIN_READING,
        "pretrain_final_avg_reward": chosen["low"]["final"]["mean"],
        "pretrain_final_avg_reward_sd": chosen["low"]["final"]["sd"],
        "pretrain_final_avg_reward_high": chosen["high"]["final"]["mean"],
        "pretrain_final_avg_reward_high_sd": chosen["high"]["final"]["sd"],
        "pretrain_settled_at": {layer: chosen[layer]["settled_at"] for layer in ("low", "high")},
        "pretrain_readings": pretraining,
        "paper_pretrain_band": list(PAPER_BAND),
        "curves": readings[seeds[0]][PRETRAIN_READING],
        "sessions": sessions,
        "figures": [
            "fig5_pretraining.png",
            "online_negative_rate.png",
            "test_negative_rate.png",
            *(f"fig6_q_{p.name}_{m:g}min.png" for p in setup.participants for m in minutes),
        ],
    }
    return figures


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures: pre-training's settle values and, per participant, the online
    negative-emotion rates and the target's verdict."""
    lines = headline(figures, ("pretrain_final_avg_reward", "pretrain_final_avg_reward_high"))
    for name, p in figures.get("per_participant", {}).items():
        erao0, erao1, default = (
            _rate_text(p[f"online_negative_rate_{k}"]) for k in ("erao_0_15", "erao_15_30", "default_15_30")
        )
        verdict = {True: "met", False: "not met", None: "does not apply"}[p["target_met"]]
        lines.append(
            f"  {name}: negative rate online, ERAO {erao0} then {erao1}, default {default} "
            f"(default suits: {p['default_suits']}; target {verdict})"
        )
    return lines


def _rate_text(cell: Mapping[str, Any]) -> str:
    if cell["mean"] is None:
        return "none"
    return f"{cell['mean']:.3f} ± {cell['sd']:.3f}"


# -- the units -------------------------------------------------------------------------------------


def _pretrain_seed(out: Path, seed: int, settings: Mapping[str, Any]) -> dict[str, Any]:
    """Pre-train the shipped tree's layers for ``seed`` on each reading of the text; the chosen
    one's layers are saved into ``out/profiles/pretrained/seed_<S>``."""
    tree = load_tree(TREE)
    specs, options = policy_specs(tree), _tree_options(tree)
    curves = {}
    for reading in PRETRAIN_REWARDS:
        lows, high, curves[reading] = _pretrain(specs, options, seed, settings, reading)
        if reading == PRETRAIN_READING:
            folder = out / "profiles" / "pretrained" / f"seed_{seed}"
            for name, trained in {HIGH: high, **lows}.items():
                with STOP.deferred():  # a signal waits until the layer is saved
                    save_state(folder / f"{name}.npz", trained)
    return curves


def _session(person: Any, seed: int, settings: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """One participant on one seed: ERAO online from that seed's pre-trained tables and the
    default online, the same person and seed; then the fair test for the frozen ERAO and the
    default, on the same situations from the same settings."""
    tree = load_tree(TREE)
    minutes = tuple(float(m) for m in settings["snapshot_minutes"])
    folder = out / "profiles" / person.name / f"seed_{seed}"
    learned = _copy_states(out / "profiles" / "pretrained" / f"seed_{seed}", folder / "learn")
    erao = _online(tree, person.open, seed, learned, folder / "learn.jsonl", minutes)
    default = _online(
        fixed(tree, DEFAULT_OPTIONS), person.open, seed, None, folder / "default.jsonl", minutes
    )
    script = _script(seed, int(settings["test_handovers_per_emotion"]))
    tested = _copy_states(learned, folder / "test")
    frozen = frozen_tree(tree)
    test = {
        "erao": _test(frozen, person.open, seed, script, tested, folder / "test_erao.jsonl"),
        "default": _test(
            fixed(tree, DEFAULT_OPTIONS), person.open, seed, script, None, folder / "test_default.jsonl"
        ),
    }
    return {"seed": seed, "online": {"erao": erao, "default": default}, "test": test}


def _reachable_job(person: Any, settings: Mapping[str, Any]) -> dict[str, Any]:
    return {"settings": reachable(person.open, int(settings["reach_handovers"]))}


#: The worked examples of the measures beside this module, run with its own by ``doctest.testmod``.
__test__ = {f.__name__: f for f in (seed_stats, online_target, windows, window_rates)}
