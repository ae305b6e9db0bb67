"""The base class of node types, and what a node sees of the run it is part of.

A node type is a py_trees behaviour with declared ports. Subclass :class:`Node`, declare
``type_name`` and ``ports``, and implement the py_trees life cycle (``initialise`` each time it
starts, ``update`` each tick — never blocking — and ``terminate`` on success, failure or
preemption)::

    from hrc.orchestrator import Input, Node, Output, Status

    class CountDown(Node):
        \"\"\"Run for ``ticks`` ticks, then succeed and write how long it took.\"\"\"

        type_name = "count_down"
        ports = (Input("ticks", int, 3, "ticks to run", minimum=0), Output("took_s"))

        def initialise(self) -> None:
            self.left = self.input("ticks")
            self.started = self.now

        def update(self) -> Status:
            if self.left > 0:
                self.left -= 1
                return Status.RUNNING
            self.output("took_s", self.now - self.started)
            return Status.SUCCESS

A failing node says why with :meth:`Node.fail`: the reason goes to the event log and into the
report's counts of failure reasons. A node type implements the life cycle only, never ``tick()``
or ``stop()``; see :mod:`hrc.orchestrator.tree_node` for what the base class carries and reports.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, ClassVar, Protocol, TypeVar, cast

import numpy as np
import py_trees
from py_trees.common import Status

from hrc.errors import HrcError

from .blackboard import Blackboard, MissingKey
from .context_key import ContextKey
from .ports import Port, describe, type_matches
from .tree_node import TreeNode, TreeObserver

_STATUSES = frozenset(Status)
T = TypeVar("T")

if TYPE_CHECKING:
    from .world import World


class NodeBuilder(Protocol):
    """What :attr:`Context.build_node` is: the tree's builder, for a node made while a run goes on."""

    def __call__(
        self, node_type: str, params: dict[str, Any], path: str, name: str | None = None
    ) -> TreeNode: ...


class PortError(HrcError):
    """A port's value could not be read at run time (missing key, wrong type)."""


@dataclass
class Context:
    """What every node of one episode shares: the world, the blackboard, randomness, the log.

    ``emit`` adds an event to the event log (later node types log decisions, rewards and skill
    measurements through it); ``record`` is the episode's entry in the report, to which node
    types may add their own sections. ``observer`` is the runner's books of the episode: every
    node's status changes and errors go to it (:class:`~hrc.orchestrator.tree_node.TreeObserver`).
    """

    world: World
    blackboard: Blackboard
    rng: np.random.Generator
    episode: int = 0
    #: The tree file the episode runs (its display name; empty for a tree built in code).
    tree_file: str = ""
    emit: Callable[[dict[str, Any]], None] = lambda event: None
    record: dict[str, Any] = field(default_factory=dict)
    shared: dict[ContextKey[Any], object] = field(default_factory=dict)  # from the tree's sections
    #: Builds a node while the episode runs (recover's handling actions): ``build_node(type,
    #: literal params, path, name=None)``, a node whose ports are all literals.
    build_node: NodeBuilder | None = None
    observer: TreeObserver | None = None
    #: Questions about a target (a part) that node types of the tree answer, by name: a node that
    #: plans over targets asks them (recover asks ``reachable``, which ``pick`` answers).
    queries: dict[str, Callable[[str], bool]] = field(default_factory=dict)

    def now(self) -> float:
        """Simulated time of the world, in seconds."""
        return self.world.time_s

    def put(self, key: ContextKey[T], value: T) -> None:
        """Share ``value`` with the episode's nodes (a section's run-time part does, see
        :mod:`hrc.orchestrator.section`)."""
        self.shared[key] = value

    def get(self, key: ContextKey[T]) -> T | None:
        """The value shared under ``key``, or None when the run has none."""
        return cast("T | None", self.shared.get(key))


class Const:
    """A port bound to a literal value."""

    __slots__ = ("value",)

    def __init__(self, value: Any):
        self.value = value

    def get(self, blackboard: Blackboard) -> Any:
        return self.value

    def __repr__(self) -> str:
        return repr(self.value)


class Ref:
    """A port bound to a blackboard key (already resolved to its absolute name)."""

    __slots__ = ("key", "port")

    def __init__(self, key: str, port: Port):
        self.key = key
        self.port = port

    def get(self, blackboard: Blackboard) -> Any:
        value = blackboard.get(self.key)
        if value is None:
            if self.port.type is object:
                return None
            raise MissingKey(self.key)  # a typed port cannot take "no value"
        if not type_matches(self.port.type, value):
            raise PortError(
                f"port '{self.port.name}' expects {self.port.type_name} but key '{self.key}' "
                f"holds {describe(value)}"
            )
        return value

    def __repr__(self) -> str:
        return "{" + self.key + "}"


PortValue = Const | Ref


class Node(TreeNode):
    """Base class of leaf node types; see the module docstring for an example.

    Besides ``context`` (:class:`Context`), a node carries what :class:`TreeNode` does: ``path``
    (its path in the tree, as in the event log), ``type_name`` and ``reason`` (why it last
    failed, or None).
    """

    kind: ClassVar[str] = "leaf"
    ports: ClassVar[tuple[Port, ...]] = ()
    #: The world protocols the node needs (a skill: a robot world); a tree that has the node and
    #: is run in a world without them is refused before it starts, at the node's line.
    needs_world: ClassVar[tuple[type, ...]] = ()

    def __init__(
        self,
        name: str,
        context: Context,
        inputs: dict[str, PortValue],
        keys: dict[str, str | None],
    ):
        super().__init__(name=name)
        self.context = context
        self.reason = None
        self._inputs = inputs
        self._keys = keys

    # -- ports ---------------------------------------------------------------------------------
    def input(self, name: str) -> Any:
        """The current value of input port ``name`` (a literal, or read from the blackboard)."""
        try:
            return self._inputs[name].get(self.context.blackboard)
        except MissingKey as exc:
            raise PortError(
                f"{self.path}: port '{name}' reads key '{exc.args[0]}', which has no value"
            ) from None
        except PortError as exc:
            raise PortError(f"{self.path}: {exc}") from None

    def output(self, name: str, value: Any) -> None:
        """Write ``value`` to the key that output port ``name`` is wired to (if any)."""
        key = self._keys[name]
        if key is not None:
            self.context.blackboard.data[key] = value

    def key(self, name: str) -> str | None:
        """The absolute blackboard key that a key-naming port is wired to (None if unwired)."""
        return self._keys[name]

    # -- conveniences --------------------------------------------------------------------------
    @property
    def now(self) -> float:
        """Simulated time in seconds."""
        return self.context.world.time_s

    @property
    def world(self) -> World:
        return self.context.world

    @property
    def rng(self) -> np.random.Generator:
        return self.context.rng

    def fail(self, reason: str, message: str = "") -> Status:
        """Return FAILURE with a machine-readable ``reason`` and a human ``message``."""
        self.reason = reason
        self.feedback_message = message or reason
        return Status.FAILURE

    # Why a tick of its own: this is py_trees' Behaviour.tick (initialise when not running, update,
    # stop when done) without what it adds on every tick of every leaf — a formatted debug message
    # and `new_status not in list(Status)` — about 1.2 us a leaf a tick, which alone takes the
    # benchmark's tick_overhead_ratio from 0.95 to 1.07 (benchmarks/README.md). update()'s result
    # is still checked, by the wrapper TreeNode puts around it.
    def tick(self) -> Iterator[py_trees.behaviour.Behaviour]:
        if self.status is not Status.RUNNING:
            self.initialise()
        new_status = self.update()
        if new_status is not Status.RUNNING:
            self.stop(new_status)  # terminate(), then the status is set
        else:
            self.status = new_status
        yield self

    def update(self) -> Status:
        raise NotImplementedError(f"node type '{self.type_name}' does not implement update()")
