"""BT.CPP XML that an attacker or an unlucky user writes: every input is refused at its location
with exit 2, never a traceback (issue 24), as the same input in YAML is."""

from __future__ import annotations

import re

import pytest
from cli_run import hrc

from hrc.orchestrator.export import to_btcpp
from hrc.orchestrator.treefile import load_tree

BIG = "9" * 5000  # past the 4300 digits Python converts


@pytest.fixture(scope="module")
def demo() -> str:
    """The assembly demo as ``hrc show --format btcpp`` writes it."""
    return to_btcpp(load_tree("assembly_demo"))


def located(tmp_path, capsys, text: str) -> tuple[str, list[tuple[int, int]]]:
    """Validate ``text`` as a file: exit 2, no traceback; its error output and the (line, col)s."""
    path = tmp_path / "t.xml"
    path.write_text(text)
    code, _, err = hrc(capsys, "validate", str(path))
    assert code == 2, err
    assert "Traceback" not in err and "Error:" not in err.split("error:")[0]
    return err, [(int(a), int(b)) for a, b in re.findall(r"t\.xml:(\d+):(\d+): error", err)]


def where(text: str, needle: str) -> tuple[int, int]:
    """The 1-based line and column just after ``needle`` in ``text``."""
    at = text.index(needle) + len(needle)
    line = text.count("\n", 0, at) + 1
    return line, at - (text.rfind("\n", 0, at) + 1) + 1


@pytest.mark.parametrize(
    "old, new",
    [
        ('msec="500"', f'msec="{BIG}"'),  # a Sleep's msec
        ('num_attempts="2"', f'num_attempts="{BIG}"'),  # a RetryUntilSuccessful's attempts
        ('success_count="2"', f'success_count="{BIG}"'),  # a Parallel's count
        ('<hrc version="1">', f'<hrc version="{BIG}">'),  # the file format's version
        ('op="==" value="true"', f'op="==" value="{BIG}"'),  # an hrc node's port, read as YAML reads it
    ],
)
def test_an_integer_of_thousands_of_digits_is_refused_at_its_attribute(tmp_path, capsys, demo, old, new):
    text = demo.replace(old, new, 1)
    err, locations = located(tmp_path, capsys, text)
    assert "number too large (5000 characters)" in err
    assert where(text, new[: new.index(BIG)]) in locations  # at the number's first digit


def test_an_integer_of_thousands_of_digits_in_the_starting_blackboard_is_refused(tmp_path, capsys, demo):
    script = re.search(r"code=\"parts := ('[^']*')\"", demo)
    assert script is not None
    err, _ = located(tmp_path, capsys, demo.replace(script.group(1), BIG))
    assert "number too large" in err


@pytest.mark.parametrize(
    "loop",
    [
        f'<LoopInt queue="1;{BIG}">',  # a LoopNode's literal queue, item by item
        f'<LoopDouble queue="0.5;{BIG}">',
        '<LoopInt queue="{q}">',  # its starting list, a Script's queue text
    ],
)
def test_a_queue_item_of_thousands_of_digits_is_refused(tmp_path, capsys, loop):
    script = f'<Sequence name="hrc_start"><Script name="hrc_blackboard" code="q := \'1;{BIG}\'"/>'
    tag = loop[1 : loop.index(" ")]
    text = (
        f'<root BTCPP_format="4"><BehaviorTree ID="t">{script}\n  {loop}<AlwaysSuccess/></{tag}>'
        "</Sequence></BehaviorTree></root>"
    )
    err, locations = located(tmp_path, capsys, text)
    assert "number too large (5000 characters)" in err
    needle = 'queue="' if "{q}" not in loop else 'code="'
    assert where(text, needle) in locations  # at the attribute that holds it


@pytest.mark.parametrize("depth", [200_000, 65])
def test_json_nested_too_deep_is_refused(tmp_path, capsys, demo, depth):
    script = re.search(r"code=\"parts := ('[^']*')\"", demo)
    assert script is not None
    err, _ = located(
        tmp_path, capsys, demo.replace(script.group(1), "'json:" + "[" * depth + "]" * depth + "'")
    )
    assert "nests deeper than 64 levels" in err


def test_json_nested_64_deep_is_read(tmp_path, capsys, demo):
    script = re.search(r"code=\"parts := ('[^']*')\"", demo)
    assert script is not None
    path = tmp_path / "t.xml"
    path.write_text(demo.replace(script.group(1), "'json:" + "[" * 63 + '["a"]' + "]" * 63 + "'"))
    code, _, err = hrc(capsys, "validate", str(path))
    # read: a type check may still refuse a list of lists for 'parts', but not its depth
    assert code in (0, 2) and "nests deeper" not in err and "Traceback" not in err, err


def test_an_empty_start_sequence_is_refused_at_its_line(tmp_path, capsys, demo):
    text = re.sub(
        r'<Sequence name="hrc_start">.*?</Parallel>\s*</Sequence>',
        '<Sequence name="hrc_start"></Sequence>',
        demo,
        flags=re.S,
    )
    err, locations = located(tmp_path, capsys, text)
    assert "the hrc_start Sequence is empty" in err
    assert where(text, '<Sequence name="hrc_start">')[0] in [line for line, _ in locations]


def test_an_element_of_twenty_thousand_attributes_is_told_in_a_screen(tmp_path, capsys, demo):
    # each attribute is located in one pass over its tag (it was a search per attribute: 48 s);
    # the time is benchmarks/xml.py's xml_validate_s_per_mb
    many = " ".join(f'a{i}="v"' for i in range(20_000))
    text = demo.replace('<Sleep msec="500" />', f'<Sleep msec="500" {many} />', 1)
    err, locations = located(tmp_path, capsys, text)
    assert err.count(": error:") == 100 and "... and 19900 more\n20000 errors" in err
    assert locations[0] == where(text, ' a0="')  # the first attribute's value, where it is
    assert locations[99] == where(text, ' a99="')


def test_a_huge_tree_without_subtrees_is_not_said_to_expand_through_them(tmp_path, capsys):
    nodes = "<AlwaysSuccess/>" * 55_000
    text = f'<root BTCPP_format="4"><BehaviorTree ID="t"><Sequence>{nodes}</Sequence></BehaviorTree></root>'
    err, _ = located(tmp_path, capsys, text)
    assert "the tree has more than 50000 nodes" in err and "through its subtrees" not in err


def test_a_file_in_the_encoding_its_declaration_names_is_read(tmp_path, capsys, demo):
    # an ISO-8859-1 file was refused as "invalid token": expat was told UTF-8 whatever it said
    text = demo.replace('encoding="UTF-8"', 'encoding="ISO-8859-1"').replace(
        'name="confirm"', 'name="confirmé"'
    )
    path = tmp_path / "latin1.xml"
    path.write_bytes(text.encode("latin-1"))
    assert load_tree(str(path)).root is not None
    assert any(node.label == "confirmé" for node in load_tree(str(path)).root.walk())
    code, out, err = hrc(capsys, "validate", str(path))
    assert code == 0 and out.endswith("ok (10 nodes, 1 subtrees)\n"), err
