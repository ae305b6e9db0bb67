"""Loops with BehaviorTree.CPP 4's semantics: until a condition holds, until a failure, over a queue.

=============================  =================================================================
type                           semantics (and its BT.CPP 4 twin)
=============================  =================================================================
repeat_until                   two children, a condition and a body. A round ticks the condition:
                               SUCCESS ends the loop with SUCCESS; FAILURE runs the body to its
                               end, whatever its outcome, and the next tick starts the next round.
                               ``attempts`` (optional) bounds the rounds: after that many bodies the
                               loop fails (reason ``condition``). ``RetryUntilSuccessful(Fallback(
                               condition, ForceFailure(body)))``.
while_do_else                  two or three children: condition, do, else. Every tick ticks the
                               condition, then the branch it selects, halting the other branch if
                               it was running; returns that branch's status (with two children, a
                               failed condition fails, reason ``condition``). ``WhileDoElse``.
keep_running_until_failure     runs its child again each time it succeeds; fails when it fails.
                               ``KeepRunningUntilFailure``.
loop                           pops the front of a list into ``value`` and runs the child for it,
                               one item a tick, until the list is empty: then ``if_empty``
                               (SUCCESS by default). A child's FAILURE fails the loop. A ``{key}``
                               list is popped in place, so items the child adds are run too.
                               ``LoopString`` / ``LoopInt`` / ``LoopDouble`` / ``LoopBool``.
=============================  =================================================================

::

    - repeat_until:                      # until nothing is left; a refusal just means another round
        attempts: 10
        children:
          - check: {key: parts_left, op: "==", value: []}
          - hand_over_one: {}
    - while_do_else: [{check: {key: person_ready, value: true}}, {handover: {...}}, {wait: 0.2}]
    - loop: {queue: "{parts_left}", value: part, child: {pick: {part: "{part}"}}}

Each is a node of a built tree (:class:`TreeNode`); the composites tick their children themselves,
as py_trees requires of a Composite.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING, Any

import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Const, Context, PortError
from ..ports import Input, Output
from ..registry import BuildArgs, TreeCheck, builtin_factory
from ..tree_node import TreeNode
from .decorators import CheckFirst

if TYPE_CHECKING:
    from ..section import Reporter
    from ..spec import NodeSpec, TreeSpec

#: ``loop``'s and ``pop``'s failure reason when there is no item to take (BT.CPP's ``if_empty``).
EMPTY = FailureReason.EMPTY
#: The statuses a loop may end with on an empty queue, spelled as BehaviorTree.CPP spells them.
IF_EMPTY = ("SUCCESS", "FAILURE")


def _children_count(least: int, wanted: str, roles: str) -> TreeCheck:
    """A validation check that a composite has at least ``least`` children (its type's
    ``max_children`` bounds them from above; the validator reports too many)."""

    def check(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
        n = len(spec.children)
        if 0 < n < least and not spec.broken_children:
            report.error(
                spec.loc,
                f"'{spec.type}' takes {wanted} children, got {n}",
                f"its children are {roles}",
            )

    return check


def _restart(children: list[py_trees.behaviour.Behaviour]) -> None:
    """Reset finished children before a new run (a halt of a running one is the caller's)."""
    for child in children:
        if child.status != Status.INVALID:
            child.stop(Status.INVALID)


def _halt(child: py_trees.behaviour.Behaviour) -> None:
    if child.status == Status.RUNNING:
        child.stop(Status.INVALID)


class RepeatUntil(TreeNode, py_trees.composites.Composite):
    """Rounds of (condition; body when it fails) until the condition succeeds.

    One round a tick at most: the body's end hands control back, so a loop of nodes that finish
    at once cannot hang a tick (BT.CPP's RetryUntilSuccessful would retry within the tick).
    """

    def __init__(self, name: str, attempts: int | None, children: list[TreeNode]):
        super().__init__(name, children)
        self.attempts = attempts
        self.rounds = 0

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            _restart(self.children)
            self.reason = None
            self.rounds = 0
            self.initialise()
        condition, body = self.children
        new_status = Status.RUNNING
        run_body = body.status == Status.RUNNING  # a running body goes on; the condition waits
        if not run_body:
            self.current_child = condition
            yield from condition.tick()
            run_body = condition.status == Status.FAILURE
            if condition.status == Status.SUCCESS:
                new_status = Status.SUCCESS
                self.feedback_message = f"the condition holds after {self.rounds} rounds"
        if run_body:
            self.current_child = body
            yield from body.tick()
            if body.status != Status.RUNNING:
                self.rounds += 1
                if self.attempts is not None and self.rounds >= self.attempts:
                    new_status = Status.FAILURE
                    self.reason = FailureReason.CONDITION
                    self.feedback_message = f"the condition did not hold in {self.rounds} rounds"
                else:
                    self.feedback_message = f"round {self.rounds} done; the condition is checked again"
                    _restart(self.children)  # each round is a run of its own, in the event log too
        if new_status != Status.RUNNING:
            for child in self.children:
                _halt(child)
            self.stop(new_status)
        self.status = new_status
        yield self


@builtin_factory(
    "repeat_until",
    "composite",
    (
        Input(
            "attempts",
            int,
            None,
            "how many times the body may run before the loop fails (default: no limit)",
            minimum=1,
            static=True,
        ),
    ),
    "Check the first child; until it succeeds, run the second and check again.",
    check_tree=_children_count(2, "2", "the condition, then the body"),
    max_children=2,
)
def _repeat_until(args: BuildArgs) -> TreeNode:
    return RepeatUntil(args.name, args.literal("attempts"), args.children)


class WhileDoElse(TreeNode, py_trees.composites.Composite):
    """BT.CPP's WhileDoElse: a reactive if-then-else that re-checks its condition every tick."""

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            _restart(self.children)
            self.reason = None
            self.initialise()
        condition, do, *rest = self.children
        otherwise = rest[0] if rest else None
        self.current_child = condition
        yield from condition.tick()
        new_status = Status.RUNNING
        if condition.status == Status.SUCCESS:
            if otherwise is not None:
                _halt(otherwise)
            self.current_child = do
            yield from do.tick()
            new_status = do.status
        elif condition.status == Status.FAILURE:
            _halt(do)
            if otherwise is not None:
                self.current_child = otherwise
                yield from otherwise.tick()
                new_status = otherwise.status
            else:
                new_status = Status.FAILURE
                self.reason = FailureReason.CONDITION
                self.feedback_message = "the condition does not hold"
        if new_status != Status.RUNNING:
            for child in self.children:
                _halt(child)
            self.stop(new_status)
        self.status = new_status
        yield self


@builtin_factory(
    "while_do_else",
    "composite",
    (),
    "Each tick, run the second child while the first succeeds, else the third (halting the other).",
    check_tree=_children_count(
        2, "2 or 3", "the condition, what to do while it holds and (optional) what to do else"
    ),
    max_children=3,
)
def _while_do_else(args: BuildArgs) -> TreeNode:
    return WhileDoElse(args.name, args.children)


class KeepRunningUntilFailure(TreeNode, py_trees.decorators.Decorator):
    """Run the child again after each success; fail when it fails."""

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.SUCCESS:
            self.decorated.stop(Status.INVALID)  # each run is a run of its own
            return Status.RUNNING
        return status


@builtin_factory(
    "keep_running_until_failure",
    "decorator",
    (),
    "Run the child again each time it succeeds; fail when it fails.",
)
def _keep_running_until_failure(args: BuildArgs) -> TreeNode:
    return KeepRunningUntilFailure(args.name, args.children[0])


class Loop(CheckFirst):
    """BT.CPP's LoopNode: pop an item off the queue's front, run the child for it; one item a tick."""

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        context: Context,
        queue: Any,
        value_key: str | None,
        if_empty: str,
    ):
        super().__init__(name, child, context)
        self.queue = queue
        self.value_key = value_key
        self.if_empty = Status.SUCCESS if if_empty == "SUCCESS" else Status.FAILURE
        self.items: list[Any] = []  # a literal queue's copy, popped during one run of the loop
        self.done = 0

    def initialise(self) -> None:
        self.reason = None
        self.done = 0
        if isinstance(self.queue, Const):  # as BT.CPP copies a static queue each time it starts
            self.items = list(self.queue.value)

    def pop(self) -> tuple[bool, Any]:
        """(True, the front item) taken off the queue, or (False, None) when it is empty."""
        if isinstance(self.queue, Const):
            return (True, self.items.pop(0)) if self.items else (False, None)
        data = self.context.blackboard.data
        current = data.get(self.queue.key)
        if current is None:
            return False, None  # a key with no value holds no items
        if not isinstance(current, list | tuple):
            raise PortError(
                f"{self.path}: 'queue' must be a list, but key '{self.queue.key}' holds {current!r}"
            )
        if not current:
            return False, None
        data[self.queue.key] = list(current[1:])  # a new list: another key may share the old one
        return True, current[0]

    def check(self) -> Status | None:
        if self.decorated.status == Status.RUNNING:
            return None
        popped, item = self.pop()
        if not popped:
            if self.if_empty == Status.FAILURE:
                self.reason = EMPTY
            self.feedback_message = f"queue empty after {self.done} items"
            return self.if_empty
        if self.value_key is not None:
            self.context.blackboard.data[self.value_key] = item
        self.feedback_message = f"item {self.done + 1}: {item!r}"
        return None

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.SUCCESS:
            self.done += 1
            self.decorated.stop(Status.INVALID)  # each item is a run of its own
            return Status.RUNNING  # the next item, if any, on the next tick (as BT.CPP)
        if status == Status.FAILURE:
            self.reason = FailureReason.ITEM_FAILED
        return status


@builtin_factory(
    "loop",
    "decorator",
    (
        Input(
            "queue",
            list,
            doc="the items: a literal list (copied each time the loop starts), or a {key} whose list is"
            " popped in place",
            names_as="value",
        ),
        Output("value", "the key each item is written to before the child runs for it"),
        Input(
            "if_empty",
            str,
            "SUCCESS",
            "the loop's status once the queue is empty: SUCCESS or FAILURE (reason 'empty')",
            choices=IF_EMPTY,
            static=True,
        ),
    ),
    "Pop the front of a list into `value` and run the child for it, until the list is empty.",
)
def _loop(args: BuildArgs) -> TreeNode:
    return Loop(
        args.name,
        args.children[0],
        args.context,
        args.inputs["queue"],
        args.keys["value"],
        args.literal("if_empty"),
    )


__all__ = ["EMPTY", "KeepRunningUntilFailure", "Loop", "RepeatUntil", "WhileDoElse"]
