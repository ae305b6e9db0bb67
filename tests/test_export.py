"""Exporting trees: the text drawing, Graphviz and BehaviorTree.CPP v4 XML."""

from __future__ import annotations

import re
import tarfile
import textwrap
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from hrc.orchestrator import Input, MemoryWorld, Node, Output, Registry, Status, load_tree, load_tree_text
from hrc.orchestrator.btcpp.writer import BTCPP_RESERVED
from hrc.orchestrator.build import build_tree, new_context
from hrc.orchestrator.export import to_btcpp, to_dot, to_text
from hrc.orchestrator.spec import NodeSpec, TreeSpec

TREES = Path(__file__).resolve().parent.parent / "trees"

DEMO = (Path(__file__).resolve().parent / "data" / "demo.yaml").read_text()

EVERY_BUILTIN = """\
version: 1
name: every
blackboard: {n: 0.5, ready: true, parts: [bolt, nut]}
subtrees:
  fetch:
    ports:
      part: {type: string}
      tries: {type: integer, default: 2}
      done: {direction: out}
    root: {set: {key: done, value: "{part}"}}
root:
  reactive_sequence:
    - selector:
        - parallel: {success: all, children: [always_success, running, running]}
        - parallel: {success: 2, children: [always_success, running, running]}
        - parallel: [always_success, always_success]
    - reactive_selector: [always_failure, {always_failure: {reason: part_missing}}]
    - timeout: {seconds: 1.5, child: {wait: 0.25}}
    - retry: {attempts: 3, child: {repeat: {times: 2, child: always_success}}}
    - inverter: {child: {force_success: {child: {force_failure: {child: always_success}}}}}
    - wait: {seconds: "{n}"}
    - guard: {key: ready, child: {wait_for: {key: ready, op: "==", value: true}}}
    - check: {name: is ready, key: "{ready}", op: "!=", value: [1, x]}
    - fetch: {part: bolt, done: "{got}"}
    - repeat_until:
        attempts: 2
        children: [{contains: {key: parts, value: bolt}}, {remove: {key: parts, value: bolt}}]
    - while_do_else:
        - check: {key: ready, value: true}
        - keep_running_until_failure: {child: {pop: {key: parts, value: part}}}
        - length: {key: parts, count: n_parts}
    - loop: {queue: "{parts}", value: item, if_empty: FAILURE, child: {append: {key: seen, value: "{item}"}}}
"""


def load(text: str, **kwargs) -> TreeSpec:
    return load_tree_text(textwrap.dedent(text), **kwargs)


def expanded_size(tree: TreeSpec, spec: NodeSpec) -> int:
    """Nodes of ``spec`` with every subtree instance expanded beneath it (the instance counts)."""
    total = 0
    for node in spec.walk():
        total += 1
        subtree = tree.subtrees.get(node.type)
        if subtree is not None and subtree.root is not None:
            total += expanded_size(tree, subtree.root)
    return total


# -- text ---------------------------------------------------------------------------------------
def test_text_of_a_tiny_tree_line_by_line():
    tree = load(
        """\
        version: 1
        name: tiny
        root:
          sequence:
            name: main
            children:
              - wait: {seconds: 0.5}
              - retry: {attempts: 2, child: {always_failure: {reason: nope}}}
              - always_success
        """
    )
    assert to_text(tree).splitlines() == [
        "tiny  (<string>)",
        'sequence "main"',
        "├── wait seconds=0.5",
        "├── retry attempts=2",
        "│   └── always_failure reason=nope",
        "└── always_success",
    ]


def test_text_expands_subtree_instances_beneath_them():
    assert to_text(load(DEMO), Registry.default()) == textwrap.dedent(
        """\
        demo  (<string>)
        sequence "main"
        ├── for_each items={parts} as=part
        │   └── fetch (subtree) part={part} done=fetched
        │       └── sequence
        │           ├── wait seconds=0.2
        │           └── set key=done value=true
        └── parallel success=one
            ├── always_success
            └── running
        """
    )


def test_text_writes_values_as_yaml_would():
    tree = load(
        """\
        version: 1
        name: values
        blackboard: {n: 1}
        root:
          sequence:
            - wait: 2
            - check: {key: n, op: "not in", value: [a, "b c", "3", true, null, {x: 1}]}
            - check: {key: n, op: "==", value: -1.5}
            - set: {name: 'say "hi"', key: "{m}", value: ""}
        """
    )
    assert to_text(tree).splitlines()[2:] == [
        "├── wait seconds=2",  # the shorthand `wait: 2` is shown with its port
        '├── check key=n op="not in" value=[a, "b c", "3", true, null, {x: 1}]',
        '├── check key=n op="==" value=-1.5',
        '└── set "say \\"hi\\"" key={m} value=""',
    ]


def test_text_of_a_file_of_subtrees_only_shows_each_definition():
    tree = load(
        """\
        version: 1
        name: library
        subtrees:
          fetch:
            ports: {part: {}, got: {direction: out}}
            root: {set: {key: got, value: "{part}"}}
          fetch_two:
            root: {sequence: [{fetch: {part: a}}, {fetch: {part: b}}]}
        """
    )
    assert to_text(tree).splitlines() == [
        "library  (<string>)",
        "fetch (subtree definition) in=part out=got",
        "└── set key=got value={part}",
        "fetch_two (subtree definition)",
        "└── sequence",
        "    ├── fetch (subtree) part=a",
        "    │   └── set key=got value={part}",
        "    └── fetch (subtree) part=b",
        "        └── set key=got value={part}",
    ]


# -- Graphviz -----------------------------------------------------------------------------------
_DOT_NODE = re.compile(r"^  (n\d+) \[label=(\"(?:[^\"\\]|\\.)*\"), (.*)\];$")
_DOT_EDGE = re.compile(r"^  (n\d+) -> (n\d+)( \[style=dashed\])?;$")


def parse_dot(text: str) -> tuple[dict[str, tuple[str, str]], list[tuple[str, str]]]:
    """The nodes (id -> (label, attributes)) and edges of to_dot's output; fails on anything else."""
    lines = text.splitlines()
    assert lines[0].startswith("digraph ") and lines[0].endswith("{")
    assert lines[-1] == "}"
    nodes: dict[str, tuple[str, str]] = {}
    edges: list[tuple[str, str]] = []
    for line in lines[1:-1]:
        if node := _DOT_NODE.match(line):
            assert node.group(1) not in nodes, f"duplicate id in {line}"
            nodes[node.group(1)] = (node.group(2), node.group(3))
        elif edge := _DOT_EDGE.match(line):
            edges.append((edge.group(1), edge.group(2)))
        else:
            assert re.match(r"^  (graph|node|edge) \[.*\];$", line), line
    return nodes, edges


@pytest.mark.parametrize("text", [DEMO, EVERY_BUILTIN])
def test_dot_has_one_node_per_expanded_node_and_one_edge_into_each_but_the_root(text):
    tree = load(text)
    dot = to_dot(tree)
    nodes, edges = parse_dot(dot)
    assert list(nodes) == [f"n{i}" for i in range(len(nodes))]  # stable ids, depth first
    assert len(nodes) == expanded_size(tree, tree.root)
    assert dot.count("->") == len(edges) == len(nodes) - 1
    parents = [child for _, child in edges]
    assert sorted(parents, key=lambda n: int(n[1:])) == [f"n{i}" for i in range(1, len(nodes))]
    assert all(parent in nodes and int(parent[1:]) < int(child[1:]) for parent, child in edges)
    assert to_dot(tree) == dot


def test_dot_labels_shapes_and_order_of_children():
    nodes, edges = parse_dot(to_dot(load(DEMO)))
    assert nodes["n0"][0] == '"sequence\\nmain"'
    assert nodes["n1"][0] == '"for_each\\nitems={parts}\\nas=part"'
    assert nodes["n2"][0] == '"fetch (subtree)\\npart={part}\\ndone=fetched"'
    assert "shape=box" in nodes["n0"][1] and "rounded" not in nodes["n0"][1]  # composite
    assert "shape=hexagon" in nodes["n1"][1]  # decorator
    assert "shape=folder" in nodes["n2"][1] and "dashed" in nodes["n2"][1]  # subtree instance
    assert "shape=box" in nodes["n4"][1] and "rounded" in nodes["n4"][1]  # leaf
    parents = {"n1": "n0", "n2": "n1", "n3": "n2", "n4": "n3", "n5": "n3", "n6": "n0", "n7": "n6", "n8": "n6"}
    assert edges == [(parent, child) for child, parent in parents.items()]
    assert "ordering=out" in to_dot(load(DEMO))


def test_dot_escapes_quotes_and_backslashes():
    tree = load(
        """\
        version: 1
        name: t
        root: {always_failure: {name: 'say "hi" \\n', reason: 'a\\b'}}
        """
    )
    tree.name = 'quote " and \\ backslash'  # the reader refuses such a name (BT.CPP would); the API may not
    dot = to_dot(tree)
    assert dot.startswith('digraph "quote \\" and \\\\ backslash" {')
    nodes, _ = parse_dot(dot)
    assert nodes["n0"][0] == r'"always_failure\nsay \"hi\" \\n\nreason=a\\b"'


@pytest.mark.filterwarnings("ignore::DeprecationWarning")  # pydot's own use of pyparsing
def test_dot_parses_with_pydot():
    pydot = pytest.importorskip("pydot")
    tree = load(EVERY_BUILTIN)
    (graph,) = pydot.graph_from_dot_data(to_dot(tree))
    ids = [n.get_name() for n in graph.get_nodes() if re.fullmatch(r"n\d+", n.get_name())]
    assert len(ids) == len(set(ids)) == expanded_size(tree, tree.root)
    assert len(graph.get_edges()) == len(ids) - 1


# -- BehaviorTree.CPP ---------------------------------------------------------------------------
def btcpp(tree: TreeSpec, registry: Registry | None = None) -> ET.Element:
    text = to_btcpp(tree, registry)
    assert text.startswith('<?xml version="1.0" encoding="UTF-8"?>\n<root ')
    return ET.fromstring(text)


def behavior_trees(root: ET.Element) -> dict[str, ET.Element]:
    return {bt.get("ID"): bt for bt in root.findall("BehaviorTree")}


def tree_root(tree: ET.Element) -> ET.Element:
    """The root of a ``<BehaviorTree>`` as the file wrote it: past the starting blackboard's Sequence."""
    (top,) = tree
    return top[-1] if top.get("name") == "hrc_start" else top


def models(root: ET.Element) -> dict[str, ET.Element]:
    """The node models of ``<TreeNodesModel>`` (not the SubTree models)."""
    (model,) = root.findall("TreeNodesModel")
    return {m.get("ID"): m for m in model if m.tag != "SubTree"}


def subtree_models(root: ET.Element) -> dict[str, ET.Element]:
    (model,) = root.findall("TreeNodesModel")
    return {m.get("ID"): m for m in model if m.tag == "SubTree"}


def test_btcpp_root_trees_and_subtree_instances():
    root = btcpp(load(DEMO))
    assert root.tag == "root"
    assert root.attrib == {"BTCPP_format": "4", "main_tree_to_execute": "demo"}
    trees = behavior_trees(root)
    assert list(trees) == ["demo", "fetch"]
    main = tree_root(trees["demo"])
    assert main.tag == "Sequence" and main.attrib == {"name": "main"}
    for_each, parallel = main
    assert for_each.tag == "for_each" and for_each.attrib == {"items": "{parts}", "as": "{part}"}
    (instance,) = for_each
    assert instance.tag == "SubTree"
    assert instance.attrib == {"ID": "fetch", "part": "{part}", "done": "{fetched}"}
    assert parallel.tag == "Parallel"
    assert parallel.attrib == {"success_count": "1", "failure_count": "2"}
    assert [c.tag for c in parallel] == ["AlwaysSuccess", "running"]
    (fetch_root,) = trees["fetch"]
    assert [(c.tag, c.attrib) for c in fetch_root] == [
        ("Sleep", {"msec": "200"}),
        ("set", {"key": "{done}", "value": "true"}),
    ]


def test_btcpp_maps_builtins_with_the_same_semantics():
    root = btcpp(load(EVERY_BUILTIN))
    top = tree_root(behavior_trees(root)["every"])
    assert top.tag == "ReactiveSequence"
    fallback, reactive_fallback, timeout, retry, inverter, wait, guard, check, instance, *loops = top
    assert fallback.tag == "Fallback"
    assert [(p.tag, p.attrib) for p in fallback] == [
        ("Parallel", {"success_count": "3", "failure_count": "1"}),
        ("Parallel", {"success_count": "2", "failure_count": "2"}),
        ("Parallel", {"success_count": "2", "failure_count": "1"}),  # success: all by default
    ]
    assert reactive_fallback.tag == "ReactiveFallback"
    # a failure with a reason stays hrc's own node: BT.CPP has no failure reasons
    assert [(c.tag, c.attrib) for c in reactive_fallback] == [
        ("AlwaysFailure", {}),
        ("always_failure", {"reason": "part_missing"}),
    ]
    assert (timeout.tag, timeout.attrib, timeout[0].tag, timeout[0].attrib) == (
        "Timeout",
        {"msec": "1500"},
        "Sleep",
        {"msec": "250"},
    )
    assert (retry.tag, retry.attrib) == ("RetryUntilSuccessful", {"num_attempts": "3"})
    assert (retry[0].tag, retry[0].attrib) == ("Repeat", {"num_cycles": "2"})
    assert [e.tag for e in inverter.iter()] == ["Inverter", "ForceSuccess", "ForceFailure", "AlwaysSuccess"]
    # Sleep's msec would read the key as milliseconds: a wait on a key stays a `wait`
    assert (wait.tag, wait.attrib) == ("wait", {"seconds": "{n}"})
    assert (guard.tag, guard.attrib) == ("guard", {"key": "{ready}"})
    assert (guard[0].tag, guard[0].attrib) == ("wait_for", {"key": "{ready}", "op": "==", "value": "true"})
    assert check.tag == "check"
    # a list is BT.CPP's JSON form, which it keeps literal
    assert check.attrib == {"name": "is ready", "key": "{ready}", "op": "!=", "value": 'json:[1,"x"]'}
    # an input left at its default is written: BT.CPP has no defaults for subtree ports
    assert instance.attrib == {"ID": "fetch", "part": "bolt", "tries": "2", "done": "{got}"}
    repeat_until, while_do_else, loop = loops
    # repeat_until is a Fallback of its condition and its body forced to fail, retried
    assert (repeat_until.tag, repeat_until.attrib) == ("RetryUntilSuccessful", {"num_attempts": "2"})
    (fallback,) = repeat_until
    assert (fallback.tag, fallback.attrib) == ("Fallback", {"name": "hrc_repeat_until"})
    assert [(e.tag, e.attrib) for e in fallback.iter()][1:] == [
        ("contains", {"key": "{parts}", "value": "bolt"}),
        ("ForceFailure", {}),
        ("remove", {"key": "{parts}", "value": "bolt"}),
    ]
    assert [e.tag for e in while_do_else.iter()] == [
        *("WhileDoElse", "check", "KeepRunningUntilFailure", "pop", "length"),
    ]
    # a list of texts is popped by BT.CPP's LoopString; its starting value is LoopNode's text a;b
    assert (loop.tag, loop.attrib) == (
        "LoopString",
        {"queue": "{parts}", "value": "{item}", "if_empty": "FAILURE"},
    )
    (script,) = behavior_trees(root)["every"].iter("Script")
    assert "parts := 'bolt;nut'" in script.get("code")


def test_btcpp_model_declares_the_other_types_with_their_ports():
    root = btcpp(load(EVERY_BUILTIN))
    declared = models(root)
    kinds = {name: m.tag for name, m in declared.items()}
    assert kinds == {
        "always_failure": "Action",
        "append": "Action",
        "check": "Condition",
        "contains": "Condition",
        "guard": "Decorator",
        "length": "Action",
        "pop": "Action",
        "remove": "Action",
        "running": "Action",
        "set": "Action",
        "wait": "Action",
        "wait_for": "Action",
    }
    ports = {p.get("name"): p for p in declared["check"]}
    assert [(p.tag, p.get("name")) for p in declared["check"]] == [
        ("input_port", "key"),
        ("input_port", "op"),
        ("input_port", "value"),
    ]
    assert ports["op"].get("default") == "==" and ports["op"].get("type") == "std::string"
    assert ports["key"].text == "the blackboard key to look at"
    assert [(p.tag, p.get("name")) for p in declared["set"]] == [
        ("output_port", "key"),
        ("input_port", "value"),
    ]
    assert [(p.tag, p.get("type")) for p in declared["wait"]] == [("input_port", "double")]
    assert [(p.tag, p.get("name")) for p in declared["length"]] == [
        ("input_port", "key"),
        ("output_port", "count"),
    ]
    assert len(declared["running"]) == 0
    # neither BT.CPP's built-ins nor the subtrees are declared
    used = {e.tag for bt in root.findall("BehaviorTree") for e in bt.iter()} - {"BehaviorTree"}
    btcpp_builtins = {
        *("ReactiveSequence", "Fallback", "ReactiveFallback", "Parallel", "SubTree"),
        *("Timeout", "RetryUntilSuccessful", "Repeat", "Inverter", "ForceSuccess", "ForceFailure"),
        *("AlwaysSuccess", "AlwaysFailure", "Sleep"),
        *("WhileDoElse", "KeepRunningUntilFailure", "LoopString"),
    }
    assert used == btcpp_builtins | set(declared) | {"Sequence", "Script"}  # the starting blackboard
    assert not btcpp_builtins & set(declared)
    assert "fetch" not in declared


def test_btcpp_for_each_model_and_a_custom_plugin_type():
    class Beep(Node):
        """Beep a few times.

        More text that is not the doc line.
        """

        type_name = "beep"
        ports = (Input("times", int, 1, "how many beeps", minimum=1), Output("done", doc="set once beeped"))

        def update(self) -> Status:
            return Status.SUCCESS

    class Script(Beep):
        """A plug-in type that has the name of a BT.CPP built-in."""

        type_name = "Script"
        ports = ()

    registry = Registry.default().copy()
    registry.register(Beep, "test")
    registry.register(Script, "test")
    tree = load(
        """\
        version: 1
        name: plugins
        root:
          for_each:
            items: [1, 2]
            as: item
            index: i
            child: {sequence: [{beep: {times: 2, done: "{beeped}"}}, Script]}
        """,
        registry=registry,
    )
    root = btcpp(tree, registry)
    (for_each,) = behavior_trees(root)["plugins"]
    assert for_each.attrib == {"items": "json:[1,2]", "as": "{item}", "index": "{i}"}
    beep, script = for_each[0]
    assert (beep.tag, beep.attrib) == ("beep", {"times": "2", "done": "{beeped}"})
    assert (script.tag, script.attrib) == ("Action", {"ID": "Script"})  # not BT.CPP's Script
    declared = models(root)
    assert sorted(declared) == ["Script", "beep", "for_each"]
    assert declared["beep"].tag == "Action"
    assert [(p.tag, p.attrib, p.text) for p in declared["beep"]] == [
        ("input_port", {"name": "times", "type": "int", "default": "1"}, "how many beeps"),
        ("output_port", {"name": "done", "type": "BT::AnyTypeAllowed"}, "set once beeped"),
    ]
    assert declared["for_each"].tag == "Decorator"
    assert [(p.tag, p.get("name")) for p in declared["for_each"]] == [
        ("input_port", "items"),
        ("output_port", "as"),
        ("output_port", "index"),
    ]


def test_btcpp_has_one_behavior_tree_per_used_subtree_with_unique_ids():
    tree = load(
        """\
        version: 1
        name: fetch
        subtrees:
          fetch:
            root: {sequence: [{put: {}}, always_success]}
          put:
            root: always_success
          unused:
            root: running
        root: {fetch: {name: first}}
        """
    )
    root = btcpp(tree)
    # the main tree is named like a subtree: its ID is made unique
    assert root.get("main_tree_to_execute") == "fetch_main"
    trees = behavior_trees(root)
    assert list(trees) == ["fetch_main", "fetch", "put"]
    assert trees["fetch_main"][0].attrib == {"ID": "fetch", "name": "first"}
    assert trees["fetch"][0][0].attrib == {"ID": "put"}


def test_btcpp_of_a_file_of_subtrees_only():
    root = btcpp(
        load("version: 1\nname: lib\nsubtrees:\n  a: {root: always_success}\n  b: {root: {a: {}}}\n")
    )
    assert root.attrib == {"BTCPP_format": "4"}
    assert list(behavior_trees(root)) == ["a", "b"]


def test_btcpp_output_is_indented_and_deterministic():
    tree = load(DEMO)
    text = to_btcpp(tree)
    assert '\n  <BehaviorTree ID="demo">\n    <Sequence name="hrc_start">\n      <Script ' in text
    assert '\n      <Sequence name="main">\n' in text
    assert to_btcpp(tree) == text


def test_every_shipped_tree_exports():
    for path in sorted(TREES.glob("*.yaml")):
        tree = load_tree(path)
        assert to_text(tree).startswith(f"{tree.name}  (")
        nodes, edges = parse_dot(to_dot(tree))
        assert len(edges) == len(nodes) - (1 if tree.root is not None else len(tree.subtrees))
        assert ET.fromstring(to_btcpp(tree)).get("BTCPP_format") == "4"


def test_dot_tooltips_name_each_node_by_its_path_in_the_event_log():
    tree = load(
        EVERY_BUILTIN.replace("- fetch: {part: bolt", "- fetch: {part: nut}\n    - fetch: {part: bolt")
    )
    nodes, _ = parse_dot(to_dot(tree))
    paths = [re.search(r'tooltip="([^"\\]*)', attrs).group(1) for _, attrs in nodes.values()]
    built = build_tree(tree, new_context(MemoryWorld(), tree, seed=0))
    assert sorted(paths) == sorted(b.path for b in built.iterate())
    assert "/reactive_sequence/fetch#2/set" in paths


#: Every node ID BehaviorTree.CPP 4.10.0's factory registers (src/bt_factory.cpp, the
#: BehaviorTreeFactory constructor), besides the XML's own element names.
BTCPP_4_10_BUILTINS = {
    "AlwaysFailure", "AlwaysSuccess", "AsyncFallback", "AsyncSequence", "Delay", "Fallback",
    "ForceFailure", "ForceSuccess", "IfThenElse", "Inverter", "KeepRunningUntilFailure", "LoopBool",
    "LoopDouble", "LoopInt", "LoopString", "Parallel", "ParallelAll", "Precondition",
    "ReactiveFallback", "ReactiveSequence", "Repeat", "RetryUntilSuccessful", "RunOnce", "Script",
    "ScriptCondition", "Sequence", "SequenceStar", "SequenceWithMemory", "SetBlackboard",
    "SkipUnlessUpdated", "Sleep", "SubTree", "Switch2", "Switch3", "Switch4", "Switch5", "Switch6",
    "Timeout", "TryCatch", "UnsetBlackboard", "WaitValueUpdate", "WasEntryUpdated", "WhileDoElse",
}  # fmt: skip
BTCPP_SOURCE = Path(__file__).resolve().parents[2] / "shared" / "tools" / "btcpp" / "btcpp-4.10.0.tar.gz"


def test_btcpp_reserved_names_are_every_builtin_of_btcpp_4_10():
    assert BTCPP_4_10_BUILTINS <= BTCPP_RESERVED
    assert {
        "root",
        "BehaviorTree",
        "TreeNodesModel",
        "Action",
        "Condition",
        "Control",
        "Decorator",
    } <= BTCPP_RESERVED


def test_the_list_of_btcpp_builtins_is_the_sources():
    if not BTCPP_SOURCE.is_file():
        pytest.skip(f"the BehaviorTree.CPP 4.10.0 source is not at {BTCPP_SOURCE}")
    with tarfile.open(BTCPP_SOURCE) as archive:
        member = next(m for m in archive.getmembers() if m.name.endswith("src/bt_factory.cpp"))
        source = archive.extractfile(member).read().decode()  # type: ignore[union-attr]
    assert set(re.findall(r'registerNodeType<[^;]*?>\("([A-Za-z0-9_]+)"', source)) == BTCPP_4_10_BUILTINS


@pytest.mark.parametrize("name", ["TryCatch", "AsyncSequence", "AsyncFallback", "SequenceStar"])
def test_a_plugin_type_named_like_a_btcpp_4_10_builtin_is_written_by_id(name):
    class Named(Node):
        """A plug-in type that has the name of a BT.CPP 4.10 built-in."""

        type_name = name

        def update(self) -> Status:
            return Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(Named, "test")
    tree = load(f"version: 1\nname: named\nroot:\n  sequence: [{name}]\n", registry=registry)
    (sequence,) = behavior_trees(btcpp(tree, registry))["named"]
    assert (sequence[0].tag, sequence[0].attrib) == ("Action", {"ID": name})


def test_btcpp_declares_each_used_subtrees_ports_as_a_subtree_model():
    tree = load(
        """\
        version: 1
        name: models
        subtrees:
          fetch:
            ports:
              part: {type: string, doc: the part to fetch}
              speed: {type: number, default: 0.5}
              got: {direction: out, doc: the part fetched}
            root: {set: {key: got, value: "{part}"}}
          unused:
            root: always_success
        root:
          fetch: {part: base, got: last}
        """
    )
    declared = subtree_models(btcpp(tree))
    assert list(declared) == ["fetch"]  # the subtrees the tree uses
    assert [(p.tag, p.attrib) for p in declared["fetch"]] == [
        ("input_port", {"name": "part", "type": "std::string", "description": "the part to fetch"}),
        ("input_port", {"name": "speed", "type": "double", "default": "0.5"}),
        ("output_port", {"name": "got", "description": "the part fetched"}),
    ]


def test_json_has_every_node_with_the_path_the_event_log_gives_it():
    import io
    import json

    from hrc.orchestrator import run
    from hrc.orchestrator.export import to_json

    tree = load_tree("assembly_demo")
    data = to_json(tree)
    assert data["name"] == "assembly_demo" and len(data["roots"]) == 1

    def paths(item: dict) -> list[str]:
        return [item["path"], *(p for child in item["children"] for p in paths(child))]

    in_tree = paths(data["roots"][0])
    assert len(in_tree) == len(set(in_tree))
    log = io.StringIO()
    run(tree, log=log)
    logged = {json.loads(line).get("path") for line in log.getvalue().splitlines()} - {None}
    assert logged and logged <= set(in_tree)
    fetch = next(i for i in data["roots"][0]["children"][1]["children"][0]["children"])
    assert fetch["kind"] == "subtree" and fetch["ports"]["part"] == "{part}"


def test_json_tells_each_node_category_as_btcpp_does():
    from hrc.orchestrator.export import to_json

    data = to_json(load(EVERY_BUILTIN))

    def categories(item: dict) -> dict[str, str]:
        return {item["type"]: item["category"]} | {
            t: c for child in item["children"] for t, c in categories(child).items()
        }

    found = categories(data["roots"][0])
    assert found["reactive_sequence"] == found["parallel"] == "control"
    assert found["retry"] == found["inverter"] == "decorator"
    assert found["check"] == found["contains"] == "condition"
    assert found["wait"] == found["set"] == "action"
    assert found["fetch"] == "subtree"


def test_json_gives_each_port_the_absolute_key_the_run_resolves_it_to():
    from hrc.orchestrator.export import to_json
    from hrc.orchestrator.node import Ref

    for tree in (load(EVERY_BUILTIN), load(DEMO), load_tree("assembly_demo")):
        items: dict[str, dict] = {}
        stack = list(to_json(tree)["roots"])
        while stack:
            item = stack.pop()
            items[item["path"]] = item
            stack.extend(item["children"])
        root = build_tree(tree, new_context(MemoryWorld(), tree, seed=0))
        checked = 0
        for behaviour in root.iterate():
            if not hasattr(behaviour, "_inputs"):
                continue  # a composite's own factory: no ports kept to compare with
            resolved = {p: v.key for p, v in behaviour._inputs.items() if isinstance(v, Ref)}
            resolved |= {p: k for p, k in behaviour._keys.items() if k}
            keys = {p: k for p, k in items[behaviour.path]["keys"].items() if isinstance(k, str)}
            assert keys == resolved, behaviour.path
            checked += 1
        assert checked
    demo = to_json(load(DEMO))["roots"][0]
    fetch = demo["children"][0]["children"][0]
    assert fetch["keys"] == {"part": "part", "done": "fetched"}
    inner_set = fetch["children"][0]["children"][1]
    assert inner_set["path"] == "/main/for_each/fetch/sequence/set"
    assert inner_set["keys"] == {"key": "fetched"}  # `done` of the instance is the outside's `fetched`
    every = to_json(load(EVERY_BUILTIN))["roots"][0]
    instance = next(c for c in every["children"] if c["type"] == "fetch")
    # literal ports (and defaults) are written to keys of the instance's own scope
    assert instance["keys"] == {
        "part": f"{instance['path']}/part",
        "tries": f"{instance['path']}/tries",
        "done": "got",
    }
