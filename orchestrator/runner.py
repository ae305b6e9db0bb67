"""Running a tree headless on the world's simulated clock, and what happened.

The runner builds the tree afresh for every episode, ticks it once per control period and lets
the world advance between ticks, until the root finishes or the simulated-time limit is reached.
On that limit, on Ctrl-C (or SIGTERM, SIGHUP: :mod:`hrc.orchestrator.stopping`) or on an error in
a node, it halts the tree so that every running node's ``terminate`` runs; a stop ends the run
after that episode is closed, a failed event-log write ends it after the episode has
finished by itself, and so does a learner that refused its data (a ``PolicyError`` raised in a
tick: bad input, exit 2). A run is deterministic for a seed: the same events and the same report
(but for the wall-clock fields ``wall_time_s`` and ``rtf``). Every episode starts from the
file's ``blackboard:`` values. The tree's sections take part through their sessions
(:class:`~hrc.orchestrator.section.Session`): ``carry:`` keys start where the episode before
left them, a ``policies:`` section's learners live across episodes, and so on.

In a user's own test::

    from hrc.orchestrator import load_tree, run

    result = run(load_tree("trees/assembly_demo.yaml"), episodes=2, seed=7)
    assert result.ok
    assert result.episodes[0].outcomes["for_each"]["SUCCESS"] == 1

What a run gives (:class:`~hrc.orchestrator.results.EpisodeResult`,
:class:`~hrc.orchestrator.results.RunResult`, the report) and the strict JSON of the report and the
event log are in :mod:`hrc.orchestrator.results`; this module re-exports them.
"""

from __future__ import annotations

import logging
import time
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import IO, Any, TypeVar

from py_trees.common import Status

from hrc.errors import FailureReason, FileError, PolicyError
from hrc.files import close_stream, cut_to_last_line, open_stream

from .blackboard_changes import BlackboardChanges
from .build import build_tree, episode_seed, new_context
from .context_key import ContextKey
from .node import Context
from .registry import Registry
from .results import (
    REPORT_FORMAT,
    EpisodeResult,
    RunResult,
    dumps_event,
    dumps_json,
    merge_outcomes,
    write_json_atomic,
)
from .section import RunSetup, Session
from .spec import TreeSpec
from .stopping import DEFAULT_TIME_LIMIT_S, SIGNALS, STOP, Stopped
from .tree_node import TreeNode
from .world import MemoryWorld, ReportingWorld, World, open_world

_RUNNING, _SUCCESS, _FAILURE, _INVALID = Status.RUNNING, Status.SUCCESS, Status.FAILURE, Status.INVALID
S = TypeVar("S", bound=Session)
#: A status's name in a status event: what it was, and what it became (INVALID there: halted).
_NAME_FROM = {status: status.name for status in Status}
_NAME_TO = {**_NAME_FROM, _INVALID: "HALTED"}
_STOP_REASONS = {reason for reason, _code in SIGNALS.values()}  # "interrupted", "terminated", "hangup"
_logger = logging.getLogger(__name__)

__all__ = [
    "DEFAULT_TIME_LIMIT_S",
    "REPORT_FORMAT",
    "EpisodeResult",
    "EventLog",
    "RunResult",
    "Runner",
    "dumps_event",
    "dumps_json",
    "merge_outcomes",
    "run",
    "tree_node_types",
    "write_json_atomic",
]


class _LogStream:
    """The event log's stream, guarded: a write is never cut by a signal (it is deferred), and a
    write that fails (a full disk, a closed pipe) never reaches the tree, whose task goes on —
    logging stops, a log file is cut back to its last whole line (:func:`~hrc.files.cut_to_last_line`,
    so that ``hrc replay`` reads it), and the error is kept (``error``) for the runner to end the
    run at the end of the episode."""

    def __init__(self, stream: IO[str]):
        self.stream = stream
        self.error: str | None = None

    def write(self, text: str) -> None:
        if self.error is not None:
            return
        outer = STOP.hold()
        try:
            self.stream.write(text)
        except (OSError, ValueError) as exc:  # ValueError: a closed stream, an encoding
            self.error = f"{type(exc).__name__}: {exc}"
            cut_to_last_line(self.stream)
        finally:
            STOP.release(outer)


class EventLog:
    """Writes events as JSON lines: ``{"t": 0.04, "tick": 2, "episode": 0, "event": "status", ...}``.

    A failed write is not raised: logging stops and ``error`` says why (see :class:`Runner`)."""

    def __init__(self, stream: IO[str]):
        self.stream = _LogStream(stream)

    @property
    def error(self) -> str | None:
        """Why logging stopped (the first failed write), or None."""
        return self.stream.error

    def write(self, event: dict[str, Any]) -> None:
        self.stream.write(dumps_event(event) + "\n")


class _Episode:
    """Ticks one built tree and keeps its books: outcome counts and status events.

    It is the episode's :class:`~hrc.orchestrator.tree_node.TreeObserver` (``context.observer``):
    every node tells it of its status changes as they happen — when it starts, finishes, or is
    halted — and of an error escaping it. Each new run of a node counts, because it is reset to
    INVALID (through ``stop``) before it runs again: a composite starting anew resets its
    children, ``for_each``, ``repeat`` and ``retry`` reset theirs between runs. A node that a
    still-running reactive parent re-ticks with the same result is one outcome, not one per tick.
    Nodes built while the episode runs (recover's handlers) report through the same context.
    """

    def __init__(
        self,
        root: TreeNode,
        context: Context,
        log: EventLog | None,
        listener: Callable[[dict[str, Any]], None] | None = None,
    ):
        self.root = root
        self.context = context
        self.log = log
        self.listener = listener
        #: Whether events are made at all: a log is open or a listener listens.
        self.recording = log is not None or listener is not None
        #: The blackboard's values as last logged, while recording (``blackboard_set`` events).
        self.changes = BlackboardChanges(context.blackboard.data) if self.recording else None
        self.tick_index = 0
        self.counts: dict[str, list[int]] = {}
        self.reasons: dict[str, dict[str, int]] = {}
        self.error: Exception | None = None  # the last error a node reported, and where
        self.error_path: str | None = None
        #: The latest failure that explains the ones above it: (path, reason, message, tick).
        self.failure: tuple[str, str | None, str, int] | None = None
        context.observer = self

    def status_changed(self, node: TreeNode, old: Status, new: Status) -> None:
        self._changed(node, old, new)

    def raised(self, node: TreeNode, error: Exception) -> None:
        if error is not self.error:  # the first report of an error comes from the innermost node
            self.error, self.error_path = error, node.path

    def node_that_raised(self, error: BaseException) -> str | None:
        """The path of the node that ``error`` escaped from, if a node reported it."""
        return self.error_path if error is self.error else None

    def emit(self, event: dict[str, Any]) -> None:
        if not self.recording:
            return
        self._deliver(
            {
                "t": round(self.context.world.time_s, 9),
                "tick": self.tick_index,
                "episode": self.context.episode,
                **event,
            }
        )

    def _deliver(self, full: dict[str, Any]) -> None:
        """Write an event, head and all, to the log and hand it to the listener."""
        if self.log is not None:
            self.log.write(full)
        if self.listener is not None:
            try:
                self.listener(full)
            except Exception as exc:  # a listener's bug never reaches the tree: it stops listening
                _logger.warning("the event listener failed and was detached: %s: %s", type(exc).__name__, exc)
                self.listener = None
                self.recording = self.log is not None

    def _changed(self, node: TreeNode, old: Status, new: Status) -> None:
        if new is not _RUNNING:
            counts = self.counts.get(node.type_name)
            if counts is None:
                counts = self.counts[node.type_name] = [0, 0, 0]
            if new is _SUCCESS:
                counts[0] += 1
            elif new is _FAILURE:
                counts[1] += 1
                self._failed(node)
                reason = node.reason
                if reason:
                    by_reason = self.reasons.get(node.type_name)
                    if by_reason is None:
                        by_reason = self.reasons[node.type_name] = {}
                    by_reason[reason] = by_reason.get(reason, 0) + 1
            else:
                counts[2] += 1
        if self.recording:  # the event made whole at once: this is the most frequent one
            event = {
                "t": round(self.context.world.time_s, 9),
                "tick": self.tick_index,
                "episode": self.context.episode,
                "event": "status",
                "path": node.path,
                "type": node.type_name,
                "from": _NAME_FROM[old],
                "to": _NAME_TO[new],
            }
            if node.feedback_message:
                event["feedback"] = node.feedback_message
            if new is _FAILURE and node.reason:
                event["reason"] = node.reason
            self._deliver(event)

    def _failed(self, node: TreeNode) -> None:
        """Keep the node that explains the failures: a parent that fails in the same tick as a
        descendant passes that failure on; one that fails later (a timeout) has its own."""
        last = self.failure
        if last is not None and last[3] == self.tick_index and last[0].startswith(node.path + "/"):
            return
        self.failure = (node.path, node.reason, node.feedback_message, self.tick_index)

    def tick(self) -> None:
        """Tick the tree once; the nodes report their status changes as it goes."""
        self.tick_index += 1
        self.root.tick_once()
        if self.recording and self.changes is not None:  # what the tick wrote, for a replay
            changed = self.changes.look(self.context.blackboard.data)
            if changed is not None:
                self.emit({"event": "blackboard_set", **changed})

    def halt(self) -> None:
        """Preempt the whole tree: every running node's terminate() runs."""
        if self.root.status is _RUNNING:
            self.root.stop(_INVALID)

    def outcomes(self) -> dict[str, dict[str, Any]]:
        return {
            t: {
                "SUCCESS": c[0],
                "FAILURE": c[1],
                "halted": c[2],
                "reasons": dict(sorted(self.reasons.get(t, {}).items())),
            }
            for t, c in sorted(self.counts.items())
        }


def tree_node_types(tree: TreeSpec) -> set[str]:
    """The node types a tree uses, in its root and its subtrees."""
    roots = [tree.root, *(sub.root for sub in tree.subtrees.values())]
    return {node.type for root in roots if root is not None for node in root.walk()}


class Runner:
    """Runs a validated tree for some episodes on a world.

    ``on_episode`` is called with each :class:`EpisodeResult` as it completes (the CLI prints
    progress with it). ``profile_dir`` is where sections keep learned state across runs (the
    policies' files); ``provide`` gives the sections values by key, e.g. the participant.

    Two hooks let a tool watch the run as it goes (the live monitor, :mod:`hrc.orchestrator.monitor`,
    is one), both called on the thread that runs the tree:

    - ``on_event(event)`` receives every event, with its ``t``/``tick``/``episode`` head, as the
      event log would write it — also when no log is open. It must not keep the dictionary's
      values to change them, and should return quickly: it runs inside the tick. One that raises
      is detached (a warning is logged) and the run goes on.
    - ``on_tick(context)`` is called after every tick of the tree, with the episode's
      :class:`~hrc.orchestrator.node.Context` (its ``world``, its ``blackboard``); it may block
      (pacing the run to the wall clock), and a signal interrupts it as it does a tick.

    Without them nothing of either is done: no event is made when there is no log and no
    ``on_event``.
    """

    def __init__(
        self,
        tree: TreeSpec,
        world: World | None = None,
        registry: Registry | None = None,
        time_limit_s: float = DEFAULT_TIME_LIMIT_S,
        log: IO[str] | None = None,
        blackboard: dict[str, Any] | None = None,
        on_episode: Callable[[EpisodeResult], None] | None = None,
        profile_dir: str | Path | None = None,
        provide: Mapping[ContextKey[Any], object] | None = None,
        on_event: Callable[[dict[str, Any]], None] | None = None,
        on_tick: Callable[[Context], None] | None = None,
    ):
        if not time_limit_s > 0:
            raise ValueError(f"time_limit_s must be > 0, got {time_limit_s!r}")
        if tree.root is None:
            raise ValueError(f"{tree.file}: the tree has no 'root'")
        self.tree = tree
        if world is None:  # the tree's own scene, else a plain clock
            world = open_world(tree.scene) if tree.scene else MemoryWorld()
        self.world = world
        self.registry = registry or Registry.default()
        self.time_limit_s = float(time_limit_s)
        self.log = EventLog(log) if log is not None else None
        self.save_error: str | None = None  # the first save an episode's end could not write
        #: The first PolicyError raised in a tick (a learner refused its data), or None.
        self.policy_error: str | None = None
        self.blackboard = blackboard or {}
        self.on_episode = on_episode
        self.on_event = on_event
        self.on_tick = on_tick
        self.profile_dir = Path(profile_dir) if profile_dir is not None else None
        setup = RunSetup(tree, world, self.profile_dir, dict(provide or {}))
        self.sessions: list[Session] = []  # the run-time parts of the tree's sections
        for section in self.registry.sections():
            session = section.open(tree.sections.get(section.key), setup)
            if session is not None:
                self.sessions.append(session)

    def session(self, kind: type[S]) -> S | None:
        """The runner's session of type ``kind`` (e.g. the policies of a ``policies:`` section)."""
        return next((s for s in self.sessions if isinstance(s, kind)), None)

    def run(self, episodes: int = 1, seed: int = 0) -> RunResult:
        """Run ``episodes`` episodes; episode k always gets the same seed for a given ``seed``."""
        if episodes < 1:
            raise ValueError(f"episodes must be >= 1, got {episodes!r}")
        with STOP.deferred():  # a stop (a signal) is raised in the tick loop only
            return self._run(episodes, seed)

    def _run(self, episodes: int, seed: int) -> RunResult:
        results: list[EpisodeResult] = []
        stopped_by: str | None = None
        self.policy_error = None
        for session in self.sessions:
            session.start_run(seed)
        try:
            for index in range(episodes):
                if STOP.requested is not None:  # a signal between episodes or before the first
                    break
                result = self.run_episode(index, seed)
                results.append(result)
                if self.on_episode is not None:
                    self.on_episode(result)
                if result.stop_reason in _STOP_REASONS:
                    stopped_by = result.stop_reason
                    break
                if self.log is not None and self.log.error is not None:
                    break  # the episode has finished by itself; the next one would go unlogged
                if self.save_error is not None:
                    break  # the next episode's learning could not be kept
                if self.policy_error is not None:
                    break  # bad data for a learner (an input error): nothing more runs
        finally:
            self.world.close()
        world = self.world.describe()
        for session in self.sessions:
            world = {**world, **session.end_run()}
        if STOP.requested is not None:
            stopped_by = STOP.requested.reason
        log_error = self.log.error if self.log is not None else None
        return RunResult(
            self.tree,
            seed,
            results,
            world,
            self.time_limit_s,
            stopped_by=stopped_by,
            log_error=log_error,
            save_error=self.save_error,
            policy_error=self.policy_error,
        )

    def run_episode(self, index: int, seed: int) -> EpisodeResult:
        """Run episode ``index`` of a run seeded with ``seed``."""
        eseed = episode_seed(seed, index)
        wall_start = time.perf_counter()
        world = self.world
        world.reset(eseed)
        context = new_context(world, self.tree, seed, index, self.blackboard)
        for session in self.sessions:
            session.start_episode(context, eseed)
        episode: _Episode | None = None
        stop_reason, error = "finished", None
        refused = False  # a PolicyError escaped a node: a learner refused its data
        try:
            root = build_tree(self.tree, context, self.registry)
            episode = _Episode(root, context, self.log, self.on_event)
            context.emit = episode.emit
            if episode.recording:  # the initial values, for a replay of the log
                start = {"event": "episode_start", "seed": eseed, "tree": self.tree.name}
                episode.emit({**start, "blackboard": context.blackboard.snapshot()})
            on_tick = self.on_tick
            with STOP.interruptible():  # a signal stops the tree here, even in a blocked tick
                for node in root.iterate():
                    try:
                        node.setup()
                    except Exception as exc:
                        if isinstance(node, TreeNode):
                            episode.raised(node, exc)
                        raise
                limit = self.time_limit_s - 1e-9
                while True:
                    episode.tick()
                    if on_tick is not None:
                        on_tick(context)
                    if root.status is _SUCCESS or root.status is _FAILURE:
                        break
                    if world.time_s >= limit:
                        stop_reason = "time_limit"
                        break
                    world.advance()
                    for event in world.pop_events():
                        episode.emit(event)
        except KeyboardInterrupt:
            stop_reason = "interrupted"
        except Stopped as stop:
            stop_reason = stop.reason
        except Exception as exc:
            where = episode.node_that_raised(exc) if episode is not None else None
            stop_reason = "error"
            error = f"{type(exc).__name__}: {exc}" + (f" (in node {where})" if where else "")
            refused = isinstance(exc, PolicyError)
        if episode is not None and stop_reason != "finished":
            try:
                episode.halt()
            except Exception as exc:  # a terminate() that raises must not hide the first error
                error = (error + "; " if error else "") + f"while halting: {type(exc).__name__}: {exc}"
        if isinstance(world, ReportingWorld):  # the world's own sections (the MuJoCo world's safety)
            context.record.update(world.episode_report())
        for session in self.sessions:
            try:
                session.end_episode(context)
            except FileError as exc:  # a save that cannot be written: the other outputs still are
                self.save_error = self.save_error or str(exc)
        status = "SUCCESS" if episode is not None and episode.root.status is _SUCCESS else "FAILURE"
        ticks = episode.tick_index if episode is not None else 0
        failure = episode.failure if episode is not None and status == "FAILURE" else None
        result = EpisodeResult(
            episode=index,
            seed=eseed,
            status=status,
            stop_reason=stop_reason,
            sim_time_s=round(world.time_s, 9),  # to the nanosecond: no float dust in reports
            wall_time_s=time.perf_counter() - wall_start,
            ticks=ticks,
            outcomes=episode.outcomes() if episode is not None else {},
            error=error,
            failed_node=failure[0] if failure is not None else None,
            failure_reason=failure[1] if failure is not None else None,
            failure_message=failure[2] if failure is not None else None,
            blackboard=context.blackboard.snapshot(),
            record=context.record,
        )
        if refused and self.policy_error is None:  # said by the node that asked the policy, if one did
            named = result.failure_reason == FailureReason.POLICY_ERROR and result.failed_node is not None
            self.policy_error = f"{result.failed_node}: {result.failure_message}" if named else error
        if episode is not None:
            end: dict[str, Any] = {"event": "episode_end", "status": status, "stop_reason": stop_reason}
            if error:
                end["error"] = error
            end["blackboard"] = result.blackboard  # the final values, for a replay of the log
            episode.emit(end)
        return result


def run(
    tree: TreeSpec,
    *,
    episodes: int = 1,
    seed: int = 0,
    world: World | None = None,
    time_limit_s: float = DEFAULT_TIME_LIMIT_S,
    log: str | Path | IO[str] | None = None,
    blackboard: dict[str, Any] | None = None,
    registry: Registry | None = None,
) -> RunResult:
    """Run ``tree`` headless and return what happened (see the module docstring).

    ``log`` is a path or an open text stream for the JSON-lines event log; ``blackboard``
    overrides initial values of the file's ``blackboard:`` section. Without a ``world``, the run
    happens in the tree's ``scene:`` (in MuJoCo, dynamic physics) or, for a tree without one, on a
    :class:`~hrc.orchestrator.world.MemoryWorld` clock.
    """
    if isinstance(log, str | Path):
        stream = open_stream(log, "log")
        try:
            result = Runner(tree, world, registry, time_limit_s, stream, blackboard).run(episodes, seed)
        finally:
            closed = close_stream(stream)  # whole lines only, on a full disk too
        result.log_error = result.log_error or closed
        return result
    return Runner(tree, world, registry, time_limit_s, log, blackboard).run(episodes, seed)
