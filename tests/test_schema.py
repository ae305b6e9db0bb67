"""The JSON Schema of tree files: valid for draft-07, and agreeing with the loader."""

from __future__ import annotations

import json
import textwrap
from pathlib import Path

import jsonschema
import pytest
import yaml

from hrc.orchestrator import Input, Node, Output, Registry, Status, TreeError, load_tree_text
from hrc.orchestrator.schema import schema_json, tree_schema
from hrc.orchestrator.treefile import tree_keys

TREES = Path(__file__).resolve().parent.parent / "trees"


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft7Validator:
    return jsonschema.Draft7Validator(tree_schema())


def loads(text: str) -> bool:
    try:
        load_tree_text(text)
    except TreeError:
        return False
    return True


GOOD_TREES = [
    (Path(__file__).resolve().parent / "data" / "demo.yaml").read_text(),
    """\
    version: 1
    description: shorthands and bare names
    blackboard: {n: 3, ready: null}
    root:
      reactive_selector:
        - guard: {key: ready, op: exists, child: {wait: 0.5}}
        - check: n
        - retry: {attempts: 2, child: {always_failure: part_missing}}
        - timeout: {seconds: 1, child: {wait_for: {key: n, op: ">=", value: 3}}}
        - always_success
        - always_failure: null
    """,
    """\
    version: 1
    name: library
    include: []
    subtrees:
      fetch:
        doc: fetch a part
        ports:
          part: {default: bolt}
          count: {type: integer, default: 1}
          got: {direction: out}
          anything: null
        root: {set: {key: got, value: "{part}"}}
      twice:
        root: {repeat: {times: 2, child: {fetch: {name: one fetch, count: 2, anything: [1]}}}}
    """,
]


@pytest.mark.parametrize("text", GOOD_TREES)
def test_good_trees_are_valid(validator, text):
    text = textwrap.dedent(text)
    assert loads(text)
    errors = [e.message for e in validator.iter_errors(yaml.safe_load(text))]
    assert errors == []


def test_every_shipped_tree_is_valid(validator):
    for path in sorted(TREES.glob("*.yaml")):
        doc = yaml.safe_load(path.read_text(encoding="utf-8"))
        errors = [f"{list(e.absolute_path)}: {e.message}" for e in validator.iter_errors(doc)]
        assert errors == [], path


def test_the_schema_is_a_valid_draft_7_schema():
    schema = tree_schema()
    assert schema["$schema"] == "http://json-schema.org/draft-07/schema#"
    jsonschema.Draft7Validator.check_schema(schema)
    assert json.loads(schema_json()) == schema


def test_the_top_level_has_exactly_the_sections_of_a_tree_file(validator):
    schema = tree_schema()
    assert list(schema["properties"]) == list(tree_keys())
    assert schema["additionalProperties"] is False
    assert schema["required"] == ["version"]
    assert schema["properties"]["version"]["const"] == 1
    assert not validator.is_valid({"version": 1, "root": "always_success", "roots": "always_success"})
    assert not validator.is_valid({"root": "always_success"})
    assert not validator.is_valid({"version": 2, "root": "always_success"})
    assert not validator.is_valid({"version": True, "root": "always_success"})


# Roots that the loader rejects for what they are (not for how keys flow), with what is wrong.
BAD_ROOTS = {
    "unknown port on a built-in": "{wait: {secs: 1}}",
    "missing child on a decorator": "{inverter: {}}",
    "a list given to a decorator": "{inverter: [running]}",
    "wrong literal type": '{wait: {seconds: "soon"}}',
    "below the minimum": "{wait: {seconds: -1}}",
    "a bool for a number": "{wait: {seconds: true}}",
    "a float for an integer": "{retry: {attempts: 2.5, child: running}}",
    "a reference for a static port": '{timeout: {seconds: "{n}", child: running}}',
    "a malformed reference": '{wait: {seconds: "{ n }"}}',
    "not one of the choices": "{check: {key: n, op: gt, value: 1}}",
    "a bad key name": "{set: {key: 'two words', value: 1}}",
    "a missing required port": "{set: {key: x}}",
    "a leaf with a required port, bare": "wait",
    "a composite, bare": "sequence",
    "a composite with no children": "{sequence: []}",
    "a composite given one child": "{sequence: {child: running}}",
    "a leaf given children": "{always_success: [running]}",
    "a bad parallel threshold": "{parallel: {success: some, children: [running]}}",
    "a bad node name": "{running: {name: a/b}}",
    "a list for a number": "{wait: [1]}",
    "children under a subtree instance": "{fetch: {child: running}}",
    "a malformed reference to a subtree port": '{fetch: {part: "{ n }"}}',
    "two node types in one node": "{wait: 1, running: null}",
}


@pytest.mark.parametrize("root", BAD_ROOTS.values(), ids=BAD_ROOTS.keys())
def test_bad_nodes_are_rejected_as_the_loader_rejects_them(validator, root):
    text = (
        "version: 1\nblackboard: {n: 1}\n"
        "subtrees:\n  fetch:\n    ports: {part: {default: 1}}\n    root: always_success\n"
        f"root: {root}\n"
    )
    assert not loads(text)
    assert not validator.is_valid(yaml.safe_load(text))


@pytest.mark.parametrize(
    "section",
    [
        "blackboard: {'two words': 1}",
        "subtrees: {sequence: {root: running}}",  # the name of a node type
        "subtrees: {bad.name: {root: running}}",
        "subtrees: {s: {ports: {}}}",  # no root
        "subtrees: {s: {root: running, port: {}}}",
        "subtrees: {s: {root: running, ports: {p: {direction: sideways}}}}",
        "subtrees: {s: {root: running, ports: {p: {type: float}}}}",
        "subtrees: {s: {root: running, ports: {p: {direction: out, default: 1}}}}",
        "include: 3",
        "name: [a]",
    ],
)
def test_bad_sections_are_rejected(validator, section):
    text = f"version: 1\n{section}\nroot: always_success\n"
    assert not loads(text)
    assert not validator.is_valid(yaml.safe_load(text))


def test_port_schemas_carry_docs_defaults_and_references():
    definitions = tree_schema()["definitions"]
    wait = definitions["node.wait"]
    assert wait["description"] == Registry.default().get("wait").doc
    assert wait["required"] == ["wait"] and wait["additionalProperties"] is False
    mapping, _shorthand = wait["properties"]["wait"]["anyOf"]  # no null form: `seconds` is required
    assert mapping["required"] == ["seconds"]
    seconds = mapping["properties"]["seconds"]
    assert seconds["description"].startswith("simulated seconds to wait (number")
    assert seconds["anyOf"][0] == {"type": "number", "minimum": 0.0}
    assert seconds["anyOf"][1] == {"$ref": "#/definitions/key_ref"}
    check = definitions["node.check"]["properties"]["check"]["anyOf"][0]["properties"]
    assert check["op"]["default"] == "==" and "==" in check["op"]["enum"]
    assert "anyOf" not in check["op"]  # static: a literal only
    assert check["key"]["pattern"] == r"^(?:[A-Za-z_][A-Za-z0-9_.]*|\{[A-Za-z_][A-Za-z0-9_.]*\})$"
    assert definitions["key_ref"]["pattern"] == r"^\{[A-Za-z_][A-Za-z0-9_.]*\}$"
    bare = definitions["node_string"]["anyOf"][0]["enum"]
    assert {"always_success", "always_failure", "running"} <= set(bare)
    assert not {"wait", "sequence", "inverter", "check"} & set(bare)


def test_plugin_types_are_in_the_schema():
    class Beep(Node):
        """Beep a few times."""

        type_name = "beep"
        ports = (Input("times", int, 1, "how many beeps", minimum=1), Output("done", doc="set once beeped"))

        def update(self) -> Status:
            return Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(Beep, "test")
    validator = jsonschema.Draft7Validator(tree_schema(registry))
    assert tree_schema(registry)["definitions"]["node.beep"]["description"] == "Beep a few times."
    assert validator.is_valid({"version": 1, "root": {"beep": {"times": 2, "done": "beeped"}}})
    assert validator.is_valid({"version": 1, "root": {"sequence": ["beep", {"beep": None}]}})
    assert not validator.is_valid({"version": 1, "root": {"beep": {"times": 0}}})
    assert not validator.is_valid({"version": 1, "root": {"beep": {"loud": True}}})
    # without the plug-in, `beep` can only be a subtree instance, and any ports go
    builtins_only = jsonschema.Draft7Validator(tree_schema())
    assert builtins_only.is_valid({"version": 1, "root": {"beep": {"loud": True}}})


def test_the_knowledge_section_takes_agent_property_target_triples(validator):
    base = {"version": 1, "root": "always_success"}
    good = {"relations": [["robot", "pick_place", "heater"]], "places": {"heater": "place_heater"}}
    assert validator.is_valid({**base, "knowledge": good})
    assert not validator.is_valid({**base, "knowledge": {"relations": [["robbot", "pick_place", "heater"]]}})
    assert not validator.is_valid({**base, "knowledge": {"relations": [["robot", "pick_place"]]}})
    assert not validator.is_valid({**base, "knowledge": {"relation": []}})
