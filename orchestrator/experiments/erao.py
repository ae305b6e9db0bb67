"""The ERAO paper's protocol (papers/000): pre-training, personalisation, a test phase, and ERAO
against the non-adaptive default.

``hrc experiment erao --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs, headless
and in the kinematic MuJoCo world, on every participant profile and every seed:

1. **Pre-training on random emotions** (Fig. 5), once per seed: the four low layers, with the
   options and the designer's ``prior`` of ``trees/birdhouse_handover.yaml``, and then the high
   layer over them, by :func:`hrc.policies.erao.pretrain` — random emotions are the states, the
   reward is Eq. 1 of the action against the prior — on the pre-training schedule of Eq. 3
   (:data:`PRETRAIN_SCHEDULE`), for :data:`SETTINGS` ``pretrain_episodes`` episodes per phase.
   ``pretrain.png`` (the first seed's curves); the states are saved under
   ``profiles/pretrained/seed_<S>/``.
2. **Learning phase** ("Trained Q-tables were recorded after approximately 15 and 30 minutes"):
   the tree runs birdhouse after birdhouse from the pre-trained tables, learning on the tree's
   own (personalisation) schedule, until the *simulated* clock passes the last of
   ``snapshot_minutes`` (full: 15 and 30 minutes of simulated assembly); at the end of the
   birdhouse during which the clock passes each, the high layer's Q-table is kept — the first
   seed's are drawn as Fig. 6's heatmaps, ``q_<profile>_<M>min.png``. The person is the
   profile's simulated participant: their emotion carries over from one handover to the next,
   and the robot sees it through the profile's recogniser (a confusion matrix); the event log
   (``events.jsonl`` beside the learned tables) has both the felt and the recognised emotion of
   every handover.
3. **Test phase**: learning frozen and choices greedy (``frozen: true``), every one of the seven
   emotions is re-injected as the person's current state — the robot's observation and the
   person's carried discomfort (:meth:`EraoParticipant.assume`) — ``test_handovers_per_emotion``
   times, in an order shuffled per seed; each such situation is one handover (one episode) that
   starts from the handover settings the learning phase ended with, so that one situation's
   choice does not change the next one's. The measure is the share of handovers after which
   the person *truly* felt a negative emotion (anger, disgust, fear, sadness). The non-adaptive
   default (every policy ``kind: fixed``: movement_speed default, drop_off_distance middle,
   reaction_time no_delay, success_rate correct) goes through the same test situations on the
   same seeds.
4. **Judged against the profile file**, which no learner reads: for every test handover, whether
   what the robot measurably did stays within each tolerance the profile *states*: peak tool
   speed near them at most comfort_speed + speed_tolerance, reach within preferred_reach ±
   reach_tolerance, waiting at most patience_s + wait_tolerance_s, and the part they asked for
   (``test_within_stated_tolerances_rate``). The default "suits" a profile when its test
   handovers stay within every stated tolerance in more than half of them (majority): then the
   target is that ERAO's negative rate is not above the default's by more than the seed spread
   (the larger sd); otherwise that it is at least 50 % below the default's. (The old
   ``preference_match_rate`` judged ERAO's greedy choice against a rule table derived from the
   participant model; it is gone: a table derived from the model restates the model.)

``figures.json``: ``per_participant`` (per profile, over seeds: mean and sd of each figure, the
target verdict), ``seeds``, ``participants`` (the files and their SHA-256), ``hyperparameters``
(every learner parameter as the tree declares it, Eq. 1's outcome mapping, the pre-training
schedule and episodes, the phase lengths, each profile's recogniser and carry-over, the
default's options), the pre-training curves and where they settle, and pooled figures beside.
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from hrc.errors import UsageError
from hrc.files import write_bytes
from hrc.orchestrator.carry import CarrySection
from hrc.orchestrator.experiments import (
    Setup,
    drive,
    figure,
    headline,
    run_jobs,
    save_figure,
    save_figures,
    scene_world,
    sd,
)
from hrc.orchestrator.hri.erao_participant import EraoParticipant
from hrc.orchestrator.hri.participant import PARTICIPANT, Participant
from hrc.orchestrator.hri.policyset import PoliciesSection, PolicySpec, policy_specs, run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.treefile import load_tree
from hrc.policies.erao import EMOTIONS, NEGATIVE, PAPER_ACTIONS, EraoLayer, pretrain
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
#: Eq. 3's schedule in pre-training: from 1 (no knowledge yet) by x0.99 per visit of a state down
#: to 0.05; 2000 episodes visit each state about 290 times per layer, 0.99^290 = 0.05.
PRETRAIN_SCHEDULE = {"epsilon_start": 1.0, "epsilon_decay": 0.99, "epsilon_min": 0.05}
TARGET_REDUCTION = 0.5  # issue 11: at least 50 % fewer negative emotions where the default does not suit
SUITS_MAJORITY = 0.5  # the default suits a profile: within its stated tolerances in > half the test
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"pretrain_episodes": 2000, "snapshot_minutes": (2.0, 4.0), "test_handovers_per_emotion": 1},
    "full": {"pretrain_episodes": 2000, "snapshot_minutes": (15.0, 30.0), "test_handovers_per_emotion": 4},
}


def run(out: Path, setup: Setup, progress: Callable[[str, float], None]) -> dict[str, Any]:
    """Run the protocol into ``out``; returns (and writes to ``figures.json``) the figures."""
    wall_start = time.perf_counter()
    settings = SETTINGS[setup.mode]
    minutes = tuple(float(m) for m in settings["snapshot_minutes"])
    seeds = list(setup.seeds)
    tree = load_tree(TREE)
    options = _tree_options(tree)
    types = options[HIGH]
    specs = policy_specs(tree)
    outcome = _reward_table(tree)

    # 1. Pre-training on random emotions (Fig. 5), once per seed (a job each, on the machine's cores).
    progress("pre-training", 0.0)
    pretraining = [("pre-training", _pretrain_seed, (out, s, settings)) for s in seeds]
    pretrained = run_jobs(pretraining, progress, 0.0, 0.2)
    curves: dict[int, dict[str, list[float]]] = {s: c for s, (_, c) in zip(seeds, pretrained, strict=True)}
    _plot_pretrain(out / "pretrain.png", curves[seeds[0]])

    # 2-4. Per participant and seed (a job each): learning phase, then the test phase for ERAO and
    # the default.
    per_participant: dict[str, Any] = {}
    sessions: dict[str, list[dict[str, Any]]] = {}
    pairs = [(person, s) for person in setup.participants for s in seeds]
    jobs = [(f"{person.name}: seed {s}", _session, (person, s, settings, out)) for person, s in pairs]
    for (person, _), (_, session) in zip(pairs, run_jobs(jobs, progress, 0.2, 1.0), strict=True):
        sessions.setdefault(person.name, []).append(session)
    for person in setup.participants:
        runs = sessions[person.name]
        per_participant[person.name] = _summarise(runs, minutes)
        for i, m in enumerate(minutes):  # Fig. 6: the first seed's, as the paper shows one person's
            q = np.array(runs[0]["learning"]["q_high"][i])
            _plot_q(
                out / f"q_{person.name}_{m:g}min.png", q, types, f"{person.name}: high layer after {m:g} min"
            )
    _plot_test(out / "test_negative_rate.png", per_participant)

    # Pooled figures, beside the per-participant ones.
    pooled = {
        policy: _pooled([r["test"][policy] for runs in sessions.values() for r in runs])
        for policy in ("erao", "default")
    }
    settle_low = [c["low_running"][-1] for c in curves.values()]
    settle_high = [c["high_running"][-1] for c in curves.values()]
    figures = {
        "experiment": "erao",
        "mode": setup.mode,
        "seed": setup.seed,
        "seeds": seeds,
        "participants": setup.provenance(),
        "hyperparameters": _hyperparameters(tree, specs, outcome, settings, setup),
        "per_participant": per_participant,
        "targets_met": all(p["target_met"] for p in per_participant.values()),
        "pretrain_final_avg_reward": float(np.mean(settle_low)),
        "pretrain_final_avg_reward_sd": sd(settle_low),
        "pretrain_final_avg_reward_high": float(np.mean(settle_high)),
        "pretrain_final_avg_reward_high_sd": sd(settle_high),
        "paper_pretrain_band": [0.3, 0.4],
        "pooled": {
            "test_negative_rate_erao": pooled["erao"]["negative_rate"],
            "test_negative_rate_default": pooled["default"]["negative_rate"],
            "test_handovers": pooled["erao"]["handovers"],
        },
        "curves": curves[seeds[0]],
        "sessions": sessions,
        "figures": [
            "pretrain.png",
            "test_negative_rate.png",
            *(f"q_{p.name}_{m:g}min.png" for p in setup.participants for m in minutes),
        ],
    }
    figures["wall_time_s"] = round(time.perf_counter() - wall_start, 3)
    save_figures(out / "figures.json", figures)
    return figures


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures: pre-training's settle value and, per participant, the test phase."""
    lines = headline(figures, ("pretrain_final_avg_reward", "pretrain_final_avg_reward_high"))
    for name, p in figures.get("per_participant", {}).items():
        verdict = "met" if p["target_met"] else "not met"
        erao = f"{p['test_negative_rate_erao_mean']:.3f} ± {p['test_negative_rate_erao_sd']:.3f}"
        default = f"{p['test_negative_rate_default_mean']:.3f} ± {p['test_negative_rate_default_sd']:.3f}"
        lines.append(
            f"  {name}: test negative rate ERAO {erao}, default {default} "
            f"(default suits: {p['default_suits']}; target {verdict})"
        )
    return lines


# -- the phases ------------------------------------------------------------------------------------


def _pretrain_seed(out: Path, seed: int, settings: Mapping[str, Any]) -> dict[str, list[float]]:
    """Pre-train the shipped tree's layers for ``seed`` into ``out/profiles/pretrained/seed_<S>``."""
    tree = load_tree(TREE)
    folder = out / "profiles" / "pretrained" / f"seed_{seed}"
    return _pretrain(folder, policy_specs(tree), _tree_options(tree), seed, settings)


def _session(person: Any, seed: int, settings: Mapping[str, Any], out: Path) -> dict[str, Any]:
    """One participant on one seed: the learning phase from that seed's pre-trained tables, then
    the test phase for the frozen ERAO and for the non-adaptive default, on the same situations."""
    tree = load_tree(TREE)
    specs = policy_specs(tree)
    frozen_tree = PoliciesSection.replaced(
        tree,
        {
            n: PolicySpec(n, sp.kind, sp.loc, sp.kind_loc, {**sp.params, "frozen": True})
            for n, sp in specs.items()
        },
    )
    default_tree = PoliciesSection.replaced(
        tree,
        {
            n: PolicySpec(n, "fixed", sp.loc, sp.kind_loc, {"option": DEFAULT_OPTIONS[n]})
            for n, sp in specs.items()
        },
    )
    minutes = tuple(float(m) for m in settings["snapshot_minutes"])
    folder = out / "profiles" / person.name / f"seed_{seed}"
    learned = _copy_states(out / "profiles" / "pretrained" / f"seed_{seed}", folder / "learn")
    learning = _learn(tree, person.open, seed, learned, folder / "learn.jsonl", minutes)
    script = _script(seed, int(settings["test_handovers_per_emotion"]))
    tested = _copy_states(learned, folder / "test")
    erao = _test(
        frozen_tree, person.open, seed, script, tested, folder / "test_erao.jsonl", learning["settings"]
    )
    default = _test(default_tree, person.open, seed, script, None, folder / "test_default.jsonl", {})
    return {"seed": seed, "learning": learning, "test": {"erao": erao, "default": default}}


def _pretrain(
    folder: Path,
    specs: Mapping[str, PolicySpec],
    options: Mapping[str, list[str]],
    seed: int,
    settings: Mapping[str, Any],
) -> dict[str, list[float]]:
    """Pre-train the tree's layers (its own parameters, the pre-training schedule) and save them."""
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
    )
    for name, trained in {HIGH: high, **lows}.items():
        with STOP.deferred():  # a signal waits until the layer is saved
            save_state(folder / f"{name}.npz", trained)
    return curves


def _learn(
    tree: TreeSpec,
    person: Callable[[], Participant],
    seed: int,
    folder: Path,
    log_path: Path,
    minutes: Sequence[float],
) -> dict[str, Any]:
    """The learning phase: birdhouses until the simulated clock passes the last of ``minutes``."""
    clock = 0.0
    snapshots: list[tuple[float, np.ndarray]] = []
    episodes: list[EpisodeResult] = []
    with log_path.open("w", encoding="utf-8") as log:
        runner = _runner(tree, person(), folder, log)

        def after(result: EpisodeResult) -> bool:
            nonlocal clock
            clock += result.sim_time_s
            episodes.append(result)
            while len(snapshots) < len(minutes) and clock >= 60.0 * minutes[len(snapshots)]:
                snapshots.append((clock, _layer(runner, HIGH).q.copy()))
            return len(snapshots) < len(minutes)

        drive(runner, seed, after)
    felt = [e for ep in episodes for e in ep.record.get("felt", [])]
    seen = [e for ep in episodes for e in ep.record.get("emotions", [])]
    ends = np.cumsum([ep.sim_time_s for ep in episodes])
    windows = []
    for k, (at, _) in enumerate(snapshots):  # negative share of the handovers in each window
        start = 0.0 if k == 0 else snapshots[k - 1][0]
        inside = [ep for ep, end in zip(episodes, ends, strict=True) if start < end <= at + 1e-9]
        window = [e for ep in inside for e in ep.record.get("felt", [])]
        windows.append(sum(e in NEGATIVE for e in window) / len(window) if window else None)
    last = episodes[-1].blackboard
    return {
        "birdhouses": len(episodes),
        "handovers": len(felt),
        "sim_minutes": round(clock / 60.0, 3),
        "snapshot_at_minutes": [round(at / 60.0, 3) for at, _ in snapshots],
        "q_high": [q.tolist() for _, q in snapshots],
        "negative_rate_per_window": windows,
        "felt_counts": dict(Counter(felt)),
        "recognised_correctly": (sum(a == b for a, b in zip(felt, seen, strict=True)) / len(felt))
        if felt
        else None,
        "settings": {k: last[k] for k in ("speed", "halt", "drop_off", "delay")},
    }


def _test(
    tree: TreeSpec,
    person: Callable[[], Participant],
    seed: int,
    script: list[str],
    folder: Path | None,
    log_path: Path,
    settings: Mapping[str, Any],
) -> dict[str, Any]:
    """The test phase: each state of ``script`` re-injected before a handover; no learning.
    Its seeds are the learning phase's + 1000, the same for ERAO and the default."""
    inner = person()
    if not isinstance(inner, EraoParticipant):
        raise UsageError(f"the erao experiment needs erao participants, got {type(inner).__name__}")
    reinjected = Reinjected(inner, script)
    # one test situation per episode: the emotion is carried (the next injected state), the
    # robot's settings are not: each situation starts from the settings the learning phase left
    situations = CarrySection.replaced(tree, ["emotion"])
    with log_path.open("w", encoding="utf-8") as log:
        runner = _runner(situations, reinjected, folder, log, {**settings, "emotion": script[0]})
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
        "felt_counts": dict(Counter(r["felt"] for r in records)),
    }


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


# -- running the tree ------------------------------------------------------------------------------


def _runner(
    tree: TreeSpec,
    person: Participant,
    folder: Path | None,
    log: TextIO | None,
    blackboard: dict[str, Any] | None = None,
) -> Runner:
    return Runner(
        tree,
        world=scene_world(tree),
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


def _summarise(runs: list[dict[str, Any]], minutes: Sequence[float]) -> dict[str, Any]:
    """One participant's figures over seeds: mean and sd, and the target's verdict."""

    def stats(values: list[float]) -> tuple[float, float]:
        return float(np.mean(values)), sd(values)

    out: dict[str, Any] = {}
    for policy in ("erao", "default"):
        for key, name in (
            ("negative_rate", "test_negative_rate"),
            ("within_stated_rate", "test_within_stated_tolerances_rate"),
        ):
            mean, spread = stats([r["test"][policy][key] for r in runs])
            out[f"{name}_{policy}_mean"], out[f"{name}_{policy}_sd"] = mean, spread
        out[f"test_negative_by_state_{policy}"] = {
            e: int(sum(r["test"][policy]["negative_by_state"][e] for r in runs)) for e in EMOTIONS
        }
        out[f"test_halts_{policy}"] = int(sum(r["test"][policy]["halts"] for r in runs))
        out[f"test_wrong_parts_{policy}"] = int(sum(r["test"][policy]["wrong_parts"] for r in runs))
    out["test_handovers_per_seed"] = runs[0]["test"]["erao"]["handovers"]
    for k, m in enumerate(minutes):
        values = [r["learning"]["negative_rate_per_window"][k] for r in runs]
        known = [v for v in values if v is not None]
        out[f"learning_negative_rate_to_{m:g}min_mean"] = float(np.mean(known)) if known else None
        out[f"learning_negative_rate_to_{m:g}min_sd"] = sd(known) if known else None
    out["learning_birdhouses_mean"] = float(np.mean([r["learning"]["birdhouses"] for r in runs]))
    recognised = [
        r["learning"]["recognised_correctly"]
        for r in runs
        if r["learning"]["recognised_correctly"] is not None
    ]
    out["learning_recognised_correctly_mean"] = float(np.mean(recognised)) if recognised else None
    erao, default = out["test_negative_rate_erao_mean"], out["test_negative_rate_default_mean"]
    out["default_suits"] = out["test_within_stated_tolerances_rate_default_mean"] > SUITS_MAJORITY
    out["reduction"] = None if default == 0 else (default - erao) / default
    if out["default_suits"]:
        spread = max(out["test_negative_rate_erao_sd"], out["test_negative_rate_default_sd"])
        out["target"] = "ERAO's negative rate not above the default's by more than the seed spread"
        out["target_met"] = bool(erao <= default + spread)
    else:
        out["target"] = f"ERAO's negative rate at least {TARGET_REDUCTION:.0%} below the default's"
        out["target_met"] = bool(default > 0 and erao <= (1 - TARGET_REDUCTION) * default)
    return out


def _pooled(tests: list[dict[str, Any]]) -> dict[str, Any]:
    handovers = sum(t["handovers"] for t in tests)
    negative = sum(t["negative"] for t in tests)
    return {"handovers": handovers, "negative": negative, "negative_rate": negative / handovers}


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
        "pretrain_schedule": dict(PRETRAIN_SCHEDULE),
        "pretrain_episodes": int(settings["pretrain_episodes"]),
        "pretrain_steps_per_episode": 1,
        "learning_phase_snapshot_minutes": list(settings["snapshot_minutes"]),
        "test_handovers_per_emotion": int(settings["test_handovers_per_emotion"]),
        "test": "frozen: true (greedy, no update); every emotion re-injected, order shuffled per seed",
        "default_options": dict(DEFAULT_OPTIONS),
        "sub_actions": _sub_actions(tree),
        "target_reduction": TARGET_REDUCTION,
        "default_suits_if_within_stated_tolerances_rate_above": SUITS_MAJORITY,
        "blackboard": {k: tree.blackboard[k] for k in ("speed", "halt", "drop_off", "delay", "emotion")},
        "participants": people,
        "physics": "kinematic",
    }


def _plot_pretrain(path: Path, curves: dict[str, list[float]]) -> None:
    fig, axes = figure(10, 3.8, 2)
    for ax, phase, title in zip(axes, ("low", "high"), ("(a) lower layers", "(b) higher layer"), strict=True):
        x = np.arange(1, len(curves[phase]) + 1)
        ax.plot(x, curves[phase], color="0.8", lw=0.6, label="episode reward")
        ax.plot(x, curves[f"{phase}_running"], color="C0", lw=1.8, label="running average")
        ax.axhspan(0.3, 0.4, color="C2", alpha=0.2, label="paper: settles in 0.3-0.4")
        ax.set(title=f"Pre-training, {title}", xlabel="episode", ylabel="average reward", ylim=(-1.1, 1.1))
        ax.legend(loc="lower right", fontsize=8)
    save_figure(fig, path)


def _plot_test(path: Path, per_participant: dict[str, Any]) -> None:
    fig, ax = figure(max(4.0, 2.2 * len(per_participant)), 3.6)
    names = list(per_participant)
    x = np.arange(len(names))
    for k, (policy, color) in enumerate((("erao", "C0"), ("default", "C3"))):
        means = [per_participant[n][f"test_negative_rate_{policy}_mean"] for n in names]
        sds = [per_participant[n][f"test_negative_rate_{policy}_sd"] for n in names]
        ax.bar(x + (k - 0.5) * 0.38, means, 0.38, yerr=sds, color=color, label=policy, capsize=3)
    ax.set_xticks(x, names)
    ax.set(
        ylabel="negative emotions per test handover",
        ylim=(0, 1.05),
        title="Test phase (mean ± sd over seeds)",
    )
    ax.legend(fontsize=8)
    save_figure(fig, path)


def _plot_q(path: Path, q: np.ndarray, types: list[str], title: str) -> None:
    fig, ax = figure(6.5, 5)
    limit = max(float(np.abs(q).max()), 1e-6)
    image = ax.imshow(q, cmap="RdYlGn", vmin=-limit, vmax=limit, aspect="auto")
    ax.set_xticks(range(len(types)), [t.replace("_", "\n") for t in types], fontsize=8)
    ax.set_yticks(range(len(EMOTIONS)), EMOTIONS)
    for (i, j), v in np.ndenumerate(q):
        ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=8)
    ax.set(title=title, xlabel="adjustment type", ylabel="emotion")
    fig.colorbar(image, ax=ax, label="Q")
    save_figure(fig, path)
