"""A new tree-file section, registered from this test module as a learner's package would register
its own: read with located errors, checked, in the schema, and part of the run through its
session's hooks — with no change to the core's reader, validation or command line."""

from __future__ import annotations

import textwrap
from typing import Any

import jsonschema
import pytest

from hrc.errors import Location, RegistryError, did_you_mean
from hrc.orchestrator import Input, Node, Registry, Status, TreeError, load_tree_text
from hrc.orchestrator.context_key import ContextKey
from hrc.orchestrator.node import Context
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.schema import tree_schema
from hrc.orchestrator.section import Reporter, RunSetup, Section, Session
from hrc.orchestrator.spec import NodeSpec, TreeSpec
from hrc.source import YSeq

#: The tally of the episode: counter name -> count.
TALLY: ContextKey[dict[str, int]] = ContextKey("tally")


class Tally(Session):
    """Counts from zero in every episode, reports each episode's counts and the run's totals."""

    def __init__(self, counters: list[str]):
        self.counters = counters
        self.calls: list[str] = []
        self.totals: dict[str, int] = {}

    def start_run(self, seed: int) -> None:
        self.calls.append(f"start_run {seed}")
        self.totals = dict.fromkeys(self.counters, 0)

    def start_episode(self, context: Context, seed: int) -> None:
        self.calls.append(f"start_episode {context.episode}")
        context.put(TALLY, dict.fromkeys(self.counters, 0))

    def end_episode(self, context: Context) -> None:
        self.calls.append(f"end_episode {context.episode}")
        counts = context.get(TALLY) or {}
        context.record["tally"] = counts
        for name, n in counts.items():
            self.totals[name] += n

    def end_run(self) -> dict[str, Any]:
        self.calls.append("end_run")
        return {"tally_totals": self.totals}


class TallySection(Section[list[str]]):
    """``tally: [counter, ...]``: counters that ``count`` nodes add to."""

    key = "tally"
    doc = "counters that count nodes add to, reported per episode"

    def read(self, value: object, loc: Location, tree: TreeSpec, report: Reporter) -> list[str] | None:
        if not isinstance(value, YSeq):
            report.error(loc, "'tally' must be a list of counter names", "e.g. tally: [apples, pears]")
            return None
        names = []
        for i, name in enumerate(value):
            if not isinstance(name, str) or name in tree.blackboard:
                report.error(value.where(i), f"bad counter {name!r}", "a name that is not a blackboard key")
            else:
                names.append(name)
        return names

    def check(self, value: list[str], tree: TreeSpec, registry: Registry, report: Reporter) -> None:
        if "count" not in registry:
            report.error(tree.root.loc if tree.root else Location(tree.file, 1, 1), "no 'count' node type")

    def schema(self) -> dict[str, Any]:
        return {"description": self.doc, "type": "array", "items": {"type": "string"}}

    def open(self, value: list[str] | None, setup: RunSetup) -> Session | None:
        return Tally(value) if value else None


class Count(Node):
    """Add one to a counter of the tree's ``tally:``."""

    type_name = "count"
    ports = (Input("counter", str, doc="the counter", static=True),)

    @staticmethod
    def check_tree(spec: NodeSpec, tree: TreeSpec, report: Reporter) -> None:
        declared = TallySection.of(tree) or []
        name = spec.params.get("counter")
        if isinstance(name, str) and name not in declared:
            hint = did_you_mean(name, declared) or "declare it under 'tally:'"
            report.error(spec.param_locs["counter"], f"no counter '{name}' in 'tally:'", hint)

    def update(self) -> Status:
        tally = self.context.get(TALLY)
        assert tally is not None
        tally[self.input("counter")] += 1
        return Status.SUCCESS


@pytest.fixture
def registry() -> Registry:
    registry = Registry.default().copy()
    registry.register_section(TallySection)
    registry.register(Count)
    return registry


TREE = """\
version: 1
name: counting
tally: [apples, pears]
root:
  sequence:
    - count: {counter: apples}
    - count: {counter: apples}
    - count: {counter: pears}
"""


def errors(text: str, registry: Registry) -> list[str]:
    with pytest.raises(TreeError) as info:
        load_tree_text(textwrap.dedent(text), file="t.yaml", registry=registry)
    return [str(d) for d in info.value.diagnostics]


def test_a_registered_section_is_read_into_the_tree(registry):
    tree = load_tree_text(TREE, registry=registry)
    assert TallySection.of(tree) == ["apples", "pears"]
    assert TallySection.of(load_tree_text("version: 1\nroot: always_success\n", registry=registry)) is None


def test_its_reader_reports_at_the_line_and_column(registry):
    found = errors("version: 1\nblackboard: {pears: 1}\ntally: 3\nroot: always_success\n", registry)
    assert found == [
        "t.yaml:3:8: error: 'tally' must be a list of counter names\n  hint: e.g. tally: [apples, pears]"
    ]
    found = errors(
        "version: 1\nblackboard: {pears: 1}\ntally: [apples, pears]\nroot: always_success\n", registry
    )
    assert found == ["t.yaml:3:17: error: bad counter 'pears'\n  hint: a name that is not a blackboard key"]


def test_a_node_types_check_against_the_section_has_a_did_you_mean(registry):
    found = errors(TREE.replace("{counter: pears}", "{counter: paers}"), registry)
    assert found == ["t.yaml:8:24: error: no counter 'paers' in 'tally:'\n  hint: did you mean 'pears'?"]


def test_the_sections_own_check_runs_with_the_tree(registry):
    bare = Registry.default().copy()
    bare.register_section(TallySection)
    found = errors("version: 1\ntally: [apples]\nroot: always_success\n", bare)
    assert found == ["t.yaml:3:7: error: no 'count' node type"]


def test_a_misspelt_section_is_told_apart_from_the_registered_ones(registry):
    found = errors(TREE.replace("tally:", "taly:"), registry)
    assert found[0] == "t.yaml:3:1: error: unknown section 'taly'\n  hint: did you mean 'tally'?"
    # without the section registered, the key is not a section at all
    plain = Registry.default().copy()
    plain.register(Count)
    assert errors(TREE, plain)[0].startswith("t.yaml:3:1: error: unknown section 'tally'")


def test_the_session_takes_part_in_the_run(registry):
    tree = load_tree_text(TREE, registry=registry)
    runner = Runner(tree, registry=registry)
    result = runner.run(episodes=2, seed=5)
    assert result.ok
    assert [e["tally"] for e in result.report()["episodes"]] == [{"apples": 2, "pears": 1}] * 2
    assert result.report()["world"]["tally_totals"] == {"apples": 4, "pears": 2}
    tally = runner.session(Tally)
    assert tally is not None
    assert tally.calls == [
        "start_run 5",
        "start_episode 0",
        "end_episode 0",
        "start_episode 1",
        "end_episode 1",
        "end_run",
    ]


def test_the_schema_has_the_sections_fragment(registry):
    schema = tree_schema(registry)
    assert schema["properties"]["tally"] == TallySection().schema()
    validator = jsonschema.Draft7Validator(schema)
    assert validator.is_valid({"version": 1, "tally": ["apples"], "root": {"count": {"counter": "apples"}}})
    assert not validator.is_valid({"version": 1, "tally": "apples", "root": "always_success"})


def test_a_section_key_is_new_and_not_one_of_the_cores(registry):
    with pytest.raises(RegistryError, match="already registered"):
        registry.register_section(TallySection)

    class Root(TallySection):
        key = "root"

    with pytest.raises(RegistryError, match="must be a new identifier"):
        registry.register_section(Root)


def test_a_plugin_section_must_be_named_like_its_key(monkeypatch):
    from importlib import metadata

    import hrc.orchestrator.registry as registry_module

    misnamed = metadata.EntryPoint(
        "tallies", "test_sections:TallySection", registry_module.SECTIONS_ENTRY_POINT_GROUP
    )
    monkeypatch.setattr(registry_module.metadata, "entry_points", lambda group: [misnamed])
    monkeypatch.setattr(misnamed.__class__, "load", lambda self: TallySection)
    registry = Registry()
    registry.load_section_entry_points()
    assert registry.section("tally") is None and registry.section("tallies") is None
    assert registry.problems == [
        "plug-in section 'tallies' from ? (test_sections:TallySection): "
        "entry point is named 'tallies' but the section is 'tally'"
    ]


def test_the_complete_example_of_docs_extending_runs():
    from pathlib import Path

    text = (Path(__file__).parents[1] / "docs" / "extending.md").read_text(encoding="utf-8")
    example = text.split("## A tree-file section", 1)[1].split("```python\n", 1)[1].split("```", 1)[0]
    exec(compile(example, "docs/extending.md", "exec"), {"__name__": "docs_example"})  # asserts inside
