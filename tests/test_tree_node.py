"""Every node of a built tree is one of ours (a TreeNode): it carries its path, type and failure
reason, and tells the episode's observer of its status changes and errors — py_trees' own tick()
and stop() drive it, nothing is attached to or wrapped around py_trees objects from outside."""

from __future__ import annotations

import inspect
import io
import json
import textwrap

import py_trees
import pytest
from probe import registry_with_probe

from hrc.errors import RegistryError
from hrc.orchestrator import MemoryWorld, Node, NodeType, Status, load_tree, load_tree_text, run, runner
from hrc.orchestrator.build import build_tree, new_context
from hrc.orchestrator.tree_node import TreeNode

REG = registry_with_probe()

#: A tree with every built-in composite and decorator, a subtree instance and leaves.
EVERY_KIND = """\
version: 1
name: every_kind
blackboard: {items: [a, b], go: true}
subtrees:
  twice:
    ports: {what: {direction: in, default: x}}
    root:
      repeat: {times: 2, child: {set: {key: last, value: "{what}"}}}
root:
  sequence:
    - reactive_sequence: [always_success]
    - selector: [always_failure, always_success]
    - reactive_selector: [always_success]
    - parallel: {success: one, children: [always_success, running]}
    - inverter: {child: always_failure}
    - retry: {attempts: 2, child: always_success}
    - timeout: {seconds: 1, child: always_success}
    - force_success: {child: always_failure}
    - force_failure: {child: always_success}
    - guard: {key: go, value: true, child: always_success}
    - for_each: {items: "{items}", as: item, child: {wait: {seconds: 0}}}
    - twice: {what: y}
"""


def built(text: str, registry=None):
    tree = load_tree_text(textwrap.dedent(text), registry=registry)
    context = new_context(MemoryWorld(), tree, seed=0)
    return tree, build_tree(tree, context, registry), context


def spec_paths(tree) -> list[tuple[str, str]]:
    """(path, type) of every node the spec describes, subtree instances expanded, as built."""
    out: list[tuple[str, str]] = []

    def walk(spec, path):
        if spec.type in tree.subtrees:
            sub = tree.subtrees[spec.type].root
            walk(sub, f"{path}/{sub.label}")
        seen: dict[str, int] = {}
        for child in spec.children:
            seen[child.label] = seen.get(child.label, 0) + 1
            n = seen[child.label]
            walk(child, f"{path}/{child.label}" + ("" if n == 1 else f"#{n}"))
        out.append((path, spec.type))

    walk(tree.root, "/" + tree.root.label)
    return out


@pytest.mark.parametrize(
    "source", ["every_kind", "assembly_demo", "pick_and_handover", "box_assembly", "birdhouse_handover"]
)
def test_every_node_of_a_built_tree_is_ours_with_its_path_and_type(source):
    tree = load_tree_text(EVERY_KIND) if source == "every_kind" else load_tree(source)
    context = new_context(MemoryWorld(), tree, seed=0)
    root = build_tree(tree, context)
    nodes = list(root.iterate())
    assert all(isinstance(node, TreeNode) for node in nodes)
    assert all(node.context is context for node in nodes)
    assert sorted((n.path, n.type_name) for n in nodes) == sorted(spec_paths(tree))
    assert all(n.reason is None for n in nodes)


class Steps(TreeNode, py_trees.composites.Sequence):
    """The composite of docs/extending.md: py_trees' Sequence as a node of a built tree."""


def test_a_plug_in_composite_is_a_tree_node_subclass_of_a_py_trees_class():
    steps = NodeType(
        "steps", "composite", (), "Run children in order.", lambda a: Steps(a.name, True, a.children)
    )
    registry = registry_with(steps)
    tree = load_tree_text("version: 1\nroot: {steps: [always_success, always_success]}\n", registry=registry)
    episode = run(tree, registry=registry).episodes[0]
    assert episode.ok and episode.outcomes["steps"]["SUCCESS"] == 1


def test_no_attributes_are_attached_from_outside():
    _, root, _ = built(EVERY_KIND)
    for node in root.iterate():
        assert not [name for name in vars(node) if name.startswith("hrc_")]
        assert "stop" not in vars(node) and "tick" not in vars(node)  # py_trees' own methods run


def test_a_factory_that_makes_a_plain_py_trees_behaviour_is_refused():
    registry = registry_with(
        NodeType("plain", "leaf", (), "a py_trees behaviour", lambda args: py_trees.behaviours.Success("x"))
    )
    with pytest.raises(RegistryError, match=r"node type 'plain' \(builtin\) made a Success, not a hrc"):
        built("version: 1\nroot: plain\n", registry)


def registry_with(*types):
    registry = REG.copy()
    for node_type in types:
        registry.register(node_type)
    return registry


class Recorder:
    """An observer that writes down what it is told."""

    def __init__(self):
        self.changes: list[tuple[str, str, str]] = []
        self.errors: list[tuple[str, Exception]] = []

    def status_changed(self, node, old, new):
        self.changes.append((node.path, old.name, new.name))

    def raised(self, node, error):
        self.errors.append((node.path, error))


def test_the_observer_hears_every_change_in_order_and_halts_after_the_halted_children():
    _, root, context = built(
        """\
        version: 1
        blackboard: {go: false}
        root:
          reactive_selector:
            - check: {key: go, value: true}
            - timeout: {seconds: 5, child: running}
        """
    )
    context.observer = recorder = Recorder()
    root.tick_once()
    assert recorder.changes == [
        ("/reactive_selector/check", "INVALID", "FAILURE"),
        ("/reactive_selector/timeout/running", "INVALID", "RUNNING"),
        ("/reactive_selector/timeout", "INVALID", "RUNNING"),
        ("/reactive_selector", "INVALID", "RUNNING"),
    ]
    recorder.changes.clear()
    context.blackboard.data["go"] = True  # the higher-priority child now succeeds: preemption
    root.tick_once()
    assert recorder.changes == [
        ("/reactive_selector/check", "FAILURE", "SUCCESS"),
        ("/reactive_selector/timeout/running", "RUNNING", "INVALID"),  # the child's halt first
        ("/reactive_selector/timeout", "RUNNING", "INVALID"),
        ("/reactive_selector", "RUNNING", "SUCCESS"),
    ]


def test_halts_are_logged_and_counted():
    log = io.StringIO()
    tree = load_tree_text(
        "version: 1\nblackboard: {go: true}\nroot:\n  parallel:\n    success: one\n    children:\n"
        "      - wait: {seconds: 0.2}\n      - guard: {key: go, value: true, child: running}\n"
    )
    episode = run(tree, world=MemoryWorld(0.1), log=log).episodes[0]
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    halted = [(e["path"], e["from"]) for e in events if e.get("to") == "HALTED"]
    assert halted == [("/parallel/guard/running", "RUNNING"), ("/parallel/guard", "RUNNING")]
    assert episode.outcomes["running"]["halted"] == 1 and episode.outcomes["guard"]["halted"] == 1


class Faulty(Node):
    """Its update raises, from a lookup in code that is not a node's."""

    type_name = "faulty"

    def update(self) -> Status:
        return self.context.blackboard.data["nothing"]


def test_a_node_that_raises_reports_itself_to_the_observer():
    text = "version: 1\nroot: {sequence: [always_success, faulty]}\n"
    _, root, context = built(text, registry_with(Faulty))
    context.observer = recorder = Recorder()
    with pytest.raises(KeyError) as info:
        root.tick_once()
    assert recorder.errors == [("/sequence/faulty", info.value)]  # innermost node only


def test_the_node_that_raised_is_named_in_the_report_and_the_log():
    registry = registry_with(Faulty)
    tree = load_tree_text("version: 1\nroot: {sequence: [always_success, faulty]}\n", registry=registry)
    log = io.StringIO()
    episode = run(tree, registry=registry, log=log).episodes[0]
    assert (episode.stop_reason, episode.error) == ("error", "KeyError: 'nothing' (in node /sequence/faulty)")
    end = json.loads(log.getvalue().splitlines()[-1])
    assert end["event"] == "episode_end" and end["error"] == episode.error


def test_the_runner_does_not_look_into_tracebacks():
    source = inspect.getsource(runner)
    assert "__traceback__" not in source and "tb_frame" not in source


@pytest.mark.parametrize(
    ("root", "where"),
    [
        ("guard: {key: n, op: '<', value: 3, child: always_success}", "/guard"),  # in check()
        ("for_each: {items: '{n}', as: x, child: always_success}", "/for_each"),  # in initialise()
        ("sequence: [always_success, {wait: {seconds: '{n}'}}]", "/sequence/wait"),  # in initialise()
    ],
)
def test_errors_of_composites_and_decorators_name_them(root, where):
    tree = load_tree_text(f"version: 1\nblackboard: {{n: soon}}\nroot:\n  {root}\n")
    episode = run(tree).episodes[0]
    assert episode.stop_reason == "error" and episode.error.endswith(f"(in node {where})"), episode.error


def test_an_error_in_setup_names_the_node():
    episode = run(load_tree("pick_and_handover"), world=MemoryWorld()).episodes[0]
    assert episode.stop_reason == "error"
    assert episode.error.endswith("(in node /pick_and_handover/gaze)"), episode.error  # the first skill


class Sloppy(Node):
    type_name = "sloppy"

    def update(self):
        return "SUCCESS"  # a string, not a Status


def test_update_must_return_a_status():
    registry = registry_with(Sloppy)
    tree = load_tree_text("version: 1\nroot: sloppy\n", registry=registry)
    error = run(tree, registry=registry).episodes[0].error
    assert error == "TypeError: /sloppy: update() returned 'SUCCESS', not a Status (in node /sloppy)"


def test_failure_reasons_are_the_nodes_own():
    _, root, context = built("version: 1\nroot: {timeout: {seconds: 0, child: running}}\n")
    context.observer = Recorder()
    root.tick_once()
    assert (root.status, root.reason, root.feedback_message) == (
        Status.FAILURE,
        "timeout",
        "timed out after 0 s",
    )
    assert root.decorated.status is Status.INVALID  # a zero timeout never ticks its child
