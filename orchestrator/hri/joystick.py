"""The teacher's joystick (paper 003): feedback in [-100, 100] read at 100 Hz during each robot
action, the reward computed from it, and the expression a learner's TD error calls for.

``joystick`` runs its child (the robot's action) and reads the participant's joystick at
``rate_hz`` from the moment the child starts until it ends, given what the person sees of the
robot (``sees``: names mapped to blackboard keys, read each tick); the samples ``[t, value]`` go
to ``samples``. ``joystick_reward`` turns them into the reward: Eq. 10, the mean over the whole
action, or the window the paper's discussion proposes (Sec. VI-B). ``expression`` writes what
the last decision and the last update of a policy (``td_expressive``) call for::

    - choose:
        policy: pointer
        observe: {step: "{step}"}
        children: [...]                 # each branch: expression -> joystick -> the action
    - joystick_reward: {samples: "{feedback}", window: anticipatory, signal_at: "{signal_at}", reward: r}
    - reward: {value: "{r}", observe: {step: "{next_step}"}}
    - expression: {policy: pointer, face: face}
    - face: {expression: "{face}", hold_s: 3.0}

Eq. 10, as written (``D_a`` the action's duration in hundredths of a second, ``f_t`` the t-th
reading)::

    r = (1 / D_a) * sum_{t=0}^{D_a} f_t

read as the mean of the readings in the window (there are D_a + 1 of them from t = 0 to D_a;
dividing their sum by D_a instead of D_a + 1 changes r by under 1 % for a 1 s action, and the
mean is what the text says it is: "an average of the feedback recorded during the entire action
duration"). The proposed window: "start reading the feedback from the moment the anticipatory
signals start, taking the maximum value registered in the time window starting from the
anticipatory signal and ending at the time half the action is executed", and "approximate the
reward received depending on its sign". Our reading: the action after the signal is what is
half executed (``[signal_at, signal_at + (end - signal_at) / 2]``), so that the window is never
empty; "the maximum" is the reading of the largest magnitude, with its sign (for a wrong action
the strongest negative reading, not the one nearest +100); with ``sign: true`` the reward is
its sign (+1, -1, or 0 when every reading is 0). ``scale`` turns joystick units into reward units
(0.01: full scale is 1, so the TD errors stay within Table I's [-2, 2]).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Context, Node, PortError
from ..ports import Input, KeyMap, Output
from ..registry import BuildArgs, NodeType
from ..section import Reporter
from ..spec import NodeSpec, TreeSpec
from ..tree_node import TreeNode
from .participant_nodes import participant_of
from .policyset import POLICIES, check_policy_named

WINDOWS = ("action", "anticipatory")


def eq10_reward(samples: Sequence[Sequence[float]]) -> float:
    """Eq. 10: the mean of the joystick readings ``[t, f_t]`` over the action; 0 when there are none.

    >>> eq10_reward([[0.0, 0.0], [0.01, 50.0], [0.02, 100.0], [0.03, 100.0]])
    62.5
    """
    return float(np.mean([f for _, f in samples])) if samples else 0.0


def anticipatory_reward(
    samples: Sequence[Sequence[float]], signal_at: float | None, sign: bool = False
) -> float:
    """The window of Sec. VI-B: the reading of the largest magnitude from the anticipatory signal
    (``signal_at``; the first reading when None) to half-way from it to the last reading; its sign
    when ``sign``.

    >>> s = [[0.0, -30.0], [1.0, 0.0], [2.0, 80.0], [3.0, 100.0], [4.0, 0.0], [5.0, -100.0]]
    >>> anticipatory_reward(s, 1.0), anticipatory_reward(s, 1.0, sign=True)   # window [1, 3]
    (100.0, 1.0)
    >>> anticipatory_reward(s, None)      # window [0, 2.5]: -30 and 80, 80 is the larger
    80.0
    """
    if not samples:
        return 0.0
    first, last = float(samples[0][0]), float(samples[-1][0])
    begin = first if signal_at is None else float(signal_at)
    end = begin + max(0.0, last - begin) / 2.0
    window = [f for t, f in samples if begin - 1e-9 <= t <= end + 1e-9]
    if not window:
        return 0.0
    peak = float(window[int(np.argmax(np.abs(window)))])
    return float(np.sign(peak)) if sign else peak


class Joystick(TreeNode, py_trees.decorators.Decorator):
    """Run the child and read the participant's joystick at ``rate_hz`` while it runs."""

    def __init__(
        self, name: str, child: TreeNode, context: Context, sees: dict[str, str], rate: float, out: str | None
    ):
        super().__init__(name=name, child=child)
        self.context = context
        self.sees, self.period, self.out = sees, 1.0 / rate, out
        self.samples: list[list[float]] = []
        self.start = 0.0

    def initialise(self) -> None:
        now = self.context.now()
        participant_of(self).joystick_begin(now)
        self.samples, self.start = [], now  # read after the child's first tick: what it shows now

    def _read(self) -> None:
        data = self.context.blackboard.data
        seen = {name: data.get(key) for name, key in self.sees.items()}
        person = participant_of(self)
        now = self.context.now()
        while (t := self.start + len(self.samples) * self.period) <= now + 1e-9:  # no drift
            value = float(person.joystick(seen, t))
            if not -100.0 <= value <= 100.0:
                raise PortError(f"{self.path}: the joystick read {value!r}, outside [-100, 100]")
            self.samples.append([round(t, 6), value])
        if self.out is not None:
            data[self.out] = self.samples

    def update(self) -> Status:
        self._read()
        return self.decorated.status


def _joystick(args: BuildArgs) -> TreeNode:
    sees = args.literal("sees") or {}
    return Joystick(
        args.name,
        args.children[0],
        args.context,
        dict(sees),
        float(args.literal("rate_hz")),
        args.keys["samples"],
    )


#: The ``joystick`` decorator (registered through the ``hrc_orchestrator.nodes`` entry points).
JOYSTICK = NodeType(
    "joystick",
    "decorator",
    (
        Input("sees", KeyMap, {}, "what the person sees of the robot: names mapped to blackboard keys"),
        Input(
            "rate_hz",
            float,
            100.0,
            "how often the joystick is read (the paper's 100 Hz)",
            minimum=1.0,
            static=True,
        ),
        Output("samples", "the key that receives the readings, a list of [t, value]"),
    ),
    "Run the child (a robot action) and read the participant's joystick while it runs.",
    _joystick,
)


class JoystickReward(Node):
    """The reward of an action from its joystick readings: Eq. 10 (``window: action``) or the
    proposed window from the anticipatory signal (``window: anticipatory``), times ``scale``.

    The episode's record keeps each one (``joystick_rewards``: the window, the reward and the
    readings), for the experiments' plots of the feedback over time."""

    type_name = "joystick_reward"
    ports = (
        Input("samples", list, doc="the readings, a list of [t, value] (a joystick node's samples)"),
        Input(
            "window",
            str,
            "action",
            "action: Eq. 10's mean; anticipatory: the proposed window",
            choices=WINDOWS,
        ),
        Input("signal_at", object, None, "when the anticipatory signal began (s; null: when the action did)"),
        Input("sign", bool, False, "with window anticipatory: the reward is the sign of the peak"),
        Input("scale", float, 0.01, "reward per joystick unit (0.01: full scale is 1)", minimum=0.0),
        Output("reward", "the key that receives the reward"),
    )

    def update(self) -> Status:
        samples, window, signal_at = self.input("samples"), self.input("window"), self.input("signal_at")
        if window not in WINDOWS:
            return self.fail(FailureReason.FAILED, f"window {window!r}: expected one of {', '.join(WINDOWS)}")
        if signal_at is not None and not isinstance(signal_at, int | float):
            return self.fail(FailureReason.FAILED, f"signal_at {signal_at!r} is not a time in seconds")
        if window == "action":
            reward = eq10_reward(samples) * self.input("scale")  # Eq. 10
        elif self.input("sign"):
            reward = anticipatory_reward(samples, signal_at, sign=True)
        else:
            reward = anticipatory_reward(samples, signal_at) * self.input("scale")
        self.output("reward", round(reward, 9))
        t0 = samples[0][0] if samples else self.now
        self.context.record.setdefault("joystick_rewards", []).append(
            {
                "t_start": t0,
                "t_end": samples[-1][0] if samples else self.now,
                "signal_at": signal_at,
                "window": window,
                "reward": round(reward, 9),
                "readings": [round(float(f), 3) for _, f in samples],  # at rate_hz from t_start
            }
        )
        self.feedback_message = f"reward {reward:.3f} from {len(samples)} readings ({window})"
        return Status.SUCCESS


class Expression(Node):
    """What a policy's TD error calls for (``td_expressive``): the movement and gaze of its last
    decision (certain / uncertain, anticipatory / none) and the face of its last update (Table I;
    neutral before the first)."""

    type_name = "expression"
    ports = (
        Input(
            "policy", str, doc="the policy whose expression it is (declared under 'policies:')", static=True
        ),
        Output("movement", "the key that receives 'certain' or 'uncertain'"),
        Output("gaze", "the key that receives 'anticipatory' or 'none'"),
        Output("face", "the key that receives the face of the last update's TD error"),
        Output("td", "the key that receives the last update's TD error (null: none yet)"),
    )

    def update(self) -> Status:
        name = self.input("policy")
        slot = (self.context.get(POLICIES) or {}).get(name)
        if slot is None:
            raise PortError(f"{self.path}: no policy '{name}' in this run")
        info: dict[str, Any] = slot.last_decision.info if slot.last_decision is not None else {}
        if self.key("movement") or self.key("gaze"):
            if "movement" not in info:
                raise PortError(
                    f"{self.path}: the decisions of policy '{name}' ({slot.policy.kind}) carry no "
                    "expression; a td_expressive policy's do (and a choose of it must come first)"
                )
            self.output("movement", info["movement"])
            self.output("gaze", info["gaze"])
        self.output("face", slot.last_update.get("face", "neutral"))
        self.output("td", slot.last_update.get("td"))
        return Status.SUCCESS

    @staticmethod
    def check_tree(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
        check_policy_named(spec.params.get("policy"), spec.param_locs.get("policy", spec.loc), tree, report)
