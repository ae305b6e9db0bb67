"""Composites: sequence, selector and parallel.

==================  =========================================================================
type                semantics
==================  =========================================================================
sequence            ticks children in order; fails on the first failure, succeeds when all
                    have succeeded. Remembers the running child (does not re-tick the ones
                    that already succeeded).
reactive_sequence   the same without memory: every tick starts again from the first child,
                    so a condition before a running action is re-checked each tick.
selector            (a "fallback") ticks children in order until one succeeds; fails when all
                    fail. Remembers the running child.
reactive_selector   the same without memory: a higher-priority child that starts to succeed
                    or run preempts (halts) a lower one that was running.
parallel            ticks every child each tick; succeeds once ``success`` children have
                    succeeded (``all``, ``one`` or a number), fails as soon as that can no
                    longer happen; either way it halts the children still running.
==================  =========================================================================

The sequences and selectors are py_trees' own, as nodes of a built tree (:class:`TreeNode`).
"""

from __future__ import annotations

from collections.abc import Iterator

import py_trees
from py_trees.common import Status

from hrc.errors import FailureReason

from ..ports import Input
from ..registry import BuildArgs, builtin_factory
from ..tree_node import TreeNode

_MEMORY_DOC = "remember the running child (false: restart from the first child each tick)"


class Sequence(TreeNode, py_trees.composites.Sequence):
    """py_trees' Sequence (with or without memory), as a node of a built tree."""


class Selector(TreeNode, py_trees.composites.Selector):
    """py_trees' Selector (with or without memory), as a node of a built tree."""


@builtin_factory("sequence", "composite", (), "Run children in order until one fails (with memory).")
def _sequence(args: BuildArgs) -> TreeNode:
    return Sequence(args.name, memory=True, children=args.children)


@builtin_factory(
    "reactive_sequence", "composite", (), "Run children in order, re-checking from the first every tick."
)
def _reactive_sequence(args: BuildArgs) -> TreeNode:
    return Sequence(args.name, memory=False, children=args.children)


@builtin_factory("selector", "composite", (), "Try children in order until one succeeds (a fallback).")
def _selector(args: BuildArgs) -> TreeNode:
    return Selector(args.name, memory=True, children=args.children)


@builtin_factory(
    "reactive_selector",
    "composite",
    (),
    "Try children in order every tick; a higher-priority child preempts a running lower one.",
)
def _reactive_selector(args: BuildArgs) -> TreeNode:
    return Selector(args.name, memory=False, children=args.children)


class Parallel(TreeNode, py_trees.composites.Composite):
    """Tick all children every tick; succeed when ``threshold`` of them have succeeded.

    Fails as soon as too many have failed for the threshold to be reached. Children that have
    finished are not ticked again until the parallel restarts; when the parallel finishes it
    halts the children still running (a halt of the parallel itself halts them through
    Composite.stop).

    py_trees' own Parallel has no threshold of N children; like it (and like every py_trees
    Composite, whose ``tick`` is abstract) this class implements ``tick``.
    """

    def __init__(self, name: str, threshold: int | str, children: list[TreeNode]):
        super().__init__(name, children)
        self.threshold_spec = threshold

    def _needed(self) -> int:
        if self.threshold_spec == "all":
            return len(self.children)
        if self.threshold_spec == "one":
            return min(1, len(self.children))
        return int(self.threshold_spec)

    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status != Status.RUNNING:
            for child in self.children:
                if child.status != Status.INVALID:
                    child.stop(Status.INVALID)
            self.reason = None
            self.initialise()
        succeeded = failed = 0
        for child in self.children:
            if child.status == Status.RUNNING or child.status == Status.INVALID:
                yield from child.tick()
            if child.status == Status.SUCCESS:
                succeeded += 1
            elif child.status == Status.FAILURE:
                failed += 1
        needed = self._needed()
        if succeeded >= needed:
            new_status = Status.SUCCESS
            self.feedback_message = f"{succeeded} of {len(self.children)} succeeded (needed {needed})"
        elif failed > len(self.children) - needed:
            new_status = Status.FAILURE
            self.reason = FailureReason.CHILDREN_FAILED
            self.feedback_message = f"{failed} of {len(self.children)} failed (needed {needed} to succeed)"
        else:
            new_status = Status.RUNNING
        if new_status != Status.RUNNING:
            for child in self.children:  # finished: halt the children still running
                if child.status == Status.RUNNING:
                    child.stop(Status.INVALID)
            self.stop(new_status)
        self.status = new_status
        yield self


@builtin_factory(
    "parallel",
    "composite",
    (
        Input(
            "success",
            object,
            "all",
            "how many children must succeed: 'all', 'one' or a number",
            static=True,
        ),
    ),
    "Run all children at once; succeed when enough of them have succeeded.",
    check=lambda params, n: (
        [("success", problem)]
        if "success" in params and (problem := check_parallel_success(params["success"], n))
        else []
    ),
)
def _parallel(args: BuildArgs) -> TreeNode:
    return Parallel(args.name, args.literal("success"), args.children)


def check_parallel_success(value: object, n_children: int) -> str | None:
    """Why ``value`` is not a valid ``success`` for a parallel of ``n_children``, or None."""
    if value in ("all", "one"):
        return None
    if isinstance(value, int) and not isinstance(value, bool) and 1 <= value <= max(n_children, 1):
        return None
    return f"expected 'all', 'one' or a number from 1 to {max(n_children, 1)}"
