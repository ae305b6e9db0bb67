"""The base class of every behaviour in a built tree, and the observer its changes go to.

Every node the builder makes is a :class:`TreeNode`: the leaves (:class:`~hrc.orchestrator.node.Node`)
and the composites and decorators, which are thin subclasses of py_trees' own classes::

    class Sequence(TreeNode, py_trees.composites.Sequence):
        \"\"\"py_trees' Sequence, as a node of a built tree.\"\"\"

A tree node carries what the runner reports about it — ``path`` (as in the event log, e.g.
``/assembly/fetch/pick``), ``type_name`` (its type in the tree file) and ``reason`` (why it last
failed) — and its :class:`~hrc.orchestrator.node.Context`. The builder gives it the first three
through :meth:`TreeNode.place`; a failing node sets ``reason`` itself.

py_trees drives the node through its life cycle (``initialise``, ``update``, ``terminate``):
nothing is attached to a node or wrapped around it from outside, and ``stop()`` is py_trees' own.
(``tick()`` is too, but where py_trees requires a class to implement it — a ``Composite`` — or a
decorator must decide before its child is ticked, or for the leaves' speed; each says why.) Two
things are reported to the episode's :class:`TreeObserver` (``context.observer``), both from
this class:

- every change of ``status``: py_trees assigns it when a node starts, finishes or is halted, and
  this class's ``status`` attribute passes each change on, in the order it happens;
- an exception escaping a node's ``initialise``, ``update`` or ``terminate``: these methods, as a
  subclass defines them, are wrapped once when the class is created (:meth:`__init_subclass__`),
  so the runner names the node that raised.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, Protocol, overload

import py_trees
from py_trees.common import Status

if TYPE_CHECKING:
    from .node import Context

_INVALID, _RUNNING = Status.INVALID, Status.RUNNING
_STATUSES = frozenset(Status)


class TreeObserver(Protocol):
    """What the runner's books of an episode receive from the nodes (``context.observer``)."""

    def status_changed(self, node: TreeNode, old: Status, new: Status) -> None:
        """``node``'s status went from ``old`` to ``new``: it started (RUNNING), finished (SUCCESS,
        FAILURE) or was halted (from RUNNING to INVALID). A finished node that is reset to INVALID
        before its next run is not reported."""

    def raised(self, node: TreeNode, error: Exception) -> None:
        """``error`` escapes a life-cycle method of ``node``; called innermost node first."""


class _ObservedStatus:
    """The ``status`` attribute of a tree node: reads are plain, changes go to the observer.

    A data descriptor with ``__set__`` only, so reading ``node.status`` (which py_trees does many
    times a tick) finds the value in the instance's ``__dict__`` at the cost of a plain attribute;
    only assignments run Python code.
    """

    __slots__ = ()

    if TYPE_CHECKING:

        @overload
        def __get__(self, node: None, owner: type) -> _ObservedStatus: ...
        @overload
        def __get__(self, node: TreeNode, owner: type) -> Status: ...
        def __get__(self, node: TreeNode | None, owner: type) -> Status | _ObservedStatus: ...

    def __set__(self, node: TreeNode, status: Status) -> None:
        state = node.__dict__
        try:
            old = state["status"]
        except KeyError:  # py_trees' __init__ sets the first status
            state["status"] = status
            return
        if status is not old:
            state["status"] = status
            if status is _INVALID and old is not _RUNNING:
                return  # a finished node reset for its next run: nothing happened to report
            context = state.get("context")
            if context is not None and context.observer is not None:
                context.observer.status_changed(node, old, status)


def _reporting_initialise(initialise: Callable[[Any], None]) -> Callable[[Any], None]:
    """``initialise`` of a tree node, telling the observer about an exception that escapes it."""

    @functools.wraps(initialise)
    def reporting_initialise(self: TreeNode) -> None:
        try:
            initialise(self)
        except Exception as error:
            self.report_error(error)
            raise

    return reporting_initialise


def _reporting_update(update: Callable[[Any], Status]) -> Callable[[Any], Status]:
    """``update`` of a tree node: as :func:`_reporting_initialise`, and its result must be a Status."""

    @functools.wraps(update)
    def reporting_update(self: TreeNode) -> Status:
        try:
            status = update(self)
        except Exception as error:
            self.report_error(error)
            raise
        if status not in _STATUSES:  # py_trees would log it and carry on with INVALID
            wrong = TypeError(f"{self.path}: update() returned {status!r}, not a Status")
            self.report_error(wrong)
            raise wrong
        return status

    return reporting_update


def _reporting_terminate(terminate: Callable[[Any, Status], None]) -> Callable[[Any, Status], None]:
    """``terminate`` of a tree node, telling the observer about an exception that escapes it."""

    @functools.wraps(terminate)
    def reporting_terminate(self: TreeNode, new_status: Status) -> None:
        try:
            terminate(self, new_status)
        except Exception as error:
            self.report_error(error)
            raise

    return reporting_terminate


#: The life-cycle methods whose exceptions are reported, with the wrapper of each.
_REPORTING: dict[str, Callable[[Any], Any]] = {
    "initialise": _reporting_initialise,
    "update": _reporting_update,
    "terminate": _reporting_terminate,
}


class TreeNode(py_trees.behaviour.Behaviour):
    """Base class of every behaviour in a built tree; see the module docstring.

    Subclass it together with a py_trees class (``class Inverter(TreeNode,
    py_trees.decorators.Inverter)``), or subclass :class:`~hrc.orchestrator.node.Node` for a leaf.
    """

    status = _ObservedStatus()
    #: The node's type in the tree file (the registered name, or a subtree's name).
    type_name: str = ""
    #: The node's path in the tree, as in the event log.
    path: str = ""
    #: Why the node last failed (a failure reason), or None.
    reason: str | None = None
    context: Context

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        for name, reporting in _REPORTING.items():
            method = cls.__dict__.get(name)
            if method is not None:  # defined by this class (inherited ones are wrapped already)
                setattr(cls, name, reporting(method))

    def place(self, context: Context, path: str, type_name: str) -> None:
        """Make this behaviour the node at ``path`` of a tree built for ``context``'s episode.

        The builder calls it once, right after the node type's factory made the behaviour.
        """
        self.context = context
        self.path = path
        self.type_name = type_name

    def report_error(self, error: Exception) -> None:
        """Tell the episode's observer that ``error`` escapes this node (a composite that runs
        code of its own in ``tick()`` calls this for errors of that code)."""
        context = self.__dict__.get("context")
        if context is not None and context.observer is not None:
            context.observer.raised(self, error)
