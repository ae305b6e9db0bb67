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
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from itertools import pairwise, product
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from hrc.errors import UsageError
from hrc.files import write_bytes
from hrc.orchestrator.carry import CarrySection
from hrc.orchestrator.experiments import (
    Setup,
    clipped,
    drive,
    figure,
    headline,
    save_figure,
    scene_world,
    sd,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.erao_participant import DISCOMFORTS, EraoParticipant, EraoProfile
from hrc.orchestrator.hri.participant import PARTICIPANT, Participant
from hrc.orchestrator.hri.policyset import PoliciesSection, PolicySpec, policy_specs, run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.treefile import load_tree
from hrc.orchestrator.world import World
from hrc.policies.erao import (
    EMOTIONS,
    NEGATIVE,
    PAPER_ACTIONS,
    PRETRAIN_REWARDS,
    EraoLayer,
    pretrain,
    settled_at,
)
from hrc.policies.store import save_state

TREE = "birdhouse_handover"
HIGH = "adjustment"  # the tree's high-layer policy
MODEL = "erao"  # the participant model of its profiles
PROFILES = ("cautious", "impatient", "indifferent")  # the shipped ones it runs on by default
SEEDS = {"quick": 2, "full": 5}
#: The non-adaptive default: what the robot does without ERAO.
DEFAULT_OPTIONS = {
    "adjustment": "movement_speed",
    "movement_speed": "default",
    "drop_off_distance": "middle",
    "reaction_time": "no_delay",
    "success_rate": "correct",
}
#: Leave every setting as it is: (success_rate, correct) fetches the part asked for and changes
#: nothing else (what :func:`reachable` holds each setting with).
LEAVE_AS_IT_IS = {**DEFAULT_OPTIONS, "adjustment": "success_rate"}
#: Eq. 3's schedule in pre-training: from 1 (no knowledge yet) by x0.99 per visit of a state down
#: to 0.05; 2000 episodes visit each state about 290 times per layer, 0.99^290 = 0.05.
PRETRAIN_SCHEDULE = {"epsilon_start": 1.0, "epsilon_decay": 0.99, "epsilon_min": 0.05}
#: The reading of pre-training's "randomly generated emotions", chosen from the text before the
#: run: the paper pre-trains "to establish a baseline for action-reward associations" (Sec. V-B),
#: so the reward depends on the action; random emotions are the states (hrc.policies.erao).
PRETRAIN_READING = "prior"
PAPER_BAND = (0.3, 0.4)  # Fig. 5: "gradually stabilize between 0.3 and 0.4"
DEFAULT_SUITS_BELOW = 0.2  # issue 23: the default suits a person when its 15-30 min rate is below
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
#: The three settings the action set puts in force, and the low layer that sets each.
SETTING_TYPES = ("movement_speed", "drop_off_distance", "reaction_time")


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


# -- the phases ------------------------------------------------------------------------------------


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


def _pretrain(
    specs: Mapping[str, PolicySpec],
    options: Mapping[str, list[str]],
    seed: int,
    settings: Mapping[str, Any],
    reading: str,
) -> tuple[dict[str, EraoLayer], EraoLayer, dict[str, list[float]]]:
    """Pre-train the tree's layers (its own parameters, the pre-training schedule) on ``reading``."""
    types = options[HIGH]

    def layer(name: str, i: int) -> EraoLayer:
        rng = np.random.default_rng(np.random.SeedSequence([seed, 5, i]))
        return EraoLayer(rng, **{**specs[name].params, **PRETRAIN_SCHEDULE})

    lows = {t: layer(t, i) for i, t in enumerate(types)}
    high = layer(HIGH, 99)
    curves = pretrain(
        lows,
        high,
        int(settings["pretrain_episodes"]),
        np.random.default_rng(np.random.SeedSequence([seed, 6])),
        options={t: options[t] for t in types},
        reward_from=reading,
    )
    return lows, high, curves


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


def frozen_tree(tree: TreeSpec) -> TreeSpec:
    """The tree with every policy frozen (the test phase: greedy, no update)."""
    return PoliciesSection.replaced(
        tree,
        {
            n: PolicySpec(n, sp.kind, sp.loc, sp.kind_loc, {**sp.params, "frozen": True})
            for n, sp in policy_specs(tree).items()
        },
    )


def fixed(tree: TreeSpec, chosen: Mapping[str, str]) -> TreeSpec:
    """The tree with every policy ``kind: fixed`` on the option ``chosen`` names for it."""
    return PoliciesSection.replaced(
        tree,
        {
            n: PolicySpec(n, "fixed", sp.loc, sp.kind_loc, {"option": chosen[n]})
            for n, sp in policy_specs(tree).items()
        },
    )


def _online(
    tree: TreeSpec,
    person: Callable[[], Participant],
    seed: int,
    folder: Path | None,
    log_path: Path,
    minutes: Sequence[float],
) -> dict[str, Any]:
    """Birdhouses until the simulated clock passes the last of ``minutes``, learning throughout
    (when the tree learns); every handover timed on the run's clock. Negative-emotion rates per
    window ``[0, m1)``, ``[m1, m2)``; for a learning tree, the high layer's Q-table at the end of the
    birdhouse during which the clock passes each mark (Fig. 6)."""
    world = scene_world(tree)
    observed = Observed(person(), world)
    clock = 0.0
    snapshots: list[tuple[float, list[list[float]]]] = []
    episodes: list[EpisodeResult] = []
    learns = folder is not None
    with log_path.open("w", encoding="utf-8") as log:
        runner = _runner(tree, observed, folder, log, world=world)

        def after(result: EpisodeResult) -> bool:
            nonlocal clock
            observed.timed(clock)
            clock += result.sim_time_s
            episodes.append(result)
            while len(snapshots) < len(minutes) and clock >= 60.0 * minutes[len(snapshots)]:
                q = _layer(runner, HIGH).q.tolist() if learns else []
                snapshots.append((clock, q))
            return len(snapshots) < len(minutes)

        drive(runner, seed, after)
    records = observed.records
    felt = [r["felt"] for r in records]
    last = episodes[-1].blackboard
    out: dict[str, Any] = {
        "birdhouses": len(episodes),
        "handovers": len(records),
        "sim_minutes": round(clock / 60.0, 3),
        "snapshot_at_minutes": [round(at / 60.0, 3) for at, _ in snapshots],
        "negative_rate_per_window": window_rates(records, minutes),
        "handovers_per_window": [len(w) for w in windows(records, minutes)],
        "felt_counts": dict(Counter(felt)),
        "recognised_correctly": (sum(r["felt"] == r["seen"] for r in records) / len(records))
        if records
        else None,
        "settings": {k: last[k] for k in ("speed", "halt", "drop_off", "delay")},
        # per handover: minute, true emotion, the settings it ran with (what drifts, and when)
        "handover_log": [
            [round(r["at_s"] / 60.0, 3), r["felt"], r["speed"], r["drop_off"], r["delay"]] for r in records
        ],
    }
    if learns:
        out["q_high"] = [q for _, q in snapshots]
    return out


def windows(records: Sequence[Mapping[str, Any]], minutes: Sequence[float]) -> list[list[Mapping[str, Any]]]:
    """The handovers whose reaction came in each window ``[0, m1)``, ``[m1, m2)``, ...

    >>> [len(w) for w in windows([{"at_s": 10.0}, {"at_s": 70.0}, {"at_s": 130.0}], (1.0, 2.0))]
    [1, 1]
    """
    edges = [0.0, *(60.0 * m for m in minutes)]
    return [[r for r in records if lo <= r["at_s"] < hi] for lo, hi in pairwise(edges)]


def window_rates(records: Sequence[Mapping[str, Any]], minutes: Sequence[float]) -> list[float | None]:
    """The share of each window's handovers after which the person truly felt a negative emotion.

    >>> window_rates([{"at_s": 1.0, "felt": "fear"}, {"at_s": 2.0, "felt": "neutral"}], (1.0, 2.0))
    [0.5, None]
    """
    return [
        (sum(r["felt"] in NEGATIVE for r in w) / len(w)) if w else None for w in windows(records, minutes)
    ]


def _test(
    tree: TreeSpec,
    person: Callable[[], Participant],
    seed: int,
    script: list[str],
    folder: Path | None,
    log_path: Path,
) -> dict[str, Any]:
    """The test phase: each state of ``script`` re-injected before a handover; no learning. Every
    situation starts from the tree's own settings (the default's), for ERAO and the default alike.
    Its seeds are the learning phase's + 1000, the same for ERAO and the default."""
    inner = person()
    if not isinstance(inner, EraoParticipant):
        raise UsageError(f"the erao experiment needs erao participants, got {type(inner).__name__}")
    reinjected = Reinjected(inner, script)
    # one test situation per episode: the emotion is carried (the next injected state), the
    # robot's settings are not: each situation starts from the tree's own
    situations = CarrySection.replaced(tree, ["emotion"])
    with log_path.open("w", encoding="utf-8") as log:
        runner = _runner(situations, reinjected, folder, log, {"emotion": script[0]})
        drive(runner, seed + 1000, lambda result: not reinjected.finished)
    records = reinjected.records
    negative = sum(r["felt"] in NEGATIVE for r in records)
    within = sum(r["within_stated"] for r in records)
    return {
        "handovers": len(records),
        "negative": negative,
        "negative_rate": negative / len(records),
        "within_stated": within,
        "within_stated_rate": within / len(records),
        "halts": sum(r["halt_s"] > 0 for r in records),
        "wrong_parts": sum(not r["right_part"] for r in records),
        "negative_by_state": {
            e: sum(r["felt"] in NEGATIVE for r in records if r["state"] == e) for e in EMOTIONS
        },
        "handovers_by_state": {e: sum(r["state"] == e for r in records) for e in EMOTIONS},
        "felt_counts": dict(Counter(r["felt"] for r in records)),
    }


class Observed(Participant):
    """A participant whose every reaction is recorded with the world's clock: the emotion truly
    felt and the one recognised, and the settings the handover ran with. ``most`` handovers per
    episode at most (then they ask for nothing more: the episode ends)."""

    def __init__(self, person: Participant, world: World, most: int | None = None):
        self.person, self.world, self.most = person, world, most
        self.name = person.name
        self.records: list[dict[str, Any]] = []
        self.asked = 0
        self._untimed = 0  # records of the episode in progress (their at_s comes at its end)

    def timed(self, clock: float) -> None:
        """The episode that just ended began at ``clock`` (s): its handovers get their run time."""
        for r in self.records[self._untimed :]:
            r["at_s"] = clock + r["t"]
        self._untimed = len(self.records)

    def reset(self, seed: int) -> None:
        self.person.reset(seed)
        self.asked = 0

    def body(self) -> Mapping[str, float]:
        return self.person.body()

    def request(self, parts: Sequence[str]) -> str | None:
        if self.most is not None and self.asked >= self.most:
            return None
        self.asked += 1
        return self.person.request(parts)

    def react(self, experience: Mapping[str, Any]) -> str:
        seen = self.person.react(experience)
        self.records.append(
            {
                "t": float(self.world.time_s),
                "felt": self.person.felt() or seen,
                "seen": seen,
                "speed": "stop" if float(experience.get("halt_s") or 0.0) > 0 else experience.get("speed"),
                "drop_off": experience.get("drop_off_distance"),
                "delay": experience.get("delay_s"),
                "experience": dict(experience),
            }
        )
        return seen

    def felt(self) -> str | None:
        return self.person.felt()

    def describe(self) -> dict[str, Any]:
        return self.person.describe()


class Reinjected(Participant):
    """The test phase's person: before each handover they are put in the next state of
    ``script`` (:meth:`EraoParticipant.assume`), and the robot is shown that state; their true
    reaction to the handover is recorded with what the robot did, judged against the tolerances
    their profile states. They ask for one part per episode (one test situation), and for
    nothing once the script is done."""

    def __init__(self, person: EraoParticipant, script: list[str]):
        self.person, self.script = person, script
        self.name = person.name
        self.index = 0
        self.asked = False  # asked for this episode's part
        self.records: list[dict[str, Any]] = []
        person.assume(script[0])

    @property
    def finished(self) -> bool:
        return self.index >= len(self.script)

    def reset(self, seed: int) -> None:
        self.person.reset(seed)
        self.asked = False

    def body(self) -> Mapping[str, float]:
        return self.person.body()

    def request(self, parts: Sequence[str]) -> str | None:
        if self.finished or self.asked:
            return None
        self.asked = True
        return self.person.request(parts)

    def react(self, experience: Mapping[str, Any]) -> str:
        self.person.react(experience)
        felt = self.person.felt() or "neutral"
        self.records.append(
            {
                "state": self.script[self.index],
                "felt": felt,
                "within_stated": within_stated(self.person, experience),
                "halt_s": float(experience.get("halt_s") or 0.0),
                "right_part": bool(experience.get("right_part", True)),
            }
        )
        self.index += 1
        if self.finished:
            return felt
        self.person.assume(self.script[self.index])  # the next test situation
        return self.script[self.index]

    def felt(self) -> str | None:
        return self.records[-1]["felt"] if self.records else None

    def describe(self) -> dict[str, Any]:
        return self.person.describe()


def within_stated(person: EraoParticipant, experience: Mapping[str, Any]) -> bool:
    """What the robot measurably did stays within every tolerance the profile file states."""
    p = person.profile
    speed = float(experience.get("peak_tool_speed") or 0.0)
    reach = float(experience.get("reach_m") or 0.0)
    waited = float(experience.get("waited_s") or 0.0)
    return (
        speed <= p.comfort_speed + p.speed_tolerance
        and abs(reach - p.preferred_reach) <= p.reach_tolerance
        and waited <= p.patience_s + p.wait_tolerance_s
        and bool(experience.get("right_part", True))
    )


def _script(seed: int, per_emotion: int) -> list[str]:
    """Every emotion ``per_emotion`` times, each round in an order shuffled by the seed."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, 13]))
    script: list[str] = []
    for _ in range(per_emotion):
        script.extend(EMOTIONS[i] for i in rng.permutation(len(EMOTIONS)))
    return script


# -- what a profile can reach ----------------------------------------------------------------------


def negative_chances(profile: EraoProfile, experiences: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per handover of a run of ``experiences`` (from nothing carried): the emotion the profile's
    equations give without the day-to-day noise, and the chance of a negative emotion with it.

    P1-P4 give the fresh discomforts, P8 what is carried, P5 the total D with its noise
    eps ~ N(0, sigma_n^2); by P6-P7 the emotion is negative when D + eps >= theta_n, some term is
    above 0 and the largest term is felt as a negative emotion: that chance is
    P(eps >= theta_n - D) = erfc((theta_n - D) / (sigma_n sqrt 2)) / 2.
    """
    person = EraoParticipant(profile)
    carried = dict.fromkeys(DISCOMFORTS, 0.0)
    out = []
    for experience in experiences:
        fresh = person.discomfort(experience)  # Eqs. P1-P4
        terms = {k: max(fresh[k], profile.carry_over * carried[k]) for k in DISCOMFORTS}  # Eq. P8
        carried = terms
        total = sum(terms.values())  # Eq. P5 without its noise
        strongest = max(DISCOMFORTS, key=lambda k: terms[k])  # Eq. P7 (ties: the first, as feel())
        felt_as = profile.emotions[strongest] if terms[strongest] > 0 else "neutral"
        if total < profile.happy_below:  # Eq. P6
            emotion = "happiness"
        elif total < profile.negative_above:
            emotion = "neutral"
        else:
            emotion = felt_as
        if felt_as not in NEGATIVE:
            chance = 0.0
        elif profile.noise == 0.0:
            chance = 1.0 if total >= profile.negative_above else 0.0
        else:
            chance = 0.5 * math.erfc((profile.negative_above - total) / (profile.noise * math.sqrt(2.0)))
        out.append({"emotion": emotion, "negative_chance": chance, "discomfort": round(total, 4)})
    return out


def _reachable_job(person: Any, settings: Mapping[str, Any]) -> dict[str, Any]:
    return {"settings": reachable(person.open, int(settings["reach_handovers"]))}


def reachable(person: Callable[[], Participant], handovers: int = 8) -> list[dict[str, Any]]:
    """Every setting the action set can put in force (speed x drop-off x delay): one birdhouse of
    ``handovers`` handovers in the kinematic world with the robot changing nothing, the person's
    measured experiences judged by :func:`negative_chances`. Per setting: its three options, the
    emotions without noise (``none_negative``: none of them negative) and the mean chance of a
    negative emotion per handover (``negative_rate``)."""
    tree = load_tree(TREE)
    subs = _sub_actions(tree)
    profile = person()
    if not isinstance(profile, EraoParticipant):
        raise UsageError(f"the erao experiment needs erao participants, got {type(profile).__name__}")
    out = []
    for combo in product(*(PAPER_ACTIONS[t] for t in SETTING_TYPES)):
        blackboard: dict[str, Any] = {}
        for t, option in zip(SETTING_TYPES, combo, strict=True):
            blackboard.update(subs[t][option])
        world = scene_world(tree)
        observed = Observed(person(), world, most=handovers)
        runner = _runner(fixed(tree, LEAVE_AS_IT_IS), observed, None, None, blackboard, world=world)
        drive(runner, 0, lambda result: False)
        judged = negative_chances(profile.profile, [r["experience"] for r in observed.records])
        out.append(
            {
                **dict(zip(SETTING_TYPES, combo, strict=True)),
                "emotions": [j["emotion"] for j in judged],
                "none_negative": not any(j["emotion"] in NEGATIVE for j in judged),
                "negative_rate": round(float(np.mean([j["negative_chance"] for j in judged])), 4),
            }
        )
    return out


# -- running the tree ------------------------------------------------------------------------------


def _runner(
    tree: TreeSpec,
    person: Participant,
    folder: Path | None,
    log: TextIO | None,
    blackboard: dict[str, Any] | None = None,
    world: World | None = None,
) -> Runner:
    return Runner(
        tree,
        world=world if world is not None else scene_world(tree),
        profile_dir=folder,
        provide={PARTICIPANT: person},
        log=log,
        blackboard=blackboard,
    )


def _copy_states(source: Path, folder: Path) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    with STOP.deferred():  # a signal waits until the layers are copied
        for file in sorted(source.glob("*.npz")):
            write_bytes(folder / file.name, file.read_bytes(), what="policy state")
    return folder


def _layer(runner: Runner, name: str) -> EraoLayer:
    """The ERAO layer that is policy ``name`` of the runner's run."""
    policy = run_policies(runner)[name].policy
    assert isinstance(policy, EraoLayer), f"policy '{name}' is a {type(policy).__name__}, not an ERAO layer"
    return policy


def _tree_options(tree: TreeSpec) -> dict[str, list[str]]:
    """Per policy, its choose node's options (the branch names)."""
    if tree.root is None:
        raise UsageError(f"{tree.file} has no 'root'")
    options = {
        node.params["policy"]: [c.label for c in node.children]
        for node in tree.root.walk()
        if node.type == "choose" and "policy" in node.params
    }
    if options.get(HIGH) != list(PAPER_ACTIONS):
        raise RuntimeError(
            f"{tree.file}: policy {HIGH!r} chooses {options.get(HIGH)}, not {list(PAPER_ACTIONS)}"
        )
    for t, subs in PAPER_ACTIONS.items():
        if sorted(options.get(t, [])) != sorted(subs):
            raise RuntimeError(f"{tree.file}: policy {t!r} chooses {options.get(t)}, expected {list(subs)}")
    return options


def _sub_actions(tree: TreeSpec) -> dict[str, dict[str, dict[str, Any]]]:
    """What each low layer's option sets on the blackboard (e.g. stop: speed 0.3, halt 0.15 m)."""
    assert tree.root is not None
    out: dict[str, dict[str, dict[str, Any]]] = {}
    for node in tree.root.walk():
        if node.type == "choose" and node.params.get("policy") in PAPER_ACTIONS:
            out[node.params["policy"]] = {
                branch.label: {
                    n.params["key"]: n.params.get("value") for n in branch.walk() if n.type == "set"
                }
                for branch in node.children
            }
    return out


def _reward_table(tree: TreeSpec) -> dict[str, float]:
    """Eq. 1's outcome mapping as the tree's ``reward`` node declares it."""
    assert tree.root is not None
    for node in tree.root.walk():
        if node.type == "reward" and "table" in node.params:
            return {str(k): float(v) for k, v in node.params["table"].items()}
    raise RuntimeError(f"{tree.file}: no 'reward' node with a 'table'")


# -- the figures -----------------------------------------------------------------------------------


def seed_stats(values: Sequence[float | None], seeds: Sequence[int]) -> dict[str, Any]:
    """``{mean, sd, seeds}`` of per-seed values (``seeds``: each seed's value; None where a seed
    had none, left out of the mean and sd).

    >>> seed_stats([0.5, None, 1.0], [0, 1, 2])
    {'mean': 0.75, 'sd': 0.3535533905932738, 'seeds': {'0': 0.5, '1': None, '2': 1.0}}
    """
    known = [float(v) for v in values if v is not None]
    return {
        "mean": float(np.mean(known)) if known else None,
        "sd": sd(known) if known else None,
        "seeds": {str(s): v for s, v in zip(seeds, values, strict=True)},
    }


def online_target(
    erao_0_15: Mapping[str, Any],
    erao_15_30: Mapping[str, Any],
    default_15_30: Mapping[str, Any],
    reachable_any: bool,
) -> tuple[bool, str, bool | None]:
    """Issue 23's target from the online rates (``{mean, sd}`` each): ``(default_suits, target,
    met)``; ``met`` is None where no setting of the action set avoids every negative emotion.

    >>> a, b, c = {"mean": 0.8, "sd": 0.1}, {"mean": 0.5, "sd": 0.1}, {"mean": 0.9, "sd": 0.05}
    >>> online_target(a, b, c, True)[::2]  # not suited: 0.5 < 0.8 - 0.1 and 0.5 < 0.9 - 0.1
    (False, True)
    >>> online_target(a, b, {"mean": 0.1, "sd": 0.02}, True)[::2]  # suited: 0.5 > 0.1 + 0.1
    (True, False)
    """
    e0, e1, d1 = erao_0_15["mean"], erao_15_30["mean"], default_15_30["mean"]
    s0, s1, sd1 = erao_0_15["sd"], erao_15_30["sd"], default_15_30["sd"]
    if e0 is None or e1 is None or d1 is None:  # a window without a handover on every seed
        return bool(d1 is not None and d1 < DEFAULT_SUITS_BELOW), "none: a window had no handover", None
    suits = d1 < DEFAULT_SUITS_BELOW
    if suits:
        target = "ERAO's 15-30 min rate not above the default's by more than the larger sd"
        met: bool | None = bool(e1 <= d1 + max(s1, sd1))
    else:
        target = (
            "ERAO's 15-30 min rate below its own 0-15 min rate and below the default's 15-30 min "
            "rate, each by more than the larger sd"
        )
        met = bool(e1 < e0 - max(s0, s1) and e1 < d1 - max(s1, sd1))
    if not reachable_any:
        return suits, "none: no setting of the action set avoids negative emotions", None
    return suits, target, met


def _summarise(
    runs: list[dict[str, Any]], minutes: Sequence[float], reach: list[dict[str, Any]]
) -> dict[str, Any]:
    """One participant's figures over seeds, and the target's verdict."""
    seeds = [r["seed"] for r in runs]
    out: dict[str, Any] = {}
    for policy in ("erao", "default"):
        for k, name in enumerate(("0_15", "15_30")):
            values = [r["online"][policy]["negative_rate_per_window"][k] for r in runs]
            out[f"online_negative_rate_{policy}_{name}"] = seed_stats(values, seeds)
    out["online_windows_minutes"] = [[0.0, minutes[0]], [minutes[0], minutes[1]]]
    reachable_any = any(s["none_negative"] for s in reach)
    out["default_suits"], out["target"], out["target_met"] = online_target(
        out["online_negative_rate_erao_0_15"],
        out["online_negative_rate_erao_15_30"],
        out["online_negative_rate_default_15_30"],
        reachable_any,
    )
    out["reachable"] = reachable_any
    out["reachable_settings"] = [
        {t: s[t] for t in SETTING_TYPES} | {"negative_rate": s["negative_rate"]}
        for s in reach
        if s["none_negative"]
    ]
    best = min(reach, key=lambda s: s["negative_rate"])
    out["least_negative_setting"] = {t: best[t] for t in SETTING_TYPES} | {
        "negative_rate": best["negative_rate"]
    }
    default = next(s for s in reach if all(s[t] == DEFAULT_OPTIONS[t] for t in SETTING_TYPES))
    out["default_setting_negative_rate"] = default["negative_rate"]
    # the fair test, with the emotions the person showed online apart from those they never did
    for policy in ("erao", "default"):
        for key, name in (
            ("negative_rate", "test_negative_rate"),
            ("within_stated_rate", "test_within_stated_tolerances_rate"),
        ):
            values = [r["test"][policy][key] for r in runs]
            out[f"{name}_{policy}_mean"], out[f"{name}_{policy}_sd"] = float(np.mean(values)), sd(values)
        for part in ("shown", "unshown"):
            out[f"test_negative_rate_{policy}_{part}"] = seed_stats(
                [_test_rate(r, policy, part == "shown") for r in runs], seeds
            )
        out[f"test_negative_by_state_{policy}"] = {
            e: int(sum(r["test"][policy]["negative_by_state"][e] for r in runs)) for e in EMOTIONS
        }
        out[f"test_halts_{policy}"] = int(sum(r["test"][policy]["halts"] for r in runs))
        out[f"test_wrong_parts_{policy}"] = int(sum(r["test"][policy]["wrong_parts"] for r in runs))
    out["unshown_emotions"] = {str(r["seed"]): _unshown(r) for r in runs}
    out["test_handovers_per_seed"] = runs[0]["test"]["erao"]["handovers"]
    out["learning_birdhouses_mean"] = float(np.mean([r["online"]["erao"]["birdhouses"] for r in runs]))
    recognised = [
        r["online"]["erao"]["recognised_correctly"]
        for r in runs
        if r["online"]["erao"]["recognised_correctly"] is not None
    ]
    out["learning_recognised_correctly_mean"] = float(np.mean(recognised)) if recognised else None
    out["learning_final_settings"] = {str(r["seed"]): r["online"]["erao"]["settings"] for r in runs}
    return out


def _unshown(run: Mapping[str, Any]) -> list[str]:
    """The emotions the person never truly felt during the seed's online ERAO phase."""
    felt = run["online"]["erao"]["felt_counts"]
    return [e for e in EMOTIONS if not felt.get(e)]


def _test_rate(run: Mapping[str, Any], policy: str, shown: bool) -> float | None:
    """The test's negative rate over the injected states the person showed (or never showed)."""
    unshown = set(_unshown(run))
    states = [e for e in EMOTIONS if (e not in unshown) == shown]
    test = run["test"][policy]
    handovers = sum(test["handovers_by_state"][e] for e in states)
    return sum(test["negative_by_state"][e] for e in states) / handovers if handovers else None


def _settling(curves: Sequence[Mapping[str, list[float]]]) -> dict[str, Any]:
    """Over seeds, per layer: the running average's final value, the mean of the last 500
    episodes' rewards (where it tends), and the episode from which it stays in the paper's band."""
    out: dict[str, Any] = {}
    for layer in ("low", "high"):
        finals = [c[f"{layer}_running"][-1] for c in curves]
        tails = [float(np.mean(c[layer][-500:])) for c in curves]
        out[layer] = {
            "final": {"mean": float(np.mean(finals)), "sd": sd(finals)},
            "last_500_episodes": {"mean": float(np.mean(tails)), "sd": sd(tails)},
            "settled_at": [settled_at(c[f"{layer}_running"], PAPER_BAND) for c in curves],
        }
    return out


def _hyperparameters(
    tree: TreeSpec,
    specs: Mapping[str, PolicySpec],
    outcome: Mapping[str, float],
    settings: Mapping[str, Any],
    setup: Setup,
) -> dict[str, Any]:
    """Every setting that shaped the figures (as CleanRL scripts log theirs)."""
    layers = {name: dict(EraoLayer(**spec.params).config) for name, spec in specs.items()}
    people = {}
    for p in setup.participants:
        person = p.open()
        assert isinstance(person, EraoParticipant)
        confusion = np.array(person.profile.confusion)
        people[p.name] = {
            "carry_over": person.profile.carry_over,
            "recogniser_accuracy_per_emotion": dict(zip(EMOTIONS, np.diag(confusion).tolist(), strict=True)),
            "recogniser_confusion": confusion.tolist(),
        }
    return {
        "tree": tree.file,
        "layers": layers,
        "eq1_outcome": dict(outcome),
        "pretrain_reading": PRETRAIN_READING,
        "pretrain_readings_run": list(PRETRAIN_REWARDS),
        "pretrain_schedule": dict(PRETRAIN_SCHEDULE),
        "pretrain_episodes": int(settings["pretrain_episodes"]),
        "pretrain_steps_per_episode": 1,
        "learning_phase_snapshot_minutes": list(settings["snapshot_minutes"]),
        "online_windows_minutes": [
            [0.0, settings["snapshot_minutes"][0]],
            list(settings["snapshot_minutes"]),
        ],
        "test_handovers_per_emotion": int(settings["test_handovers_per_emotion"]),
        "test": "frozen: true (greedy, no update); every emotion re-injected, order shuffled per seed; "
        "every situation starts from the tree's own settings, for ERAO and the default alike",
        "reach_handovers": int(settings["reach_handovers"]),
        "default_options": dict(DEFAULT_OPTIONS),
        "sub_actions": _sub_actions(tree),
        "default_suits_if_online_15_30_rate_below": DEFAULT_SUITS_BELOW,
        "blackboard": {k: tree.blackboard[k] for k in ("speed", "halt", "drop_off", "delay", "emotion")},
        "carry": list(CarrySection.of(tree) or []),
        "participants": people,
        "physics": "kinematic",
    }


def _plot_pretrain(path: Path, readings: Mapping[str, Mapping[str, list[float]]]) -> None:
    fig, axes = figure(10, 3.8, 2)
    curves = readings[PRETRAIN_READING]
    other = next(r for r in PRETRAIN_REWARDS if r != PRETRAIN_READING)
    for ax, phase, title in zip(axes, ("low", "high"), ("(a) lower layers", "(b) higher layer"), strict=True):
        x = np.arange(1, len(curves[phase]) + 1)
        ax.plot(x, curves[phase], color="0.8", lw=0.6, label="episode reward")
        ax.plot(
            x, curves[f"{phase}_running"], color="C0", lw=1.8, label=f"running average ({PRETRAIN_READING})"
        )
        ax.plot(
            x,
            readings[other][f"{phase}_running"],
            color="C1",
            lw=1.2,
            ls="--",
            label=f"running average ({other})",
        )
        ax.axhspan(*PAPER_BAND, color="C2", alpha=0.2, label="paper: settles in 0.3-0.4")
        ax.set(
            title=f"Fig. 5: pre-training, {title}", xlabel="episode", ylabel="average reward (per handover)",
            ylim=(-1.1, 1.1),
        )  # fmt: skip
        ax.legend(loc="lower right", fontsize=7)
    save_figure(fig, path, "One seed's curves (the first); the running averages are the paper's measure")


def _plot_online(path: Path, per_participant: dict[str, Any], minutes: Sequence[float], seeds: int) -> None:
    fig, ax = figure(max(5.0, 2.6 * len(per_participant)), 3.8)
    names = list(per_participant)
    x = np.arange(len(names))
    a, b = f"0-{minutes[0]:g}", f"{minutes[0]:g}-{minutes[1]:g}"
    bars = (
        ("erao", "0_15", f"ERAO, {a} min", "C0", ""),
        ("erao", "15_30", f"ERAO, {b} min", "C0", "//"),
        ("default", "0_15", f"default, {a} min", "C3", ""),
        ("default", "15_30", f"default, {b} min", "C3", "//"),
    )
    width = 0.2
    for k, (policy, window, label, color, hatch) in enumerate(bars):
        cells = [per_participant[n][f"online_negative_rate_{policy}_{window}"] for n in names]
        means = [c["mean"] or 0.0 for c in cells]
        sds = [c["sd"] or 0.0 for c in cells]
        ax.bar(
            x + (k - 1.5) * width,
            means,
            width,
            yerr=clipped(means, sds),
            color=color,
            alpha=1.0 if policy == "erao" else 0.75,
            hatch=hatch,
            edgecolor="white",
            label=label,
            capsize=3,
        )
    ax.axhline(
        DEFAULT_SUITS_BELOW, color="0.4", lw=0.8, ls=":", label=f"default suits below {DEFAULT_SUITS_BELOW}"
    )
    ax.set_xticks(x, names)
    ax.set(
        ylabel="true negative emotions (share of handovers)",
        ylim=(0, 1.05),
        title="Online, learning on: negative emotions in each window",
    )
    ax.legend(fontsize=7, ncols=2)
    save_figure(fig, path, f"n = {seeds} seeds per bar; error bars: ± 1 sd over seeds, clipped to [0, 1]")


def _plot_test(path: Path, per_participant: dict[str, Any], seeds: int) -> None:
    fig, ax = figure(max(4.0, 2.2 * len(per_participant)), 3.6)
    names = list(per_participant)
    x = np.arange(len(names))
    for k, (policy, color) in enumerate((("erao", "C0"), ("default", "C3"))):
        means = [per_participant[n][f"test_negative_rate_{policy}_mean"] for n in names]
        sds = [per_participant[n][f"test_negative_rate_{policy}_sd"] for n in names]
        ax.bar(
            x + (k - 0.5) * 0.38, means, 0.38, yerr=clipped(means, sds), color=color, label=policy, capsize=3
        )
    ax.set_xticks(x, names)
    ax.set(
        ylabel="negative emotions (share of test handovers)",
        ylim=(0, 1.05),
        title="Fair test, from the same settings",
    )
    ax.legend(fontsize=8)
    save_figure(fig, path, f"n = {seeds} seeds per bar; error bars: ± 1 sd over seeds, clipped to [0, 1]")


def _plot_q(path: Path, q: np.ndarray, types: list[str], title: str) -> None:
    fig, ax = figure(6.5, 5)
    limit = max(float(np.abs(q).max()), 1e-6)
    image = ax.imshow(q, cmap="RdYlGn", vmin=-limit, vmax=limit, aspect="auto")
    ax.set_xticks(range(len(types)), [t.replace("_", "\n") for t in types], fontsize=8)
    ax.set_yticks(range(len(EMOTIONS)), EMOTIONS)
    for (i, j), v in np.ndenumerate(q):
        ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=8)
    ax.set(title=title, xlabel="adjustment type", ylabel="emotion")
    fig.colorbar(image, ax=ax, label="Q (expected reward)")
    save_figure(fig, path, "One seed's table (the first), as the paper shows one person's")
