"""The transparency experiment's task in the tree (:mod:`hrc.orchestrator.experiments.transparency`
runs its sessions with it): the shipped tree's names and balls, the blackboard of each condition
(:func:`blackboard_for`), the simulated teacher (:func:`_teacher`) and the runner
(:func:`_runner`), and what an epoch did: its actions (:func:`actions_of`, from the decisions
:func:`record_decisions` keeps) judged by the teacher's sequence (:func:`greedy_accuracy`,
:func:`epochs_to_highest`)::

    runner = _runner(load_tree(TREE), blackboard_for("transparent", {}), teacher, 0.05)
    decisions = []
    drive(runner, 0, lambda result: False, start=lambda: record_decisions(runner, decisions))
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hrc.errors import UsageError
from hrc.orchestrator.experiments import ParticipantFile, scene_world
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.hri.td_teacher import TdTeacher, check_sequence
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.policies.policy import Decision

TREE = "pointing_sequence"
POLICY = "pointer"  # the tree's choose policy
#: The ablations' suffix: the choice before the paper's "the duration of both was the same" was
#: read — the pointing gesture as quick as the skill's speed allows, the pose held 2 s (the tree's
#: ``point_gesture_s`` 0, ``point_hold_s`` 2).
QUICK_GESTURE = "_quick_gesture"
QUICK_GESTURE_BLACKBOARD = {"point_gesture_s": 0.0, "point_hold_s": 2.0}
#: The balls of the tree's scene (``coloured_balls``), which a teacher's sequence must name.
BALLS = ("ball_red", "ball_green", "ball_blue", "ball_yellow", "ball_purple")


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
