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

The experiment is this module (its conditions and settings, a session, ``run`` and ``summary``)
and three beside it, whose names it re-exports:
:mod:`~hrc.orchestrator.experiments.transparency_task` (the tree, the teacher, an epoch's actions
judged), :mod:`~hrc.orchestrator.experiments.transparency_feedback` (what the joystick said, the
paper's Fig. 6) and :mod:`~hrc.orchestrator.experiments.transparency_plots`. From Python::

    from hrc.orchestrator.experiments import run_experiment
    figures = run_experiment("transparency", Path("out"), quick=True)
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

from hrc.orchestrator.experiments import (
    ParticipantFile,
    copy_state,
    drive,
    keyed_stats,
    policy_config,
    policy_variant,
    sd,
    stats,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.runner import EpisodeResult
from hrc.orchestrator.treefile import load_tree
from hrc.policies.policy import Decision

from .transparency_feedback import (
    BIN_S,
    KINDS,
    PAPER_FIG6,
    PAPER_TEACHERS,
    RATE_HZ,
    _kind,
    _onsets,
    _over_time,
    _use,
    _wrong_rate,
    cue_segments,
    fig6,
    replay,
    window_mean,
    windows_of,
)
from .transparency_plots import _plot_accuracy, _plot_fig5
from .transparency_task import (
    BALLS,
    POLICY,
    QUICK_GESTURE,
    QUICK_GESTURE_BLACKBOARD,
    TREE,
    _runner,
    _teacher,
    actions_of,
    blackboard_for,
    epochs_to_highest,
    greedy_accuracy,
    record_decisions,
)

__all__ = [
    "BALLS",
    "BIN_S",
    "CONDITIONS",
    "KINDS",
    "MODEL",
    "PAPER_FIG6",
    "PAPER_TEACHERS",
    "POLICY",
    "PROFILES",
    "QUICK_GESTURE",
    "QUICK_GESTURE_BLACKBOARD",
    "RATE_HZ",
    "SEEDS",
    "SETTINGS",
    "TREE",
    "actions_of",
    "blackboard_for",
    "cue_segments",
    "epochs_to_highest",
    "fig6",
    "greedy_accuracy",
    "record_decisions",
    "replay",
    "run",
    "session",
    "summary",
    "test_epoch",
    "window_mean",
    "windows_of",
]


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


#: The protocol's settings (every one is written to ``figures.json``'s ``hyperparameters``).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"epochs": 12, "period_s": 0.05, "horizon_s": 16.0},
    "full": {"epochs": 20, "period_s": 0.05, "horizon_s": 16.0},
}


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


#: The worked examples of the measures beside this module, run with its own by ``doctest.testmod``.
__test__ = {f.__name__: f for f in (greedy_accuracy, epochs_to_highest, windows_of, cue_segments)}
