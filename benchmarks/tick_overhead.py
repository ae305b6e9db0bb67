"""Per-tick cost of a tree built from YAML against the equivalent hand-built py_trees tree.

For each nominal size N in :data:`SIZES` one abstract tree shape is generated (:func:`tree_shape`)
and turned into

* a tree file (format version 1) that goes through ``load_tree_text`` + ``build_tree`` and is
  ticked through ``orchestrator.runner._Episode.tick()``, i.e. with the bookkeeping the runner
  does on every tick (the nodes report their status changes to the episode, its observer, which
  keeps the outcome counts), and
* the same tree written directly with py_trees (``Sequence``/``Selector`` without memory,
  ``Inverter``, ``Success``/``Failure``/``Running``, ``CheckBlackboardVariableValue`` on
  ``py_trees.blackboard`` keys), ticked with ``root.tick_once()``.

Every node of the shape is visited on every tick and the root stays RUNNING forever, so all ticks
cost the same. Before timing, both trees are ticked a few times and must yield the same number
of nodes, with the same statuses in the same order, and end with the same root status;
otherwise :class:`NotEquivalent` is raised. See ``benchmarks/README.md`` for the figures.
"""

from __future__ import annotations

import functools
import gc
import io
import math
import operator
import statistics
import time
from collections.abc import Callable
from typing import Any

import py_trees
import yaml
from py_trees.common import Status

from hrc.orchestrator.build import build_tree, new_context
from hrc.orchestrator.runner import EventLog, _Episode
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.treefile import load_tree_text
from hrc.orchestrator.world import MemoryWorld

SIZES = (10, 100, 1000)
MAIN_SIZE = 100  # the size whose ratio is `tick_overhead_ratio`

#: Initial blackboard of both trees (the YAML `blackboard:` section, py_trees' global blackboard).
BLACKBOARD: dict[str, Any] = {"mode": "busy", "count": 5, "ready": True}

#: (repetitions, wall time aimed at per repetition in ms, build repetitions)
_QUICK = (5, 4.0, 5)
_FULL = (41, 40.0, 21)

# A shape is (type, params, children); types are the YAML node types.
Shape = tuple[str, dict[str, Any], list["Shape"]]


class NotEquivalent(RuntimeError):
    """The YAML-built and the hand-built tree do not tick alike: the comparison would be void."""


# -- the tree shape ----------------------------------------------------------------------------
def _leaf(kind: str, **params: Any) -> Shape:
    return (kind, params, [])


def _group(variant: int) -> Shape:
    """Eight nodes, all visited every tick; the group succeeds every tick.

    ::

        reactive_selector
          check (fails)
          inverter -> always_success          (fails)
          reactive_sequence                   (succeeds)
            check (holds)
            inverter -> always_failure        (succeeds)
    """
    if variant % 2 == 0:
        fails = _leaf("check", key="mode", value="idle")
        holds = _leaf("check", key="count", op=">=", value=3)
    else:
        fails = _leaf("check", key="ready", value=False)
        holds = _leaf("check", key="mode", op="!=", value="idle")
    return (
        "reactive_selector",
        {},
        [
            fails,
            ("inverter", {}, [_leaf("always_success")]),
            ("reactive_sequence", {}, [holds, ("inverter", {}, [_leaf("always_failure")])]),
        ],
    )


_GROUP_NODES = 8


def tree_shape(nodes: int) -> Shape:
    """A tree of exactly ``nodes`` nodes (at least 2) that stays RUNNING and visits every node.

    A root ``reactive_sequence`` of groups of eight (:func:`_group`), then filler to reach the exact
    count (``inverter -> always_failure`` pairs, one ``always_success``), then a ``running`` leaf.
    """
    if nodes < 2:
        raise ValueError("a tree that stays RUNNING needs at least 2 nodes")
    groups, rest = divmod(nodes - 2, _GROUP_NODES)
    children: list[Shape] = [_group(i) for i in range(groups)]
    children += [("inverter", {}, [_leaf("always_failure")]) for _ in range(rest // 2)]
    children += [_leaf("always_success")] * (rest % 2)
    children.append(_leaf("running"))
    return ("reactive_sequence", {}, children)


def count_shape(shape: Shape) -> int:
    return 1 + sum(count_shape(c) for c in shape[2])


# -- the YAML tree -----------------------------------------------------------------------------
def _yaml_node(shape: Shape) -> Any:
    kind, params, children = shape
    if kind == "inverter":
        return {kind: {"child": _yaml_node(children[0])}}
    if children:
        return {kind: [_yaml_node(c) for c in children]}
    return {kind: dict(params)} if params else kind


def yaml_text(shape: Shape, name: str = "tick_overhead") -> str:
    """The tree file of ``shape`` (format version 1)."""
    doc = {"version": 1, "name": name, "blackboard": dict(BLACKBOARD), "root": _yaml_node(shape)}
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)


def build_yaml(spec: TreeSpec) -> tuple[py_trees.behaviour.Behaviour, Any]:
    """Build ``spec`` for one episode as the runner does; returns (root, context)."""
    world = MemoryWorld()
    world.reset(0)
    context = new_context(world, spec, seed=0)
    return build_tree(spec, context), context


# -- the hand-built tree -----------------------------------------------------------------------
_OPS = {"==": operator.eq, "!=": operator.ne, ">=": operator.ge}


def _handbuilt_node(shape: Shape, index: list[int]) -> py_trees.behaviour.Behaviour:
    kind, params, children = shape
    index[0] += 1
    name = f"{kind}_{index[0]}"
    if kind == "reactive_sequence":
        kids = [_handbuilt_node(c, index) for c in children]
        return py_trees.composites.Sequence(name, memory=False, children=kids)
    if kind == "reactive_selector":
        kids = [_handbuilt_node(c, index) for c in children]
        return py_trees.composites.Selector(name, memory=False, children=kids)
    if kind == "inverter":
        return py_trees.decorators.Inverter(name, _handbuilt_node(children[0], index))
    if kind == "check":
        expression = py_trees.common.ComparisonExpression(
            variable=params["key"], value=params["value"], operator=_OPS[params.get("op", "==")]
        )
        return py_trees.behaviours.CheckBlackboardVariableValue(name, check=expression)
    if kind == "always_success":
        return py_trees.behaviours.Success(name)
    if kind == "always_failure":
        return py_trees.behaviours.Failure(name)
    if kind == "running":
        return py_trees.behaviours.Running(name)
    raise ValueError(f"no hand-built equivalent for {kind!r}")


def build_handbuilt(shape: Shape) -> py_trees.behaviour.Behaviour:
    """The py_trees tree of ``shape``; writes :data:`BLACKBOARD` to py_trees' global blackboard."""
    writer = py_trees.blackboard.Client(name="tick_overhead_setup")
    for key, value in BLACKBOARD.items():
        writer.register_key(key=key, access=py_trees.common.Access.WRITE)
        writer.set(key, value)
    return _handbuilt_node(shape, [0])


# -- equivalence ---------------------------------------------------------------------------------
def _trace(root: py_trees.behaviour.Behaviour) -> tuple[list[Status], Status]:
    """The statuses of the nodes one tick yields, in order, and the root's status after it."""
    return [node.status for node in root.tick()], root.status


def verify_equivalent(
    yaml_root: py_trees.behaviour.Behaviour, hand_root: py_trees.behaviour.Behaviour, ticks: int = 3
) -> int:
    """Tick both (fresh) trees ``ticks`` times; return the number of nodes visited per tick."""
    n_yaml = sum(1 for _ in yaml_root.iterate())
    n_hand = sum(1 for _ in hand_root.iterate())
    if n_yaml != n_hand:
        raise NotEquivalent(f"the YAML tree has {n_yaml} nodes, the hand-built one {n_hand}")
    for tick in range(1, ticks + 1):
        (seen_yaml, root_yaml), (seen_hand, root_hand) = _trace(yaml_root), _trace(hand_root)
        if len(seen_yaml) != len(seen_hand):
            raise NotEquivalent(
                f"tick {tick}: the YAML tree visits {len(seen_yaml)} nodes, the hand-built one "
                f"{len(seen_hand)}"
            )
        if seen_yaml != seen_hand:
            at = next(i for i, (a, b) in enumerate(zip(seen_yaml, seen_hand, strict=True)) if a != b)
            raise NotEquivalent(
                f"tick {tick}: visit {at} ends {seen_yaml[at].name} in the YAML tree but "
                f"{seen_hand[at].name} in the hand-built one"
            )
        if root_yaml != root_hand or root_yaml is not Status.RUNNING:
            raise NotEquivalent(
                f"tick {tick}: root status {root_yaml.name} (YAML) vs {root_hand.name} (hand-built); "
                "both must stay RUNNING"
            )
        if len(seen_yaml) != n_yaml:
            raise NotEquivalent(f"tick {tick}: {len(seen_yaml)} of {n_yaml} nodes visited, expected all")
    return n_yaml


# -- timing --------------------------------------------------------------------------------------
def _timed(tick: Callable[[], None], k: int) -> int:
    """Nanoseconds for ``k`` calls of ``tick`` (garbage collection off, as timeit does)."""
    gc.disable()
    try:
        start = time.perf_counter_ns()
        for _ in range(k):
            tick()
        return time.perf_counter_ns() - start
    finally:
        gc.enable()


def _nothing() -> None:
    pass


def _truncate(stream: io.StringIO) -> None:
    stream.seek(0)
    stream.truncate()


def compare(
    variants: dict[str, Callable[[], None]],
    repetitions: int,
    rep_ms: float,
    reset: Callable[[], None] | None = None,
) -> dict[str, float]:
    """Median per-tick time in microseconds of each variant.

    All variants get the same number K of ticks per repetition, chosen from a warm-up so that a
    repetition of the slowest lasts about ``rep_ms``; repetitions are interleaved, the order of
    the variants rotating from one repetition to the next, so that drift hits them all alike.
    ``reset`` runs between repetitions, outside the timed sections.
    """
    reset = reset or _nothing
    names = list(variants)
    slowest = 1
    for name in names:  # warm-up, also estimating the cost of one tick
        for _ in range(3):
            variants[name]()
        k = 1
        while True:
            elapsed = _timed(variants[name], k)
            if elapsed >= rep_ms * 1e6 / 4 or k >= 1 << 20:
                break
            k *= 2
        slowest = max(slowest, elapsed // k)
        reset()
    k = max(3, math.ceil(rep_ms * 1e6 / slowest))
    samples: dict[str, list[float]] = {name: [] for name in names}
    for rep in range(repetitions):
        shift = rep % len(names)
        for name in names[shift:] + names[:shift]:
            samples[name].append(_timed(variants[name], k) / k / 1e3)
            reset()
    return {name: statistics.median(values) for name, values in samples.items()}


def _time_build(spec: TreeSpec, repetitions: int) -> float:
    """Median milliseconds of ``build_tree`` for ``spec`` (a fresh context each time, not timed)."""
    times = []
    for _ in range(repetitions + 1):
        world = MemoryWorld()
        world.reset(0)
        context = new_context(world, spec, seed=0)
        start = time.perf_counter_ns()
        build_tree(spec, context)
        times.append((time.perf_counter_ns() - start) / 1e6)
    return statistics.median(times[1:])  # the first build warms caches


def _episode(spec: TreeSpec, log: EventLog | None) -> _Episode:
    root, context = build_yaml(spec)
    episode = _Episode(root, context, log)
    context.emit = episode.emit
    for node in root.iterate():
        node.setup()
    return episode


def measure(quick: bool) -> dict[str, float | int]:
    """Run the benchmark; returns its figures (see ``benchmarks/README.md``)."""
    repetitions, rep_ms, build_reps = _QUICK if quick else _FULL
    figures: dict[str, float | int] = {}
    try:
        for size in SIZES:
            shape = tree_shape(size)
            spec = load_tree_text(yaml_text(shape, f"tick_overhead_{size}"), file=f"<tick_overhead_{size}>")
            py_trees.blackboard.Blackboard.clear()
            nodes = verify_equivalent(build_yaml(spec)[0], build_handbuilt(shape))
            if nodes != count_shape(shape):
                raise NotEquivalent(f"the built trees have {nodes} nodes, the shape {count_shape(shape)}")

            py_trees.blackboard.Blackboard.clear()
            hand_root = build_handbuilt(shape)
            for node in hand_root.iterate():
                node.setup()
            variants: dict[str, Callable[[], None]] = {
                "yaml": _episode(spec, None).tick,
                "handbuilt": hand_root.tick_once,
            }
            reset = _nothing
            if size == MAIN_SIZE:
                stream = io.StringIO()
                logged = _episode(spec, EventLog(stream))
                logged.tick()  # the first tick also logs the nodes that start RUNNING; count a later one
                _truncate(stream)
                logged.tick()
                figures[f"log_events_per_tick_{size}"] = stream.getvalue().count("\n")
                variants["yaml_logged"] = logged.tick
                reset = functools.partial(_truncate, stream)

            us = compare(variants, repetitions, rep_ms, reset)
            figures[f"tree_nodes_{size}"] = nodes
            figures[f"tick_us_yaml_{size}"] = us["yaml"]
            figures[f"tick_us_handbuilt_{size}"] = us["handbuilt"]
            figures[f"tick_us_per_node_yaml_{size}"] = us["yaml"] / nodes
            ratio = us["yaml"] / us["handbuilt"]
            figures["tick_overhead_ratio" if size == MAIN_SIZE else f"tick_overhead_ratio_{size}"] = ratio
            if size == MAIN_SIZE:
                figures[f"tick_us_yaml_logged_{size}"] = us["yaml_logged"]
                figures[f"build_ms_yaml_{size}"] = _time_build(spec, build_reps)
    finally:
        py_trees.blackboard.Blackboard.clear()
    return {
        key: float(f"{value:.6g}") if isinstance(value, float) else value for key, value in figures.items()
    }


if __name__ == "__main__":
    import json
    import sys

    print(json.dumps(measure("--quick" in sys.argv[1:]), indent=2))
