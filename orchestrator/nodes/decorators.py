"""Decorators: one child, one rule.

=============  ===========================================================================
type           semantics
=============  ===========================================================================
inverter       SUCCESS becomes FAILURE and FAILURE becomes SUCCESS.
retry          re-runs a failing child until it succeeds, ``attempts`` tries in all.
repeat         runs the child ``times`` times in a row; fails as soon as it fails.
timeout        fails with reason ``timeout`` (halting the child) once ``seconds`` of
               simulated time have passed since it started.
force_success  SUCCESS once the child has finished, whatever its outcome.
force_failure  FAILURE once the child has finished, whatever its outcome.
guard          ticks the child only while a blackboard condition holds; when it stops
               holding, halts the child and fails with reason ``guard``.
for_each       runs the child once per item of a list, binding the item to a key; fails
               when the child fails on an item.
=============  ===========================================================================

Each is a py_trees decorator as a node of a built tree (:class:`TreeNode`): ``inverter``,
``force_success`` and ``force_failure`` are py_trees' own, ``retry`` and ``repeat`` py_trees' with
the child reset between runs; ``timeout``, ``guard`` and ``for_each`` decide before their child
is ticked (:class:`CheckFirst`).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Context, PortError
from ..ports import REQUIRED, Input, Key, Output, Port
from ..registry import BuildArgs, builtin_factory
from ..tree_node import TreeNode
from .compare import condition_ports, evaluate


class Inverter(TreeNode, py_trees.decorators.Inverter):
    """py_trees' Inverter, as a node of a built tree."""


class ForceSuccess(TreeNode, py_trees.decorators.FailureIsSuccess):
    """py_trees' FailureIsSuccess, as a node of a built tree."""


class ForceFailure(TreeNode, py_trees.decorators.SuccessIsFailure):
    """py_trees' SuccessIsFailure, as a node of a built tree."""


@builtin_factory("inverter", "decorator", (), "Swap the child's SUCCESS and FAILURE.")
def _inverter(args: BuildArgs) -> TreeNode:
    return Inverter(args.name, args.children[0])


class Retry(TreeNode, py_trees.decorators.Retry):
    """py_trees' Retry, resetting the child before each new try so every try is its own run."""

    def update(self) -> Status:
        status = super().update()
        if status == Status.RUNNING and self.decorated.status == Status.FAILURE:
            self.decorated.stop(Status.INVALID)
        return status


class Repeat(TreeNode, py_trees.decorators.Repeat):
    """py_trees' Repeat, resetting the child before each new run so every run is its own run."""

    def update(self) -> Status:
        status = super().update()
        if status == Status.RUNNING and self.decorated.status == Status.SUCCESS:
            self.decorated.stop(Status.INVALID)
        return status


@builtin_factory(
    "retry",
    "decorator",
    (Input("attempts", int, doc="how many tries in all before giving up", minimum=1, static=True),),
    "Run the child again after a failure, up to `attempts` tries in all.",
)
def _retry(args: BuildArgs) -> TreeNode:
    return Retry(args.name, args.children[0], num_failures=args.literal("attempts"))


@builtin_factory(
    "repeat",
    "decorator",
    (Input("times", int, doc="how many successful runs in a row", minimum=1, static=True),),
    "Run the child `times` times in a row; fail as soon as it fails.",
)
def _repeat(args: BuildArgs) -> TreeNode:
    return Repeat(args.name, args.children[0], num_success=args.literal("times"))


@builtin_factory(
    "force_success", "decorator", (), "Succeed once the child has finished, whatever its outcome."
)
def _force_success(args: BuildArgs) -> TreeNode:
    return ForceSuccess(args.name, args.children[0])


@builtin_factory("force_failure", "decorator", (), "Fail once the child has finished, whatever its outcome.")
def _force_failure(args: BuildArgs) -> TreeNode:
    return ForceFailure(args.name, args.children[0])


class CheckFirst(TreeNode, py_trees.decorators.Decorator):
    """A decorator that decides before its child is ticked whether to tick it at all.

    Subclasses implement the life cycle as for any py_trees decorator (``initialise`` when it
    starts, ``update`` after the child's tick, ``terminate``) and :meth:`check`, called each tick
    after ``initialise`` and before the child: a status finishes the decorator with it, without
    ticking the child (a finishing decorator halts a running child); None ticks the child.
    """

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, context: Context):
        super().__init__(name=name, child=child)
        self.context = context

    def check(self) -> Status | None:
        """The status to finish with before the child is ticked, or None to tick the child."""
        return None

    def update(self) -> Status:
        return self.decorated.status

    # Why a tick of its own: py_trees' Decorator.tick ticks the child before update(), so a
    # timeout past its deadline or a guard whose condition fails would let the child run one
    # more control period. py_trees' own EternalGuard overrides tick for the same reason (but
    # reads its condition through py_trees' global blackboard, which these trees do not use).
    # This is Decorator.tick with check() between initialise() and the child's tick.
    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status is not Status.RUNNING:
            self.initialise()
        try:
            status = self.check()
        except Exception as error:
            self.report_error(error)
            raise
        if status is None:
            yield from self.decorated.tick()
            status = self.update()
        if status is not Status.RUNNING:
            self.stop(status)  # halts a running child, then sets the status
        else:
            self.status = status
        yield self


class Timeout(CheckFirst):
    """Fail with reason ``timeout`` once ``seconds`` of simulated time have passed."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, context: Context, seconds: float):
        super().__init__(name, child, context)
        self.seconds = seconds
        self.deadline = 0.0

    def initialise(self) -> None:
        self.reason = None
        self.deadline = self.context.now() + self.seconds

    def check(self) -> Status | None:
        if self.context.now() >= self.deadline - 1e-9:
            self.reason = FailureReason.TIMEOUT
            self.feedback_message = f"timed out after {self.seconds:g} s"
            return Status.FAILURE
        return None

    def update(self) -> Status:
        self.feedback_message = f"{max(0.0, self.deadline - self.context.now()):.2f} s left"
        return self.decorated.status


@builtin_factory(
    "timeout",
    "decorator",
    (Input("seconds", float, doc="simulated seconds the child may run", minimum=0.0, static=True),),
    "Fail (halting the child) once `seconds` of simulated time have passed.",
)
def _timeout(args: BuildArgs) -> TreeNode:
    return Timeout(args.name, args.children[0], args.context, float(args.literal("seconds")))


class Guard(CheckFirst):
    """Tick the child only while a condition on the blackboard holds."""

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        context: Context,
        key: str,
        op: str,
        value: Any,
    ):
        super().__init__(name, child, context)
        self.key, self.op, self.value = key, op, value

    def initialise(self) -> None:
        self.reason = None

    def check(self) -> Status | None:
        bb = self.context.blackboard
        if not evaluate(self.key, self.op, self.value.get(bb), bb, self.name):
            self.reason = FailureReason.GUARD
            self.feedback_message = f"condition {self.key} {self.op} {self.value!r} does not hold"
            return Status.FAILURE
        return None


@builtin_factory(
    "guard",
    "decorator",
    condition_ports("=="),
    "Run the child only while a blackboard condition holds; halt it and fail when it stops holding.",
)
def _guard(args: BuildArgs) -> TreeNode:
    return Guard(
        args.name,
        args.children[0],
        args.context,
        args.keys["key"] or "",
        args.literal("op"),
        args.inputs["value"],
    )


class ForEach(CheckFirst):
    """Run the child once per item of a list, binding each item to a key in turn."""

    def __init__(
        self,
        name: str,
        child: py_trees.behaviour.Behaviour,
        context: Context,
        items: Any,
        target: str,
        index_key: str | None,
    ):
        super().__init__(name, child, context)
        self.items_port = items
        self.target = target
        self.index_key = index_key
        self.items: list[Any] = []
        self.index = 0

    def _bind(self) -> None:
        data = self.context.blackboard.data
        data[self.target] = self.items[self.index]
        if self.index_key is not None:
            data[self.index_key] = self.index

    def initialise(self) -> None:
        self.reason = None
        items = self.items_port.get(self.context.blackboard)
        if not isinstance(items, list | tuple):
            raise PortError(f"{self.name}: 'items' must be a list, got {type(items).__name__}")
        self.items = list(items)
        self.index = 0
        if self.items:
            self._bind()

    def check(self) -> Status | None:
        if self.index >= len(self.items):
            self.feedback_message = "no items"
            return Status.SUCCESS
        return None

    def update(self) -> Status:
        status = self.decorated.status
        if status == Status.SUCCESS:
            self.index += 1
            if self.index < len(self.items):
                self.decorated.stop(Status.INVALID)  # each item is a run of its own
                self._bind()
                status = Status.RUNNING
        elif status == Status.FAILURE:
            self.reason = FailureReason.ITEM_FAILED
        self.feedback_message = f"item {min(self.index + 1, len(self.items))} of {len(self.items)}"
        return status


@builtin_factory(
    "for_each",
    "decorator",
    (
        Input("items", list, doc="the list to go through (a literal list or a {key})", names_as="as"),
        Port("as", Key, REQUIRED, "the key each item is written to while the child runs for it", "out"),
        Output("index", doc="the key the item's 0-based position is written to"),
    ),
    "Run the child once for each item of a list, binding the item to a key.",
)
def _for_each(args: BuildArgs) -> TreeNode:
    return ForEach(
        args.name,
        args.children[0],
        args.context,
        args.inputs["items"],
        args.keys["as"] or "",
        args.keys["index"],
    )
