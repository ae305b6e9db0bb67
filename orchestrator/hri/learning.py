"""Where learning meets the tree: ``choose`` lets a policy pick a branch, ``reward`` tells it how
that went.

::

    policies:
      adjust: {kind: erao, layer: high}
    root:
      sequence:
        - choose:
            policy: adjust
            observe: {emotion: "{emotion}"}       # the observation, read from blackboard keys
            children:                              # the options: the branches, by name
              - sequence: {name: speed, children: [...]}
              - sequence: {name: drop_off, children: [...]}
        - reward: {value: "{reward}"}              # to every decision awaiting one

Nested ``choose`` nodes express a hierarchy: a ``reward`` delivers the same signal to the pending
decision of each policy, and each learner turns it into its own update (ERAO's higher layer
weights it by its choice balance). Decisions and rewards go to the event log; the report counts
them per policy and episode.
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status

from hrc.errors import Location, shown

from ..node import Context, Node, PortError
from ..ports import Input, Key, KeyMap, Port
from ..registry import BuildArgs, NodeType
from ..section import Reporter
from ..spec import NodeSpec, TreeSpec
from ..tree_node import TreeNode
from .policyset import POLICIES, PolicySlot, ask_policy, check_policy_named


def _observe(context: Context, keys: dict[str, str]) -> dict:
    data = context.blackboard.data
    return {name: data.get(key) for name, key in keys.items()}


def _slots(context: Context) -> dict[str, PolicySlot]:
    return context.get(POLICIES) or {}


class Choose(TreeNode, py_trees.composites.Composite):
    """Ask a policy which child to run (by the children's names), then run only that child."""

    def __init__(self, name: str, children: list, context: Context, policy: str, observe: dict, decision):
        super().__init__(name, children)
        self.context = context
        self.policy_name = policy
        self.observe = observe
        self.decision_key = decision
        self.options = tuple(child.name for child in children)
        self.chosen: py_trees.behaviour.Behaviour | None = None
        slot = _slots(context).get(policy)
        if slot is not None:  # what a `demonstrate` node of the same policy shows it
            slot.options = self.options

    def initialise(self) -> None:
        """The policy decides which child runs this time."""
        slot = _slots(self.context).get(self.policy_name)
        if slot is None:
            raise PortError(f"{self.path}: no policy '{self.policy_name}' in this run")
        observation = _observe(self.context, self.observe)
        options = self.options

        def asked() -> str:  # made only for the message of a policy that raised
            return f"the observation {shown(repr(observation), 200)} (options {', '.join(options)})"

        decision = ask_policy(self, slot, asked, slot.policy.act, observation, options)
        if decision.option not in self.options:
            raise PortError(f"{self.path}: policy '{self.policy_name}' chose {decision.option!r}")
        slot.pending, slot.pending_path, slot.last_decision = decision, self.path, decision
        slot.decisions += 1
        self.context.emit(
            {"event": "decision", "policy": self.policy_name, "path": self.path, **decision.describe()}
        )
        if self.decision_key is not None:
            self.context.blackboard.data[self.decision_key] = decision.option
        self.chosen = self.children[self.options.index(decision.option)]
        self.current_child = self.chosen
        self.feedback_message = f"{self.policy_name} chose {decision.option}"

    # A py_trees Composite implements tick (it is abstract there; Sequence and Selector implement
    # theirs): this one ticks only the chosen child, after initialise() has chosen it.
    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            self.initialise()
        assert self.chosen is not None
        yield from self.chosen.tick()
        status = self.chosen.status
        if status != Status.RUNNING:
            self.stop(status)
        self.status = status
        yield self


def _check_choose(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
    """A ``choose`` names a declared policy, and its branches are told apart by their names."""
    check_policy_named(spec.params.get("policy"), spec.param_locs.get("policy", spec.loc), tree, report)
    seen: dict[str, Location] = {}
    for child in spec.children:
        if child.label in seen:
            report.error(
                child.loc,
                f"two branches of 'choose' are both called '{child.label}'",
                "the branch names are the options the policy chooses among: give each a 'name'",
            )
        seen[child.label] = child.loc


def _choose(args: BuildArgs) -> TreeNode:
    return Choose(
        args.name,
        args.children,
        args.context,
        args.literal("policy"),
        args.literal("observe"),
        args.keys["decision"],
    )


#: The ``choose`` node type (registered through the ``hrc_orchestrator.nodes`` entry points).
CHOOSE = NodeType(
    "choose",
    "composite",
    (
        Input("policy", str, doc="the policy that chooses (declared under 'policies:')", static=True),
        Input(
            "observe", KeyMap, {}, "the observation: names mapped to the blackboard keys they are read from"
        ),
        Port(
            "decision",
            Key,
            None,
            "the key that receives the name of the chosen branch",
            "out",
            child_names=True,
        ),
    ),
    "Let a policy choose which child branch runs (the options are the children's names).",
    _choose,
    check_tree=_check_choose,
)


class Reward(Node):
    """Deliver a reward to the decisions awaiting one (of ``policies``, or of every policy).

    The reward is ``value``, or the entry of ``table`` for the current ``signal`` (a participant's
    emotion, say): ``reward: {signal: "{emotion}", table: {happiness: 1, neutral: 0, anger: -1}}``.
    """

    type_name = "reward"
    ports = (
        Input("value", float, 0.0, "the reward (a number or a {key}); unused when 'signal' is given"),
        Input("signal", object, None, "a signal to turn into the reward through 'table' (e.g. an emotion)"),
        Input("table", dict, {}, "reward of each value of 'signal', e.g. {happiness: 1, anger: -1}"),
        Input(
            "policies", list, [], "the policies to reward (empty: every policy with a decision awaiting one)"
        ),
        Input("observe", KeyMap, {}, "the observation after the decision (names to keys), for the update"),
        Input(
            "final",
            bool,
            False,
            "true: the decision ended the episode, so there is no next observation (no bootstrap)",
        ),
    )

    def update(self) -> Status:
        signal = self.input("signal")
        if signal is not None:
            table = self.input("table")
            if signal not in table:
                raise PortError(f"{self.path}: the table has no reward for signal {signal!r}")
            reward = float(table[signal])
        else:
            reward = float(self.input("value"))
        slots = _slots(self.context)
        names = self.input("policies") or list(slots)
        observe = self.input("observe") if not self.input("final") else {}
        next_observation = _observe(self.context, observe) if observe else None
        delivered = []
        for name in names:
            slot = slots.get(name)
            if slot is None:
                raise PortError(f"{self.path}: no policy '{name}' in this run")
            if slot.pending is None:
                continue
            asked = f"the reward {reward!r}"
            info = ask_policy(self, slot, asked, slot.policy.learn, slot.pending, reward, next_observation)
            slot.rewards.append(reward)
            slot.last_update = dict(info or {})
            self.context.emit(
                {
                    "event": "reward",
                    "policy": name,
                    "decision_path": slot.pending_path,
                    "option": slot.pending.option,
                    "reward": reward,
                    **(info or {}),
                }
            )
            slot.pending = None
            delivered.append(name)
        self.feedback_message = f"reward {reward:g} to {', '.join(delivered) or 'no pending decision'}"
        return Status.SUCCESS
