"""Trees to and from BehaviorTree.CPP v4 XML (Groot2's format), checked against BT.CPP 4.10.0 itself.

The golden files in ``tests/data/btcpp/`` are what ``hrc show TREE --format btcpp`` writes for each
shipped tree; after a deliberate change of the exporter, write them again with::

    for t in trees/*.yaml; do hrc show $t --format btcpp --out tests/data/btcpp/$(basename $t .yaml).xml; done

The conformance tests run ``../shared/tools/btcpp``'s checker where it is built (its build.sh) and
skip, saying so, where it is not.
"""

from __future__ import annotations

import io
import os
import subprocess
import textwrap
from pathlib import Path

import pytest
from test_export import DEMO, EVERY_BUILTIN  # the exporter's own test trees

from hrc.errors import RegistryError, TreeError
from hrc.orchestrator import MemoryWorld, Node, Registry, Status, load_tree, load_tree_text
from hrc.orchestrator.cli import main
from hrc.orchestrator.export import to_btcpp, to_yaml
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import open_world

HERE = Path(__file__).resolve().parent
TREES = HERE.parent / "trees"
GOLDEN = HERE / "data" / "btcpp"
SHIPPED = sorted(TREES.glob("*.yaml"))
BTCPP_CHECK = Path(os.environ.get("BTCPP_BUILD", "/tmp/btcpp-build")) / "btcpp_check"


def load(text: str, **kwargs):
    return load_tree_text(textwrap.dedent(text), **kwargs)


def checker(path: Path, *flags: str) -> str:
    """The checker's output on ``path``; the test is skipped where the checker is not built."""
    if not os.access(BTCPP_CHECK, os.X_OK):
        pytest.skip(f"the BehaviorTree.CPP checker is not built at {BTCPP_CHECK} (its build.sh)")
    out = subprocess.run([str(BTCPP_CHECK), *flags, "--quiet", str(path)], capture_output=True, text=True)
    return out.stdout + out.stderr


def warnings(output: str) -> list[str]:
    return [line for line in output.splitlines() if line.startswith(("WARN:", "NOTE:", "ERROR:"))]


def xml_file(tmp_path: Path, text: str, name: str = "tree.xml") -> Path:
    path = tmp_path / name
    path.write_text(textwrap.dedent(text))
    return path


# -- golden files -------------------------------------------------------------------------------
@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_export_of_each_shipped_tree_is_its_golden_file(path):
    golden = GOLDEN / f"{path.stem}.xml"
    assert to_btcpp(load_tree(path)) == golden.read_text(), (
        f"the export of {path.name} changed; if on purpose: hrc show {path} --format btcpp --out {golden}"
    )


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_each_golden_file_reads_back_as_the_same_tree(path, tmp_path):
    """XML -> tree -> XML is the identity, and so is XML -> YAML -> XML."""
    golden = GOLDEN / f"{path.stem}.xml"
    from_xml = load_tree(golden)
    assert to_btcpp(from_xml) == golden.read_text()
    yaml_file = tmp_path / f"{path.stem}.yaml"
    yaml_file.write_text(to_yaml(from_xml))
    from_yaml = load_tree(yaml_file)
    assert to_btcpp(from_yaml) == golden.read_text()
    original = load_tree(path)
    assert (from_yaml.name, from_yaml.scene, from_yaml.blackboard) == (
        original.name,
        original.scene,
        original.blackboard,
    )
    assert from_yaml.section_sources == original.section_sources


def event_log(tree, time_limit_s: float = 2.0) -> str:
    world = open_world(tree.scene, physics="kinematic") if tree.scene else MemoryWorld()
    stream = io.StringIO()
    Runner(tree, world=world, time_limit_s=time_limit_s, log=stream).run(1, seed=3)
    return stream.getvalue()


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_round_trip_yaml_xml_yaml_gives_the_same_event_log(path, tmp_path):
    xml = tmp_path / f"{path.stem}.xml"
    xml.write_text(to_btcpp(load_tree(path)))
    back = tmp_path / f"{path.stem}.yaml"
    back.write_text(to_yaml(load_tree(xml)))
    expected = event_log(load_tree(path))
    assert expected.count("\n") > 5
    assert event_log(load_tree(xml)) == expected
    assert event_log(load_tree(back)) == expected


# -- BT.CPP 4.10 reads the export as hrc means it -----------------------------------------------
#: The one reading of a not-yet-written key in the shipped trees that is meant: assembly_demo's
#: fetch_part waits (wait_for) for the person branch, which runs in parallel, to write the key.
MEANT = {"assembly_demo": ["fetch_part::9/wait_for::15 (wait_for): input port [key] reads {ready}"]}


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_btcpp_4_10_builds_and_ticks_every_shipped_tree_and_misreads_nothing(path):
    out = checker(GOLDEN / f"{path.stem}.xml", "--tick")
    assert "OK: createTree" in out and "FINAL: root status SUCCESS" in out, out
    left = [w for w in warnings(out) if not any(m in w for m in MEANT.get(path.stem, []))]
    assert not left, out  # no value read as a key, no unexported starting value, no missing model


def test_the_checker_sees_the_misreads_the_export_avoids(tmp_path):
    """The checks above can fail: the forms hrc wrote before are misread by BT.CPP."""
    old = xml_file(
        tmp_path,
        """\
        <root BTCPP_format="4" main_tree_to_execute="t">
          <BehaviorTree ID="t">
            <Sequence>
              <choose policy="p" observe='{"emotion":"{emotion}"}'><AlwaysSuccess/></choose>
              <check key="{parts}" value="x"/>
            </Sequence>
          </BehaviorTree>
          <TreeNodesModel>
            <Control ID="choose"><input_port name="policy"/><input_port name="observe"/></Control>
            <Condition ID="check"><input_port name="key"/><input_port name="value"/></Condition>
          </TreeNodesModel>
        </root>
        """,
    )
    out = checker(old, "--tick")
    assert 'input port [observe] reads {"emotion":"{emotion}"}' in out
    assert "input port [key] reads {parts}, which nothing has written yet" in out


def test_json_values_and_the_starting_blackboard_as_btcpp_keeps_them(tmp_path):
    tree = load(
        """\
        version: 1
        name: t
        blackboard: {parts: [a, b], count: 2, speed: 0.5, label: "it's", mood: null, ok: true}
        root:
          sequence:
            - choose:
                policy: p
                observe: {emotion: "{mood}"}
                children: [{set: {key: mood, value: {x: 1}}}, {check: {key: parts, op: in, value: [[a, b]]}}]
            - check: {key: label, value: "7"}
            - check: {key: count, value: 2}
            - check: {key: ok, value: "true"}
        policies:
          p: {kind: fixed}
        """
    )
    text = to_btcpp(tree)
    assert 'observe="json:{&quot;emotion&quot;:&quot;{mood}&quot;}"' in text
    assert "code=\"parts := 'json:[&quot;a&quot;,&quot;b&quot;]'; count := 2; speed := 0.5; label" in text
    assert '; ok := true"' in text
    # a Script's text cannot hold its quote: such a text is JSON, the quote escaped
    assert "label := 'json:&quot;it\\u0027s&quot;'" in text
    # texts that would read back as a number or a boolean in a port of any type are JSON
    assert 'value="json:&quot;7&quot;"' in text and 'value="json:&quot;true&quot;"' in text
    path = tmp_path / "t.xml"
    path.write_text(text)
    out = checker(path, "--tick")
    assert "OK: createTree" in out and not warnings(out), out
    back = load_tree(path)
    assert back.blackboard == tree.blackboard
    assert to_btcpp(back) == text


def test_literals_passed_to_subtree_ports_are_typed_as_btcpp_types_them(tmp_path):
    text = """\
        version: 1
        name: t
        subtrees:
          pause:
            ports: {length: {}}
            root: {wait: {seconds: "{length}"}}
        root: {pause: {length: 1}}
        """
    xml = to_btcpp(load(text))
    assert '<SubTree ID="pause" length="1.0" />' in xml  # wait's seconds is a double in BT.CPP
    path = tmp_path / "t.xml"
    path.write_text(xml)
    assert "OK: createTree" in checker(path)
    path.write_text(xml.replace('length="1.0"', 'length="1"'))
    assert "created with type [int] and, later type [double]" in checker(path)


def test_a_number_like_text_for_a_subtree_port_is_refused_with_its_place():
    tree = load(
        """\
        version: 1
        name: t
        subtrees:
          say:
            ports: {word: {type: string}}
            root: {set: {key: out, value: "{word}"}}
        root: {say: {word: "7"}}
        """
    )
    with pytest.raises(TreeError) as err:
        to_btcpp(tree)
    text = str(err.value)
    assert "<string>:7:" in text and "'7'" in text and "as a number" in text and "blackboard" in text


def test_a_plugin_type_written_by_id_under_a_reactive_sequence_is_wrapped(tmp_path):
    class Greifen(Node):
        """A plug-in type whose name is not an XML element's: it is written <Action ID="...">."""

        type_name = "greifen_ö"

        def update(self) -> Status:
            return Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(Greifen, "test")
    text = "version: 1\nname: t\nroot: {reactive_sequence: [greifen_ö, always_success]}\n"
    tree = load(text, registry=registry)
    xml = to_btcpp(tree, registry)
    assert '<Sequence name="hrc_wrap">\n        <Action ID="greifen_ö" />' in xml
    path = tmp_path / "t.xml"
    path.write_text(xml)
    out = checker(path, "--tick")
    assert "OK: createTree" in out and "FINAL: root status SUCCESS" in out, out
    assert to_btcpp(load_tree(path, registry=registry), registry) == xml
    # without the wrapper BT.CPP's own check of a ReactiveSequence refuses the file
    path.write_text(xml.replace('<Sequence name="hrc_wrap">', "").replace("</Sequence>\n", "", 1))
    assert "Unknown node type: Action" in checker(path)


# -- names BT.CPP refuses are refused when the tree is validated ---------------------------------
@pytest.mark.parametrize(
    ("name", "fix"), [("pick part", "pick_part"), ("v1.2", "v1_2"), ("a/b", "a_b"), ("Root", "Root_")]
)
def test_a_tree_name_btcpp_refuses_is_refused_with_a_did_you_mean(name, fix):
    with pytest.raises(TreeError) as err:
        load(f"version: 1\nname: '{name}'\nroot: always_success\n")
    assert "<string>:2:" in str(err.value) and f"did you mean '{fix}'?" in str(err.value)


def test_a_tree_named_by_its_file_gets_a_name_btcpp_takes(tmp_path):
    path = tmp_path / "my tree.v2.yaml"
    path.write_text("version: 1\nroot: always_success\n")
    assert load_tree(path).name == "my_tree_v2"


def test_a_subtree_port_with_a_dot_is_refused():
    with pytest.raises(TreeError) as err:
        load("version: 1\nname: t\nsubtrees:\n  s:\n    ports: {a.b: {}}\n    root: always_success\n")
    assert "<string>:5:13" in str(err.value) and "did you mean 'a_b'?" in str(err.value)


def test_a_plugin_type_with_a_dot_in_its_name_is_refused_at_registration():
    class Dotted(Node):
        type_name = "acme.grasp"

        def update(self) -> Status:
            return Status.SUCCESS

    with pytest.raises(RegistryError, match=r"'acme\.grasp'.*did you mean 'acme_grasp'"):
        Registry.default().copy().register(Dotted, "test")


# -- import ---------------------------------------------------------------------------------------
def test_a_tree_as_groot2_saves_it_validates_runs_and_converts(tmp_path, capsys):
    groot = GOLDEN / "groot_pick.xml"
    tree = load_tree(groot)
    assert tree.name == "MainTree"
    assert tree.subtrees["fetch"].doc == "Fetch a part, twice at most."
    assert [p.direction for p in tree.subtrees["fetch"].ports.values()] == ["in", "out"]
    result = Runner(tree, world=MemoryWorld()).run(1, seed=0)
    assert result.ok and result.episodes[0].blackboard["fetched"] == "ring"
    assert result.episodes[0].blackboard["count"] == 2  # an untyped value read as YAML reads it
    out = checker(groot, "--tick")
    assert "FINAL: root status SUCCESS" in out
    assert main(["convert", str(groot), "--to", "yaml", "--out", str(tmp_path / "pick.yaml")]) == 0
    assert main(["run", str(tmp_path / "pick.yaml"), "--quiet"]) == 0
    assert main(["validate", str(groot)]) == 0
    assert "groot_pick.xml: ok (9 nodes, 1 subtrees)" in capsys.readouterr().out


H, T = '<root BTCPP_format="4"><BehaviorTree ID="t">', "</BehaviorTree></root>"
BAD_IMPORTS = [
    # what the file says, the location, words of the message
    ('<root BTCPP_format="4"><BehaviorTree ID="t">\n  <Sequnce/>\n</BehaviorTree></root>', "2:3", "Sequnce"),
    (
        H + '\n  <AlwaysSuccess _skipIf="x"/>\n' + T,
        "2:27",
        "_skipIf",
    ),
    (
        '<root BTCPP_format="4"><BehaviorTree ID="t">\n<Switch2 variable="{v}"><AlwaysSuccess/>'
        "<AlwaysSuccess/><AlwaysSuccess/></Switch2></BehaviorTree></root>",
        "2:1",
        "no hrc equivalent",
    ),
    ('<root BTCPP_format="3"><BehaviorTree ID="t"><AlwaysSuccess/></BehaviorTree></root>', "1:21", "v3"),
    ('<root BTCPP_format="4"><BehaviorTree ID="t">\n<AlwaysSuccess>\n</root>', "3:3", "not well-formed"),
    (
        '<!DOCTYPE r [<!ENTITY a "aaaa">]>\n' + H + "&a;" + T,
        "1:13",
        "DTD",
    ),
    (
        H + '\n  <check key="{a}" value="json:[1,"/>\n' + T,
        "2:27",
        "bad JSON",
    ),
    (
        '<root BTCPP_format="4"><BehaviorTree ID="t">\n <Parallel success_count="2" failure_count="2">'
        "<AlwaysSuccess/><AlwaysSuccess/></Parallel></BehaviorTree></root>",
        "2:45",
        "failure_count",
    ),
    (
        '<root BTCPP_format="4" main_tree_to_execute="mian"><BehaviorTree ID="main"><AlwaysSuccess/>'
        "</BehaviorTree></root>",
        "1:46",
        "did you mean 'main'",
    ),
    (
        '<root BTCPP_format="4"><include path="other.xml"/><BehaviorTree ID="t"><AlwaysSuccess/>'
        "</BehaviorTree></root>",
        "1:24",
        "include",
    ),
    (
        H + '\n  <wait_for key="{a}" opp="=="/>\n' + T,
        "2:28",
        "did you mean 'op'",
    ),
]


DEEP = H + "<Inverter>" * 100 + "<AlwaysSuccess/>" + "</Inverter>" * 100 + T
BAD_IMPORTS.append((DEEP, "1:665", "deeper than"))


@pytest.mark.parametrize(("text", "where", "words"), BAD_IMPORTS, ids=[w for _, _, w in BAD_IMPORTS])
def test_import_refuses_what_has_no_meaning_in_hrc_at_its_place(tmp_path, capsys, text, where, words):
    path = xml_file(tmp_path, text)
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"tree.xml:{where}:" in err and words in err, err
    assert "Traceback" not in err


def test_convert_writes_btcpp_from_yaml_and_refuses_a_bad_file(tmp_path, capsys):
    out = tmp_path / "demo.xml"
    assert main(["convert", "assembly_demo", "--to", "btcpp", "--out", str(out)]) == 0
    assert out.read_text() == (GOLDEN / "assembly_demo.xml").read_text()
    assert main(["convert", str(tmp_path / "missing.xml"), "--to", "yaml"]) == 2
    assert "missing.xml" in capsys.readouterr().err


@pytest.mark.parametrize("text", [DEMO, EVERY_BUILTIN], ids=["demo", "every_builtin"])
def test_the_export_tests_trees_read_back_as_the_same_tree(tmp_path, text):
    """Every built-in and its BT.CPP mapping (loops and list nodes included) comes back as itself."""
    xml = to_btcpp(load(text))
    back = load_tree(xml_file(tmp_path, xml))
    assert to_btcpp(back) == xml
    assert back.blackboard == load(text).blackboard
    yaml_file = tmp_path / "back.yaml"
    yaml_file.write_text(to_yaml(back))
    assert to_btcpp(load_tree(yaml_file)) == xml
    types = {spec.type for spec in load(text).root.walk()}
    assert types <= {spec.type for spec in back.root.walk()}


def test_the_export_tests_trees_pass_the_checker(tmp_path):
    """test_export's trees: every built-in and its mapping build in BT.CPP; the demo also ticks
    to SUCCESS with no warning (EVERY_BUILTIN keeps running by design, so it is built, not ticked)."""
    every = xml_file(tmp_path, to_btcpp(load(EVERY_BUILTIN)), "every.xml")
    out = checker(every)
    assert "OK: createTree" in out and not warnings(out), out
    demo = xml_file(tmp_path, to_btcpp(load(DEMO)), "demo.xml")
    out = checker(demo, "--tick")
    assert "FINAL: root status SUCCESS" in out and not warnings(out), out
