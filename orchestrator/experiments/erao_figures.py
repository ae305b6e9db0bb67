"""The ERAO experiment's figures (:mod:`hrc.orchestrator.experiments.erao` merges its units'
results with them): per participant over seeds (:func:`_summarise`, :func:`seed_stats`), issue
23's target (:func:`online_target`), where pre-training settles (:func:`_settling`) and every
setting that shaped them (:func:`_hyperparameters`)::

    >>> seed_stats([0.5, 1.0], [0, 1])["mean"]
    0.75
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from hrc.orchestrator.carry import CarrySection
from hrc.orchestrator.experiments import Setup, sd
from hrc.orchestrator.hri.erao_participant import EraoParticipant
from hrc.orchestrator.hri.policyset import PolicySpec
from hrc.orchestrator.spec import TreeSpec
from hrc.policies.erao import EMOTIONS, PRETRAIN_REWARDS, EraoLayer, settled_at

from .erao_phases import DEFAULT_OPTIONS, PRETRAIN_READING, PRETRAIN_SCHEDULE, SETTING_TYPES, _sub_actions

PAPER_BAND = (0.3, 0.4)  # Fig. 5: "gradually stabilize between 0.3 and 0.4"
DEFAULT_SUITS_BELOW = 0.2  # issue 23: the default suits a person when its 15-30 min rate is below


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
