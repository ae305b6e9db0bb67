"""``recover``: a step of the task that handles its deviations the way the user taught (eIRL).

The eIRL paper (papers/002, Fig. 3) assumes the task's optimal sequence is known; when a step of
it fails with a *deviation*, the robot proposes the handling actions feasible now, asks the user
which one when it does not know yet, executes it, and learns from the user's like or dislike::

    knowledge:
      relations:                          # <Agent, Property, Target>, in the optimal order
        - [person, pick_place, base]
        - [robot, pick_place, heater]
        - [robot, pick_place, tray]
      places: {base: place_box, heater: place_heater, tray: place_tray}
    policies:
      deviations: {kind: eirl}
    root:
      sequence:
        - recover:
            step: heater
            policy: deviations
            child: {pick_place: {part: heater, place: place_heater}}

How one run of the node goes (the line numbers are Fig. 3's):

- The step is done already (its target rests on its place): SUCCESS at once (the known state).
- Otherwise the child runs (line 5). SUCCESS with the target on its place: SUCCESS. A failure
  whose reason is not a deviation (``deviations`` port) is the node's failure.
- A deviation (line 10): the proposals are the handling actions feasible now. Which exist comes
  from the knowledge's triples; whether each is feasible, from the world (never from the
  failure's reason alone): ``retry`` when the step's own part is still in the workspace
  (``part_present``) and the pick skill's ``reachable`` query says the robot can grasp it from
  where the arm is; ``<property> <target>`` for every other robot relation whose target is not
  on its place yet, is present and reachable; and ``giveup`` (home, the task ends), always. A
  slipped grasp leaves the part there and reachable: retry is proposed; a part moved out of
  reach or taken away is not retried. The policy looks up the one deviation Q-vector of the
  pair (state, step) (lines 11-13); while the whole vector holds zeros the participant chooses
  (lines 14-15), otherwise the best proposed action is taken (line 17).
- The action runs; ``retry`` runs the child again, ``<property> <target>`` the file's subtree
  (or node type) of that property with ``part`` and ``place``, ``giveup`` the ``home`` node. If
  it fails or does not reach its expected state (line 18), it is dropped from the proposals and
  the node proposes again (line 14).
- The participant likes or dislikes what was done (line 19); the policy updates the vector
  (lines 20-28). Then: after ``retry`` the step is done: SUCCESS; after ``giveup``: FAILURE with
  reason ``gave_up``; after another step, the child runs again from the new known state.

Every deviation goes to the event log (``deviation``, ``decision``, ``handling``, ``reward``) and
to the report's ``deviations`` list: step, deviation, state, the action, whether the user was
asked, liked or not, and the handling time in simulated seconds (from the deviation to the end
of the liked or disliked handling, including the questions); ``decisions`` lists every action
tried (its proposals, the vector's values, asked or not, reached or not) and ``after_failure``
says that the action the vector now holds was taught after another had failed (line 18), so
that such a teaching is counted, never silent.
"""

from __future__ import annotations

from collections.abc import Generator, Iterator
from typing import Any, Protocol, runtime_checkable

import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason, did_you_mean
from hrc.policies.policy import Decision

from ..node import Context, PortError
from ..ports import Input, Output
from ..registry import BuildArgs, NodeType
from ..section import Reporter
from ..spec import NodeSpec, TreeSpec
from ..tree_node import TreeNode
from .knowledge import KNOWLEDGE, Knowledge, knowledge_of
from .participant import PARTICIPANT
from .policyset import POLICIES, ask_policy, check_policy_named


@runtime_checkable
class Teachable(Protocol):
    """What ``recover`` asks of its policy besides :class:`~hrc.policies.Policy`'s ``act`` and
    ``learn`` (``kind: eirl`` has it): take the user's card, and turn a like into a reward."""

    def told(self, decision: Decision, option: str) -> Decision:
        """The decision once the user chose ``option`` (Fig. 3, line 15)."""
        ...

    def feedback_reward(self, liked: bool) -> float:
        """The reward of a like (True) or dislike (lines 23-28)."""
        ...


#: Failure reasons of the skills that are deviations of the task (not bugs of the tree).
DEVIATIONS = ["unreachable", "object_missing", "grasp_missed", "grasp_lost"]
RETRY, GIVE_UP = "retry", "giveup"
_TICK = object()  # the script waits for the next tick


def failure_reason(behaviour: py_trees.behaviour.Behaviour) -> str | None:
    """The reason of the innermost failed node under ``behaviour`` (a skill's reason)."""
    found = None
    for node in behaviour.iterate():  # depth first: children before their parents
        if node.status == Status.FAILURE and isinstance(node, TreeNode) and node.reason:
            found = found or node.reason
    return found


class Recover(TreeNode, py_trees.composites.Composite):
    """Run a step of the task; handle its deviations as eIRL does (see the module docstring)."""

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        context: Context,
        step: str,
        policy: str,
        deviations: list[str],
        home: str,
        handling_key: str | None,
    ):
        super().__init__(name, [child])
        self.context = context
        self.step_name = step
        self.policy_name = policy
        self.deviations = list(deviations)
        self.home = home
        self.handling_key = handling_key
        self._handlers: dict[str, TreeNode] = {}
        self._script: Generator[Any, Any, Status] | None = None
        self._active: Any = None

    # -- ticking the script ---------------------------------------------------------------------
    # A py_trees Composite implements tick (it is abstract there): this one runs the script, which
    # says which node to tick next (the step, or a handling action), or to wait for the next tick.
    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            self.reason = None
            self._script = self._run()
            self._active = self._resume(None)  # the first send(None) starts the script
        elif self._active is _TICK:  # the script waited for this tick
            self._active = self._resume(None)
        while True:
            active = self._active
            if isinstance(active, Status):  # the script has finished
                self.stop(active)
                yield self
                return
            if active is _TICK:
                self.status = Status.RUNNING
                yield self
                return
            self.current_child = active
            yield from active.tick()
            if active.status == Status.RUNNING:
                self.status = Status.RUNNING
                yield self
                return
            self._active = self._resume(active.status)

    def _resume(self, value: Any) -> Any:
        assert self._script is not None  # tick() starts it
        try:
            return self._script.send(value)
        except StopIteration as done:
            return done.value
        except Exception as error:  # the script's own error (a policy's, say): this node's
            self.report_error(error)
            raise

    def terminate(self, new_status: Status) -> None:
        # the handlers are not children of the composite: a halt stops a running one here
        for handler in self._handlers.values():
            if handler.status == Status.RUNNING:
                handler.stop(Status.INVALID)
        if new_status == Status.INVALID and self._script is not None:
            self._script.close()

    # -- the world, as the task's knowledge sees it ---------------------------------------------
    @property
    def world(self) -> Any:
        return self.context.world

    @property
    def knowledge(self) -> Knowledge:
        return self.context.get(KNOWLEDGE) or Knowledge()

    def _place(self, target: str) -> str:
        return self.knowledge.places[target]

    def done(self, target: str) -> bool:
        """The relation of ``target`` is satisfied: the target rests on its place."""
        return bool(self.world.on_place(target, self._place(target)))

    def state(self) -> list[str]:
        """The known state s_t: the targets of the relations done, in the task's order."""
        return [r.target for r in self.knowledge.relations if self.done(r.target)]

    def feasible(self, target: str) -> bool:
        """The robot can pick ``target`` now: the world shows it in the workspace
        (``part_present``: not taken away) and the pick skill's ``reachable`` query (IK to its
        grasp pose from the arm's pose now) says it is within reach."""
        present = getattr(self.world, "part_present", lambda part: True)
        reachable = self.context.queries.get("reachable", lambda part: True)  # pick answers it
        return bool(present(target)) and bool(reachable(target))

    def propose(self, excluded: set[str]) -> list[str]:
        """Line 10: the handling actions feasible now (see the module docstring). Which actions
        exist comes from the knowledge's triples (the robot relations not yet done); whether
        each is feasible, from the world now — never from the failure's reason: ``retry`` only
        while the step's own part is there and reachable."""
        options = [RETRY] if not self.done(self.step_name) and self.feasible(self.step_name) else []
        for r in self.knowledge.relations:
            if r.agent != "robot" or r.target == self.step_name or self.done(r.target):
                continue
            if self.feasible(r.target):
                options.append(f"{r.property} {r.target}")
        options.append(GIVE_UP)
        return [o for o in options if o not in excluded]

    def _handler(self, option: str) -> py_trees.behaviour.Behaviour:
        """The node that does a handling action (built once per episode, on first use)."""
        if option == RETRY:
            return self.children[0]
        if option not in self._handlers:
            build = self.context.build_node
            if build is None:
                raise PortError(f"{self.path}: this episode cannot build handling actions")
            if option == GIVE_UP:
                node = build(self.home, {}, f"{self.path}/{GIVE_UP}", name=GIVE_UP)
            else:
                prop, target = option.split(" ", 1)
                params = {"part": target, "place": self._place(target)}
                node = build(prop, params, f"{self.path}/{option}", name=option)
            node.parent = self
            self._handlers[option] = node
        return self._handlers[option]

    # -- the script (a generator: yields a node to run, or _TICK; gets the node's status back) --
    def _wait(self, seconds: float) -> Generator[Any, Any, None]:
        until = self.context.world.time_s + seconds
        while self.context.world.time_s < until - 1e-9:
            yield _TICK

    def _run(self) -> Generator[Any, Any, Status]:
        step = self.step_name
        if self.done(step):
            return Status.SUCCESS
        while True:
            status = yield self.children[0]  # line 5: the optimal action a*_ti
            if status == Status.SUCCESS and self.done(step):  # lines 6-8: no deviation, Q* unchanged
                return Status.SUCCESS
            reason = failure_reason(self.children[0]) if status == Status.FAILURE else "not_on_place"
            if reason not in self.deviations:
                self.reason = reason or "failed"
                self.feedback_message = f"step '{step}' failed: {self.reason}"
                return Status.FAILURE
            outcome = yield from self._handle(reason)
            if outcome == GIVE_UP:
                self.reason = FailureReason.GAVE_UP
                self.feedback_message = f"gave up at step '{step}'"
                return Status.FAILURE
            if outcome == RETRY:
                return Status.SUCCESS
            if outcome is None:  # nothing could handle it (even going home failed)
                self.reason = FailureReason.UNHANDLED
                return Status.FAILURE
            # another step was done: the child runs again from the new known state (line 29)

    def _handle(self, deviation: str) -> Generator[Any, Any, str | None]:
        context, world = self.context, self.world
        slot = (context.get(POLICIES) or {}).get(self.policy_name)
        if slot is None:
            raise PortError(f"{self.path}: no policy '{self.policy_name}' in this run")
        policy, person = slot.policy, context.get(PARTICIPANT)
        if not isinstance(policy, Teachable):
            raise PortError(
                f"{self.path}: policy '{self.policy_name}' cannot be taught how to handle deviations"
            )
        start = world.time_s
        observation = {"state": self.state(), "step": self.step_name, "deviation": deviation}
        context.emit({"event": "deviation", "path": self.path, **observation})
        excluded: set[str] = set()
        asked, asked_first, first = 0, False, True
        tried: list[dict[str, Any]] = []  # every decision of this handling, in order
        while True:
            options = self.propose(excluded)  # line 10
            if not options:
                return None
            given = f"the deviation '{deviation}' of step '{self.step_name}' (options {', '.join(options)})"
            decision = ask_policy(self, slot, given, policy.act, observation, options)  # lines 11-17
            if decision.info.get("ask") and getattr(policy, "asks", False):
                if person is None:
                    raise PortError(
                        f"{self.path}: policy '{self.policy_name}' asks, but the run has no participant"
                    )
                asked += 1
                asked_first = asked_first or first
                yield from self._wait(person.response_time_s("choose"))
                situation = {**observation, "options": list(options)}
                told = person.choose(situation, options)
                given = f"the participant's choice {told!r}"
                decision = ask_policy(self, slot, given, policy.told, decision, told)  # line 15
            slot.decisions += 1
            context.emit(
                {"event": "decision", "policy": self.policy_name, "path": self.path, **decision.describe()}
            )
            option = decision.option
            if self.handling_key is not None:
                context.blackboard.data[self.handling_key] = option
            status = yield self._handler(option)  # the handling action a^Delta_ti,k
            reached = status == Status.SUCCESS and (
                option == GIVE_UP or self.done(step_of(option, self.step_name))
            )
            context.emit({"event": "handling", "path": self.path, "action": option, "reached": reached})
            tried.append(
                {
                    "options": list(decision.options),
                    "values": {o: round(float(v), 9) for o, v in (decision.values or {}).items()},
                    "action": option,
                    "asked": bool(decision.info.get("chosen_by") == "participant"),
                    "reached": reached,
                }
            )
            first = False
            if not reached:  # line 18: unsuccessful: propose again
                excluded.add(option)
                if hasattr(policy, "failed"):
                    ask_policy(self, slot, f"the failed handling action '{option}'", policy.failed, decision)
                continue
            yield from self._wait(person.response_time_s("judge") if person is not None else 0.0)
            situation = {**observation, "options": list(decision.options)}
            liked = bool(person.judge(situation, option)) if person is not None else False  # line 19
            verdict = "the like" if liked else "the dislike"
            reward = ask_policy(self, slot, verdict, policy.feedback_reward, liked)  # lines 23-28
            after = {"state": self.state(), "step": self.step_name}
            result = ask_policy(self, slot, f"the reward {reward!r}", policy.learn, decision, reward, after)
            slot.rewards.append(reward)
            context.emit(
                {
                    "event": "reward",
                    "policy": self.policy_name,
                    "path": self.path,
                    "reward": reward,
                    "liked": liked,
                }
            )
            entry = {
                "path": self.path,
                "step": self.step_name,
                "deviation": deviation,
                "state": observation["state"],
                "options": list(decision.options),
                "action": option,
                "asked": asked,
                "asked_first": asked_first,  # asked before any handling was tried (line 15)
                "explored": decision.explored,
                "liked": liked,
                "failed_actions": sorted(excluded),
                # taught after a failed handling: the vector now holds an action chosen once the
                # first one failed (line 18 went back to line 14) — counted, not hidden
                "after_failure": bool(excluded) and liked,
                "decisions": tried,
                "t_start": round(start, 6),
                "handling_time_s": round(world.time_s - start, 6),
                "vector": result.get("vector"),
            }
            context.record.setdefault("deviations", []).append(entry)
            if option in (RETRY, GIVE_UP):
                return option
            return "other"


def step_of(option: str, step: str) -> str:
    """The target whose relation the handling action satisfies (``retry``: the step's own)."""
    return step if option == RETRY else option.split(" ", 1)[1]


def _check_recover(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
    """A ``recover`` names a declared policy and a robot step of the task's knowledge."""
    check_policy_named(spec.params.get("policy"), spec.param_locs.get("policy", spec.loc), tree, report)
    step = spec.params.get("step")
    if isinstance(step, str):
        knowledge = knowledge_of(tree)
        relation = knowledge.relation(step)
        targets = [r.target for r in knowledge.relations if r.agent == "robot"]
        if relation is None or relation.agent != "robot":
            hint = did_you_mean(step, targets) or (
                "the robot's steps: " + ", ".join(targets) if targets else "declare the task's 'knowledge:'"
            )
            report.error(
                spec.param_locs.get("step", spec.loc),
                f"'{step}' is not a robot step of the task's knowledge",
                hint,
            )


def _recover(args: BuildArgs) -> TreeNode:
    return Recover(
        args.name,
        args.children[0],
        args.context,
        args.literal("step"),
        args.literal("policy"),
        args.literal("deviations"),
        args.literal("home"),
        args.keys["handling"],
    )


#: The ``recover`` node type (registered through the ``hrc_orchestrator.nodes`` entry points).
RECOVER = NodeType(
    "recover",
    "composite",
    (
        Input("step", str, doc="the target of this step's relation in the task's 'knowledge:'", static=True),
        Input("policy", str, doc="the deviation-handling policy (e.g. kind: eirl)", static=True),
        Input(
            "deviations", list, DEVIATIONS, "the failure reasons that are deviations to handle", static=True
        ),
        Input("home", str, "go_home", "the node type that gives up: the robot goes home", static=True),
        Output("handling", "the key that receives the handling action taken"),
    ),
    "Run a step of the task; on a deviation propose handling actions, ask or use what the user taught.",
    _recover,
    check_tree=_check_recover,
    max_children=1,  # the step; its handling actions are built while it runs
)
