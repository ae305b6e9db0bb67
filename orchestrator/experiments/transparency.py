"""The transparency paper's task measured in simulation (papers/003, Sections IV-V): the robot
learns a pointing sequence of five balls from a teacher's joystick, mechanical or transparent.

``hrc experiment transparency --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs
``trees/pointing_sequence.yaml`` headless in kinematic physics (control period ``period_s``;
the joystick is read at 100 Hz whatever the period). Every action is the tree running in the
``coloured_balls`` scene: the robot's hesitation, gaze and pointing are skills, and the
simulated teacher (``model: td_teacher``) moves the joystick from what ``robot_cues`` measures
of them. Per teacher and seed, six sessions (conditions), each of at most ``epochs`` epochs
with a fresh Q-table ("after every learning session, the Q-Table was cleaned"):

- ``mechanical``: the robot only points; the reward is Eq. 10's mean over the action;
- ``transparent``: the TD error drives movement, gaze and face; Eq. 10's reward;
- ``transparent_anticipatory_window``: transparent, with the reward window the paper's
  discussion proposes (from the anticipatory signal to half the action, the peak reading);
- ``transparent_anticipatory_sign``: the same window, the reward its peak's sign (the
  discussion's "approximate the reward received depending on its sign");
- ``mechanical_quick_gesture``, ``transparent_quick_gesture`` (ablations): as ``mechanical`` and
  ``transparent``, the pointing gesture as quick as the skill's speed allows (1.4-2.5 s on the
  iCub, by where the arm starts) and held 2 s, instead of both 2.5 s ("The duration of both was
  the same", papers/003 line 202; the tree's ``point_gesture_s`` and ``point_hold_s``).

The order of the sessions is counterbalanced over seeds (a rotation of the six), as the
paper's within-subject study was; the simulated teacher carries nothing from one session to the
next, so the order only changes which random draws a session gets.

**Learning phase**: the epochs. After each, the greedy policy (the best ball of each step) is
judged against the teacher's sequence — the profile's, which the learner never reads:
``greedy_accuracy`` (a step whose best value several balls share counts as not learned).
**Test phase**: one more epoch with the policy frozen (greedy, ties drawn, no learning),
executed in the tree and judged the same way. The figures:

- ``epochs_to_highest_accuracy``: the first epoch at which the greedy accuracy reaches the
  highest it reaches in the session (the paper's "number of epochs needed to reach the highest
  accuracy"; it may be lost again, which ``test_accuracy`` and ``failed_sessions`` show), keyed
  by condition (mean, sd, n over teachers and seeds), ``per_participant`` beside it;
  ``epochs_to_highest_accuracy_whole`` the same over the sessions that had the whole sequence
  (the paper does not say over which sessions it counted);
- ``fig6_windows``: per transparent condition, the mean feedback in each sub-action Fig. 6
  reports (certain: the gaze, a second either side of the pointing's start; uncertain: the
  hesitation, the gaze and its second half), right and wrong, over the teachers (each one's
  mean over their actions), with the paper's mean, sd and standard error beside it;
- ``failed_sessions``: sessions whose test epoch does not point the whole sequence (the paper's
  "not able to learn the entire sequence"), per condition: ``failed`` (the count), ``n``, and
  ``mean`` (= ``share``) and ``sd`` of the per-session 0 / 1;
- ``never_whole_sequence``: sessions whose greedy policy never had the whole sequence right
  after any epoch (the same counts);
- ``wrong_reward_rate``: the share of actions whose reward has the wrong sign for the action
  (positive for a wrong ball, negative or zero for a right one: Sec. V-C's wrong feedback, as
  the robot received it); ``wrong_feedback_given``: the same of the teacher's deliberate sign
  errors (the profile's ``wrong_feedback``), for comparison;
- ``feedback_over_time``: the mean and sd of the joystick over the action (0.1 s bins from the
  action's start) for mechanical, transparent certain and transparent uncertain actions, right
  and wrong (Fig. 5; ``fig5_feedback.png``, and ``fig5_feedback_anticipatory_window.png`` for the
  third condition), with the mean times the gaze and the pointing begin;
- ``feedback_onset_s``: from the start of the pointing to the first reading of magnitude >= 50,
  per kind of action (negative: the teacher answered before the robot pointed);
- ``joystick_use``: of the readings on right actions, the share in [0, 25] and in [75, 100], and
  on wrong ones in [-25, 0] and [-100, -75] (Sec. V-B's about 60-65 % and 30 %);
- ``anticipatory_gaze``: for every action, whether the gaze began before the arm moved, by
  condition and movement.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import UsageError
from hrc.orchestrator.experiments import (
    ParticipantFile,
    copy_state,
    drive,
    figure,
    keyed_stats,
    policy_config,
    policy_variant,
    save_figure,
    scene_world,
    sd,
    stats,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.hri.td_teacher import TdTeacher, TdTeacherProfile, check_sequence
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.treefile import load_tree
from hrc.policies.policy import Decision

TREE = "pointing_sequence"
POLICY = "pointer"  # the tree's choose policy
MODEL = "td_teacher"
PROFILES = tuple(f"td_{k:02d}" for k in range(1, 6))
SEEDS = {"quick": 2, "full": 5}
CONDITIONS = (
    "mechanical",
    "transparent",
    "transparent_anticipatory_window",
    "transparent_anticipatory_sign",
    "mechanical_quick_gesture",
    "transparent_quick_gesture",
)
#: The ablations' suffix: the choice before the paper's "the duration of both was the same" was
#: read — the pointing gesture as quick as the skill's speed allows, the pose held 2 s (the tree's
#: ``point_gesture_s`` 0, ``point_hold_s`` 2).
QUICK_GESTURE = "_quick_gesture"
QUICK_GESTURE_BLACKBOARD = {"point_gesture_s": 0.0, "point_hold_s": 2.0}
#: The kinds of action Fig. 5 tells apart.
KINDS = ("mechanical", "certain", "uncertain")
#: The balls of the tree's scene (``coloured_balls``), which a teacher's sequence must name.
BALLS = ("ball_red", "ball_green", "ball_blue", "ball_yellow", "ball_purple")
RATE_HZ = 100.0  # the joystick's (the tree's joystick node reads at it)
BIN_S = 0.1

#: The protocol's settings (every one is written to ``figures.json``'s ``hyperparameters``).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"epochs": 12, "period_s": 0.05, "horizon_s": 16.0},
    "full": {"epochs": 20, "period_s": 0.05, "horizon_s": 16.0},
}


def blackboard_for(condition: str, settings: Mapping[str, Any]) -> dict[str, Any]:
    """The tree's blackboard values for ``condition``."""
    return {
        **dict(settings.get("blackboard") or {}),  # the protocol's own values of the tree's keys
        "condition": "mechanical" if condition.startswith("mechanical") else "transparent",
        **(QUICK_GESTURE_BLACKBOARD if condition.endswith(QUICK_GESTURE) else {}),
        "reward_window": "anticipatory" if condition.startswith("transparent_anticipatory") else "action",
        "reward_sign": condition == "transparent_anticipatory_sign",
    }


def _teacher(person: ParticipantFile) -> TdTeacher:
    teacher = person.open()
    if not isinstance(teacher, TdTeacher):
        raise UsageError(
            f"the transparency experiment needs td_teacher participants, got {type(teacher).__name__}"
        )
    check_sequence(teacher.profile, BALLS)
    return teacher


def _runner(tree: TreeSpec, blackboard: dict[str, Any], teacher: TdTeacher, period_s: float) -> Runner:
    return Runner(
        tree,
        world=scene_world(tree, "kinematic", period_s),
        blackboard=blackboard,
        provide={PARTICIPANT: teacher},
        time_limit_s=600.0,
    )


def greedy_accuracy(best: Sequence[str | None], sequence: Sequence[str]) -> float:
    """The share of steps whose one best option (a ball's colour) is the ball the teacher wants
    (None, a tie, counts as not learned).

    >>> greedy_accuracy(["red", "blue", None], ["ball_red", "ball_green", "ball_red"])
    0.3333333333333333
    """
    return sum(b is not None and f"ball_{b}" == want for b, want in zip(best, sequence, strict=True)) / len(
        sequence
    )


def epochs_to_highest(accuracies: Sequence[float]) -> int:
    """The first epoch (1-based) at which the accuracy reaches the highest it reaches.

    >>> epochs_to_highest([0.2, 0.6, 1.0, 0.8, 1.0, 1.0])
    3
    """
    return accuracies.index(max(accuracies)) + 1


def actions_of(
    result: EpisodeResult, decisions: Sequence[Decision], sequence: Sequence[str]
) -> list[dict[str, Any]]:
    """The epoch's actions: what the robot chose and showed, whether it was right (by the
    teacher's sequence), the reward, when its gaze, hesitation and pointing began (from the
    action's start), and the joystick readings."""
    rewards = result.record.get("joystick_rewards", [])
    skills = result.record.get("skills", [])
    out = []
    for k, (decision, reward) in enumerate(zip(decisions, rewards, strict=True)):
        t0, t1 = reward["t_start"], reward["t_end"]
        mine = [s for s in skills if t0 - 1e-9 <= s["t_start"] < t1 - 1e-9]  # not what follows it

        def onset(kind: str, mine: list[dict[str, Any]] = mine, t0: float = t0) -> float | None:
            starts = [s["t_start"] - t0 for s in mine if s["type"] == kind]
            return round(min(starts), 4) if starts else None

        arm = [v for v in (onset("hesitate"), onset("point")) if v is not None]
        gaze = onset("gaze")
        out.append(
            {
                "step": k,
                "ball": decision.option,
                "right": f"ball_{decision.option}" == sequence[k % len(sequence)],
                "movement": decision.info.get("movement"),
                "explored": decision.explored,
                "reward": reward["reward"],
                "gaze_s": gaze,
                "hesitate_s": onset("hesitate"),
                "point_s": onset("point"),
                "gaze_first": gaze is not None and bool(arm) and gaze < min(arm),
                "readings": reward["readings"],
            }
        )
    return out


def record_decisions(runner: Runner, into: list[Decision]) -> None:
    """Have the run's policy append every decision it makes to ``into`` (once its run started)."""
    policy = run_policies(runner)[POLICY].policy
    act = policy.act

    def recording(observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        decision = act(observation, options)
        into.append(decision)
        return decision

    policy.act = recording  # type: ignore[method-assign]


def session(
    person: ParticipantFile, condition: str, seed: int, settings: Mapping[str, Any]
) -> dict[str, Any]:
    """One session: ``epochs`` epochs of learning, then a frozen test epoch."""
    tree = load_tree(TREE)
    teacher = _teacher(person)
    sequence = teacher.profile.sequence
    spec = policy_variant(tree, POLICY, None, **dict(settings.get("td_expressive") or {}))
    runner = _runner(spec, blackboard_for(condition, settings), teacher, settings["period_s"])
    decisions: list[Decision] = []
    epochs: list[dict[str, Any]] = []

    def hook() -> None:
        record_decisions(runner, decisions)

    def go_on(result: EpisodeResult) -> bool:
        policy = run_policies(runner)[POLICY].policy
        mine, decisions[:] = list(decisions), []
        actions = actions_of(result, mine, sequence)
        best = policy.greedy()  # type: ignore[attr-defined]
        epochs.append(
            {
                "actions": actions,
                "executed_accuracy": sum(a["right"] for a in actions) / len(actions),
                "greedy": best,
                "greedy_accuracy": greedy_accuracy(best, sequence),
                "state": copy_state(policy.state()),
            }
        )
        return len(epochs) < settings["epochs"]

    drive(runner, seed, go_on, start=hook)
    given = list(teacher.flips)
    test = test_epoch(person, condition, seed, epochs[-1]["state"], settings)
    accuracies = [e["greedy_accuracy"] for e in epochs]
    for e in epochs:
        del e["state"]
    return {
        "person": person.name,
        "condition": condition,
        "seed": seed,
        "sequence": list(sequence),
        "epochs": epochs,
        "greedy_accuracy": accuracies,
        "epochs_to_highest_accuracy": epochs_to_highest(accuracies),
        "highest_accuracy": max(accuracies),
        "test_accuracy": test["accuracy"],
        "failed": test["accuracy"] < 1.0,
        "never_whole": max(accuracies) < 1.0,
        "wrong_feedback_given": sum(given) / len(given),
        "test": test["actions"],
    }


def test_epoch(
    person: ParticipantFile, condition: str, seed: int, state: Mapping[str, Any], settings: Mapping[str, Any]
) -> dict[str, Any]:
    """The test phase: one epoch with the policy frozen at ``state``, judged by the teacher's sequence."""
    tree = load_tree(TREE)
    teacher = _teacher(person)
    spec = policy_variant(tree, POLICY, None, **{**dict(settings.get("td_expressive") or {}), "frozen": True})
    runner = _runner(spec, blackboard_for(condition, settings), teacher, settings["period_s"])
    decisions: list[Decision] = []
    found: list[dict[str, Any]] = []

    def hook() -> None:
        run_policies(runner)[POLICY].policy.load(state)
        record_decisions(runner, decisions)

    def go_on(result: EpisodeResult) -> bool:
        found.extend(actions_of(result, decisions, teacher.profile.sequence))
        return False

    drive(runner, 50_000 + seed, go_on, start=hook)
    for a in found:
        del a["readings"]
    return {"accuracy": sum(a["right"] for a in found) / len(found), "actions": found}


def _order(seed: int) -> list[str]:
    """The conditions in the order of ``seed``'s sessions: a rotation (counterbalanced)."""
    k = seed % len(CONDITIONS)
    return list(CONDITIONS[k:] + CONDITIONS[:k])


# -- the experiment ------------------------------------------------------------------------------


def run(ctx: ExperimentRun) -> dict[str, Any]:
    """Run every teacher, seed and condition (a unit each) into ``ctx.out``; returns the figures."""
    setup, out = ctx.setup, ctx.out
    settings = SETTINGS[setup.mode]
    tree = load_tree(TREE)
    for person in setup.participants:  # a sequence of balls the scene lacks: refused before any run
        _teacher(person)
    units = [
        Unit(f"{person.name}-seed{s}-{condition}", session, (person, condition, s, settings), person.name, s)
        for person in setup.participants
        for s in setup.seeds
        for condition in _order(s)
    ]
    runs = ctx.run_units(units)
    people = [p.name for p in setup.participants]
    figures: dict[str, Any] = {
        "hyperparameters": {
            "protocol": {
                **settings,
                "joystick_rate_hz": RATE_HZ,
                "order": {s: _order(s) for s in setup.seeds},
            },
            "tree_blackboard": dict(tree.blackboard),
            "learner": policy_config(
                policy_variant(tree, POLICY, None, **dict(settings.get("td_expressive") or {})), POLICY
            ),
        },
        "paper": {
            "epochs_to_highest_accuracy": {"mechanical": [8.2, 3.5], "transparent": [9.2, 3.8]},
            "failed_sessions": {"mechanical": [6, 23], "transparent": [5, 23]},
        },
    }
    figures["epochs_to_highest_accuracy"] = _keyed(runs, people, lambda r: r["epochs_to_highest_accuracy"])
    figures["epochs_to_highest_accuracy_whole"] = _keyed(
        runs, people, lambda r: r["epochs_to_highest_accuracy"] if not r["never_whole"] else None
    )  # over the sessions that had the whole sequence at some epoch (issue 26: read two ways)
    figures["highest_accuracy"] = _keyed(runs, people, lambda r: r["highest_accuracy"])
    figures["test_accuracy"] = _keyed(runs, people, lambda r: r["test_accuracy"])
    figures["failed_sessions"] = _failed(runs, people, "failed")
    figures["never_whole_sequence"] = _failed(runs, people, "never_whole")
    figures["wrong_reward_rate"] = _keyed(runs, people, _wrong_rate)
    figures["wrong_feedback_given"] = _keyed(runs, people, lambda r: r["wrong_feedback_given"])
    figures["greedy_accuracy_by_epoch"] = {
        c: [
            stats([r["greedy_accuracy"][k] for r in runs if r["condition"] == c])
            for k in range(settings["epochs"])
        ]
        for c in CONDITIONS
    }
    actions = {
        c: [a for r in runs if r["condition"] == c for e in r["epochs"] for a in e["actions"]]
        for c in CONDITIONS
    }
    figures["anticipatory_gaze"] = {
        c: {
            kind: _share([a["gaze_first"] for a in acts if _kind(c, a) == kind])
            for kind in KINDS
            if any(_kind(c, a) == kind for a in acts)
        }
        for c, acts in actions.items()
    }
    figures["feedback_over_time"] = {
        c: _over_time(acts, c, settings["horizon_s"]) for c, acts in actions.items()
    }
    figures["feedback_onset_s"] = {c: _onsets(acts, c) for c, acts in actions.items()}
    figures["joystick_use"] = {c: _use(acts) for c, acts in actions.items()}
    figures["fig6_windows"] = {
        c: fig6(
            {
                p: [
                    a
                    for r in runs
                    if r["condition"] == c and r["person"] == p
                    for e in r["epochs"]
                    for a in e["actions"]
                ]
                for p in people
            },
            c,
        )
        for c in CONDITIONS
        if not c.startswith("mechanical")
    }  # per teacher: each one's mean over their sessions' actions, then over the teachers
    figures["sessions"] = [{k: v for k, v in r.items() if k != "epochs"} for r in runs]
    figures["figures"] = [
        "fig5_feedback.png",
        "fig5_feedback_anticipatory_window.png",
        "accuracy_by_epoch.png",
    ]
    _plot_fig5(out / "fig5_feedback.png", figures["feedback_over_time"], ("mechanical", "transparent"))
    _plot_fig5(
        out / "fig5_feedback_anticipatory_window.png",
        figures["feedback_over_time"],
        ("mechanical", "transparent_anticipatory_window"),
    )
    _plot_accuracy(out / "accuracy_by_epoch.png", figures["greedy_accuracy_by_epoch"])
    return figures


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures, one line per measure."""
    lines = []
    for name in ("epochs_to_highest_accuracy", "test_accuracy", "wrong_reward_rate"):
        cells = []
        for c in CONDITIONS:
            v = figures.get(name, {}).get(c)
            ok = v and v["mean"] is not None
            cells.append(f"{c} {v['mean']:.2f} ± {v['sd']:.2f}" if ok else f"{c} -")
        lines.append(f"  {name}: " + ", ".join(cells))
    failed = figures.get("failed_sessions", {})
    lines.append(
        "  failed_sessions: "
        + ", ".join(f"{c} {failed[c]['failed']}/{failed[c]['n']}" for c in CONDITIONS if c in failed)
    )
    return lines


# -- helpers -------------------------------------------------------------------------------------


def _kind(condition: str, action: Mapping[str, Any]) -> str:
    return "mechanical" if condition.startswith("mechanical") else str(action["movement"])


def _wrong_rate(run: Mapping[str, Any]) -> float:
    acts = [a for e in run["epochs"] for a in e["actions"]]
    wrong = sum(1 for a in acts if (a["reward"] > 0) != a["right"])
    return wrong / len(acts)


def _share(flags: Sequence[bool]) -> dict[str, Any]:
    return {"share": (sum(flags) / len(flags)) if flags else None, "n": len(flags)}


def _keyed(
    runs: Sequence[Mapping[str, Any]], people: Sequence[str], measure: Callable[[Mapping[str, Any]], Any]
) -> dict[str, Any]:
    """{condition: mean and sd over participants and seeds, per_participant: {name: {condition: ...}}}."""
    return keyed_stats(runs, people, measure, "condition", CONDITIONS)


def _failed(runs: Sequence[Mapping[str, Any]], people: Sequence[str], key: str) -> dict[str, Any]:
    def count(rs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
        flags = [1.0 if r[key] else 0.0 for r in rs]
        n = len(flags)
        share = sum(flags) / n if n else None
        return {"failed": int(sum(flags)), "n": n, "share": share, "mean": share, "sd": sd(flags)}

    out: dict[str, Any] = {c: count([r for r in runs if r["condition"] == c]) for c in CONDITIONS}
    out["per_participant"] = {
        name: {c: count([r for r in runs if r["condition"] == c and r["person"] == name]) for c in CONDITIONS}
        for name in people
    }
    return out


def _over_time(actions: Sequence[Mapping[str, Any]], condition: str, horizon_s: float) -> dict[str, Any]:
    """Fig. 5: per kind of action and right / wrong, the joystick's mean and sd in 0.1 s bins."""
    per = round(BIN_S * RATE_HZ)
    bins = round(horizon_s / BIN_S)
    out: dict[str, Any] = {}
    for kind in KINDS:
        mine = [a for a in actions if _kind(condition, a) == kind]
        if not mine:
            continue
        entry: dict[str, Any] = {
            "gaze_s": _mean([a["gaze_s"] for a in mine]),
            "hesitate_s": _mean([a["hesitate_s"] for a in mine]),
            "point_s": _mean([a["point_s"] for a in mine]),
        }
        for verdict, right in (("right", True), ("wrong", False)):
            series = [a["readings"] for a in mine if a["right"] == right]
            means, sds = [], []
            for b in range(bins):
                values = [v for s in series for v in s[b * per : (b + 1) * per]]
                means.append(round(float(np.mean(values)), 3) if values else None)
                sds.append(round(float(np.std(values)), 3) if values else None)
            entry[verdict] = {"mean": means, "sd": sds, "actions": len(series)}
        out[kind] = entry
    return out


#: Fig. 6 and Sec. V-B (papers/003 line 236): the mean feedback of the paper's 23 teachers in a
#: window of the action, and its sd over them: (kind, window, right/wrong) -> (mean, sd).
PAPER_FIG6: dict[tuple[str, str, str], tuple[float, float]] = {
    ("certain", "gaze", "right"): (6.81, 16.25),
    ("certain", "gaze", "wrong"): (0.65, 14.68),
    ("certain", "gaze_to_pointing", "wrong"): (-5.58, 26.6),  # "from second 2.5 to the second 3.5"
    ("uncertain", "hesitation", "right"): (-4.86, 17.9),
    ("uncertain", "hesitation", "wrong"): (-6.59, 28.62),
    ("uncertain", "gaze", "right"): (1.41, 35.2),
    ("uncertain", "gaze", "wrong"): (-21.24, 40.29),
    ("uncertain", "gaze_second_half", "right"): (4.69, 34.38),
}
PAPER_TEACHERS = 23


def windows_of(action: Mapping[str, Any]) -> dict[str, tuple[float, float]]:
    """The sub-actions of Fig. 6 of one action, as [start, end) in seconds from its start: the
    hesitation (uncertain), the gaze, its second half, a second either side of the pointing's
    start, and the pointing to the end.

    >>> a = {"hesitate_s": 0.0, "gaze_s": 5.0, "point_s": 7.0, "readings": [0.0] * 1200}
    >>> windows_of(a)["gaze_second_half"], windows_of(a)["pointing"]
    ((6.0, 7.0), (7.0, 12.0))
    """
    end = len(action["readings"]) / RATE_HZ
    gaze, point, hesitate = action.get("gaze_s"), action.get("point_s"), action.get("hesitate_s")
    out: dict[str, tuple[float, float]] = {}
    if point is not None:
        out["pointing"] = (point, end)
        out["gaze_to_pointing"] = (max(0.0, point - 0.5), min(end, point + 0.5))
    if gaze is not None and point is not None and gaze < point:
        out["gaze"] = (gaze, point)
        out["gaze_second_half"] = ((gaze + point) / 2, point)
    if hesitate is not None and gaze is not None and hesitate < gaze:
        out["hesitation"] = (hesitate, gaze)
    return out


def window_mean(action: Mapping[str, Any], window: str) -> float | None:
    """The mean joystick reading of ``action`` in its sub-action ``window`` (None: it has none)."""
    span = windows_of(action).get(window)
    if span is None:
        return None
    a, b = round(span[0] * RATE_HZ), round(span[1] * RATE_HZ)
    values = action["readings"][a:b]
    return float(np.mean(values)) if values else None


def fig6(groups: Mapping[str, Sequence[Mapping[str, Any]]], condition: str = "transparent") -> dict[str, Any]:
    """Fig. 6's window means measured: for every (kind, window, verdict) the paper reports, the
    mean of each group's (a teacher's, or a session's) mean over its actions, their sd over the
    groups, and the paper's mean, sd and standard error (sd / sqrt 23) beside it."""
    out: dict[str, Any] = {}
    for (kind, window, verdict), (mean, spread) in PAPER_FIG6.items():
        means = []
        for actions in groups.values():
            values = [
                window_mean(a, window)
                for a in actions
                if _kind(condition, a) == kind and a["right"] == (verdict == "right")
            ]
            known = [v for v in values if v is not None]
            if known:
                means.append(float(np.mean(known)))
        out[f"{kind}.{window}.{verdict}"] = {
            **(stats(means) if means else {"mean": None, "sd": None, "n": 0}),
            "paper": {"mean": mean, "sd": spread, "se": spread / PAPER_TEACHERS**0.5},
        }
    return out


def cue_segments(seen: Sequence[tuple[float, Mapping[str, Any]]]) -> dict[str, Any]:
    """What a teacher saw of one action, compactly: the step, the first reading's time, the
    number of readings (at :data:`RATE_HZ`), and each cue's runs as ``[kind, ball, first, last]``
    (reading indices; ``seen`` is the action's ``(t, {"step", "gaze", "pointing", "hand"})``).

    >>> seen = [(0.0, {"step": 2, "gaze": None}), (0.01, {"step": 2, "gaze": "ball_red"}),
    ...         (0.02, {"step": 2, "gaze": "ball_red"})]
    >>> cue_segments(seen)
    {'step': 2, 't0': 0.0, 'n': 3, 'runs': [['gaze', 'ball_red', 1, 2]]}
    """
    runs: list[list[Any]] = []
    for k, (_, cues) in enumerate(seen):
        for kind in ("gaze", "pointing", "hand"):
            ball = cues.get(kind)
            if not isinstance(ball, str):
                continue
            run = next((r for r in reversed(runs) if r[0] == kind), None)
            if run is not None and run[1] == ball and run[3] == k - 1:
                run[3] = k
            else:
                runs.append([kind, ball, k, k])
    return {"step": seen[0][1].get("step"), "t0": seen[0][0], "n": len(seen), "runs": runs}


def replay(profile: TdTeacherProfile, actions: Sequence[Mapping[str, Any]], seed: int) -> list[list[float]]:
    """The readings a teacher of ``profile`` gives to recorded ``actions`` (each with ``cues``, from
    :func:`cue_segments`), in turn, the stick carried from one to the next; the robot is not run."""
    teacher = TdTeacher(profile)
    teacher.reset(seed)
    out = []
    for action in actions:
        cues = action["cues"]
        teacher.joystick_begin(cues["t0"])
        readings = []
        for k in range(cues["n"]):
            seen: dict[str, Any] = {"step": cues["step"], "gaze": None, "pointing": None, "hand": None}
            for kind, ball, first, last in cues["runs"]:
                if first <= k <= last:
                    seen[kind] = ball
            readings.append(teacher.joystick(seen, cues["t0"] + k / RATE_HZ))
        out.append(readings)
    return out


def _mean(values: Sequence[float | None]) -> float | None:
    known = [v for v in values if v is not None]
    return round(float(np.mean(known)), 3) if known else None


def _onsets(actions: Sequence[Mapping[str, Any]], condition: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind in KINDS:
        times = []
        for a in actions:
            if _kind(condition, a) != kind or a["point_s"] is None:
                continue
            first = next((k for k, v in enumerate(a["readings"]) if abs(v) >= 50.0), None)
            if first is not None:
                times.append(first / RATE_HZ - a["point_s"])
        if times:
            out[kind] = stats(times)
    return out


def _use(actions: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    right = np.array([v for a in actions if a["right"] for v in a["readings"]])
    wrong = np.array([v for a in actions if not a["right"] for v in a["readings"]])

    def share(values: np.ndarray, low: float, high: float) -> float | None:
        return float(np.mean((values >= low) & (values <= high))) if values.size else None

    return {
        "right_0_25": share(right, 0.0, 25.0),
        "right_75_100": share(right, 75.0, 100.0),
        "wrong_-25_0": share(wrong, -25.0, 0.0),
        "wrong_-100_-75": share(wrong, -100.0, -75.0),
    }


def _plot_fig5(path: Path, over_time: Mapping[str, Any], conditions: tuple[str, str]) -> None:
    fig, axes = figure(13.0, 3.6, ncols=3)
    panels = [(conditions[0], "mechanical"), (conditions[1], "certain"), (conditions[1], "uncertain")]
    for ax, (condition, kind) in zip(axes, panels, strict=True):
        entry = over_time.get(condition, {}).get(kind)
        ax.set_title(f"{condition}: {kind}" if kind != "mechanical" else "mechanical")
        ax.set_xlabel("time from the action's start (s)")
        ax.set_ylim(-100, 100)
        if entry is None:
            continue
        for verdict, colour in (("right", "tab:blue"), ("wrong", "tab:red")):
            means = entry[verdict]["mean"]
            xs = [k * BIN_S for k, m in enumerate(means) if m is not None]
            ms = np.array([m for m in means if m is not None])
            ss = np.array([s for s, m in zip(entry[verdict]["sd"], means, strict=True) if m is not None])
            if xs:
                ax.plot(xs, ms, color=colour, label=f"{verdict} (n = {entry[verdict]['actions']} actions)")
                ax.fill_between(
                    xs, np.clip(ms - ss, -100, 100), np.clip(ms + ss, -100, 100), color=colour, alpha=0.12
                )
        for key, style in (("hesitate_s", ":"), ("gaze_s", "-."), ("point_s", "--")):
            if entry.get(key) is not None and (kind != "mechanical" or key == "point_s"):
                label = f"{key.removesuffix('_s')} starts (mean)"
                ax.axvline(entry[key], color="grey", linestyle=style, linewidth=0.8, label=label)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.legend(loc="lower right", fontsize=7)
    axes[0].set_ylabel("joystick feedback (-100 to 100)")
    save_figure(
        fig,
        path,
        f"Fig. 5. Shaded: ± 1 sd over the actions, clipped to the joystick's range; bins of {BIN_S:g} s",
    )


def _plot_accuracy(path: Path, by_epoch: Mapping[str, Any]) -> None:
    fig, ax = figure(7.0, 4.0)
    for condition, points in by_epoch.items():
        xs = np.arange(1, len(points) + 1)
        ms = np.array([p["mean"] for p in points])
        ss = np.array([p["sd"] for p in points])
        ax.plot(xs, ms, marker="o", label=condition)
        ax.fill_between(xs, np.clip(ms - ss, 0, 1), np.clip(ms + ss, 0, 1), alpha=0.12)
    n = next(iter(by_epoch.values()))[0]["n"] if by_epoch else 0
    ax.set_xlabel("epoch (one pass of the task)")
    ax.set_ylabel("greedy accuracy (share of the teacher's sequence)")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("Accuracy by epoch (the measure behind Table II's epochs to the highest accuracy)")
    ax.legend(loc="lower right")
    save_figure(
        fig, path, f"n = {n} sessions (teachers x seeds) per condition; shaded: ± 1 sd, clipped to [0, 1]"
    )
