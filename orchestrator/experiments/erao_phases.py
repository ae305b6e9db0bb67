"""The ERAO experiment's phases in the tree (:mod:`hrc.orchestrator.experiments.erao` runs
them): pre-training the layers (:func:`_pretrain`), online learning on the simulated clock
(:func:`_online`, with its windows :func:`windows` and rates :func:`window_rates`), the fair test
(:func:`_test`) and what each profile can reach (:func:`reachable`); and the shipped tree's
names, the default's options and the trees the phases run (:func:`frozen_tree`, :func:`fixed`)::

    from hrc.orchestrator.hri.participant import open_participant

    for setting in reachable(lambda: open_participant("cautious"), handovers=2):
        print(setting["movement_speed"], setting["negative_rate"])
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable, Mapping, Sequence
from itertools import pairwise, product
from pathlib import Path
from typing import Any, TextIO

import numpy as np

from hrc.errors import UsageError
from hrc.files import write_bytes
from hrc.orchestrator.carry import CarrySection
from hrc.orchestrator.experiments import drive, scene_world
from hrc.orchestrator.hri.erao_participant import EraoParticipant
from hrc.orchestrator.hri.participant import PARTICIPANT, Participant
from hrc.orchestrator.hri.policyset import PoliciesSection, PolicySpec, policy_specs, run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.stopping import STOP
from hrc.orchestrator.treefile import load_tree
from hrc.orchestrator.world import World
from hrc.policies.erao import EMOTIONS, NEGATIVE, PAPER_ACTIONS, EraoLayer, pretrain

from .erao_people import Observed, Reinjected, negative_chances

TREE = "birdhouse_handover"
HIGH = "adjustment"  # the tree's high-layer policy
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
#: The three settings the action set puts in force, and the low layer that sets each.
SETTING_TYPES = ("movement_speed", "drop_off_distance", "reaction_time")


# -- the phases ------------------------------------------------------------------------------------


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


# -- what a profile can reach ----------------------------------------------------------------------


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
