"""Validation before anything runs: every problem of a file, with its exact line and a hint."""

from __future__ import annotations

from pathlib import Path

import pytest
from conftest import DATA, errors_of

from hrc.orchestrator import TreeError, load_tree


def diagnostics(path: Path) -> list[str]:
    with pytest.raises(TreeError) as info:
        load_tree(path)
    return [str(d) for d in info.value.diagnostics]


def test_all_problems_of_a_file_are_reported_in_one_pass_with_exact_lines():
    path = DATA / "broken" / "many_errors.yaml"
    found = diagnostics(path)
    where = [d.split(": error: ")[0].split(":", 1)[1] for d in found]  # "LINE:COL"
    assert where == ["6:3", "7:23", "8:7", "8:14", "9:20", "10:7", "12:7", "16:18", "18:18", "21:7"]
    text = "\n".join(found)
    assert "unknown node type 'sequnce'\n  hint: did you mean 'sequence'?" in text
    assert "bad value string 'soon' for port 'seconds' of 'wait'\n  hint: expected number" in text
    assert "unknown port 'secs' for 'wait'\n  hint: did you mean 'seconds'?" in text
    assert (
        "key 'prat' is read here but nothing in the tree gives it a value\n  hint: did you mean 'parts'?"
        in text
    )
    assert "'inverter' is a decorator: it takes one 'child:', not a list" in text
    assert "'for_each' is missing port 'as' (key)" in text
    assert "port 'seconds' of 'timeout' takes a literal value, not a reference" in text
    assert "duplicate node name 'twice' in the tree (first at line 19)" in text
    assert all(d.split(":")[0].endswith("broken/many_errors.yaml") for d in found)


def test_misindented_ports_point_at_the_node_with_a_fix():
    (only,) = diagnostics(DATA / "broken" / "indentation.yaml")
    assert only.endswith(
        "indentation.yaml:4:7: error: a node has exactly one key, its type; found 2: wait, seconds\n"
        "  hint: if 'seconds' is a port of 'wait', indent it under 'wait:'"
    )


def test_unsupported_version():
    (only,) = diagnostics(DATA / "broken" / "version.yaml")
    assert "version.yaml:1:10: error: unsupported version 2" in only


def test_missing_version():
    assert errors_of("name: x\nroot: always_success\n")[0].startswith("t.yaml:1:1: error: missing 'version'")


def test_subtree_recursion_through_another_subtree():
    (only,) = diagnostics(DATA / "broken" / "recursion.yaml")
    assert "recursion.yaml:8:34: error: subtree 'a' instantiates itself: a -> b -> a" in only


def test_direct_self_recursion():
    found = errors_of(
        """\
        version: 1
        subtrees:
          again:
            root: {sequence: [always_success, again]}
        root: again
        """
    )
    assert found == [
        "t.yaml:4:39: error: subtree 'again' instantiates itself: again -> again\n"
        "  hint: trees are finite: use repeat, repeat_until, loop or for_each to do something several times"
    ]


def test_include_cycle_is_detected():
    (only,) = diagnostics(DATA / "include" / "cycle_a.yaml")
    assert "cycle_b.yaml:2:11: error: include cycle: cycle_a.yaml -> cycle_b.yaml -> cycle_a.yaml" in only


def test_unknown_section_gets_did_you_mean():
    found = errors_of("version: 1\nblackbord: {}\nroot: always_success\n")
    assert found == ["t.yaml:2:1: error: unknown section 'blackbord'\n  hint: did you mean 'blackboard'?"]


def test_names_from_other_libraries_get_a_hint():
    found = errors_of("version: 1\nroot:\n  fallback: [always_success]\n")
    assert found == ["t.yaml:3:3: error: unknown node type 'fallback'\n  hint: did you mean 'selector'?"]


def test_bad_reference_syntax():
    found = errors_of("version: 1\nroot:\n  wait: {seconds: '{ t }'}\n")
    assert found == [
        "t.yaml:3:19: error: malformed reference '{ t }'\n"
        "  hint: a reference is '{key}' with no spaces inside"
    ]


def test_a_key_read_is_fine_once_anything_writes_it():
    from hrc.orchestrator import load_tree_text

    tree = load_tree_text(
        "version: 1\nroot:\n  sequence:\n    - check: {key: n, value: 2}\n    - set: {key: n, value: 2}\n"
    )
    assert tree.root is not None


def test_keys_given_by_the_caller_are_known():
    from hrc.orchestrator import load_tree_text

    text = "version: 1\nroot:\n  check: {key: speed, op: '>', value: 0}\n"
    with pytest.raises(TreeError):
        load_tree_text(text)
    assert load_tree_text(text, blackboard_keys=["speed"]).root is not None


def test_leaf_with_children_and_composite_without():
    found = errors_of("version: 1\nroot:\n  sequence:\n    - wait: [always_success]\n    - selector: []\n")
    assert found == [
        "t.yaml:4:7: error: 'wait' is a leaf and takes no children",
        "t.yaml:4:7: error: 'wait' is missing port 'seconds' (number)\n"
        "  hint: seconds: simulated seconds to wait",
        "t.yaml:5:7: error: 'selector' has no children\n  hint: give it a list of nodes under 'children:'",
    ]


def test_parallel_threshold_checked_against_children():
    found = errors_of(
        "version: 1\nroot:\n  parallel:\n    success: 3\n    children: [always_success, running]\n"
    )
    assert found == [
        "t.yaml:4:14: error: bad value integer 3 for port 'success'\n"
        "  hint: expected 'all', 'one' or a number from 1 to 2"
    ]


def test_choices_and_minimum():
    found = errors_of(
        "version: 1\nroot:\n  sequence:\n    - check: {key: k, op: '=>'}\n"
        "    - retry: {attempts: 0, child: running}\nblackboard: {k: 1}\n"
    )
    assert "t.yaml:4:27: error: bad value string '=>' for port 'op' of 'check'" in found[0]
    assert "expected one of 'exists', '=='" in found[0]
    assert (
        "t.yaml:5:25: error: bad value integer 0 for port 'attempts' of 'retry'\n"
        "  hint: expected a value >= 1" in found[1]
    )


def test_subtree_instance_ports_are_checked():
    found = errors_of(
        """\
        version: 1
        subtrees:
          fetch:
            ports:
              part: {type: string}
            root: {wait: {seconds: 1}}
        root:
          sequence:
            - fetch: {prat: base}
            - fetch: {part: 3}
        """
    )
    assert found == [
        "t.yaml:9:7: error: subtree 'fetch' is missing port 'part'\n  hint: declared at line 5",
        "t.yaml:9:15: error: unknown port 'prat' for subtree 'fetch'\n  hint: did you mean 'part'?",
        "t.yaml:10:21: error: bad value integer 3 for port 'part' of subtree 'fetch'",
    ]


def test_subtree_has_its_own_key_namespace():
    found = errors_of(
        """\
        version: 1
        blackboard: {speed: 1.0}
        subtrees:
          go:
            root: {check: {key: speed, op: '>', value: 0}}
        root: go
        """
    )
    assert (
        "t.yaml:5:25: error: key 'speed' is read here but nothing in the subtree 'go' gives it a value"
        in found[0]
    )


def test_subtree_shadowing_a_node_type_and_defined_twice():
    found = errors_of(
        """\
        version: 1
        include: [library.yaml]
        subtrees:
          wait:
            root: always_success
          fetch:
            root: always_success
        root: always_success
        """,
        base_dir=DATA / "include",
    )
    assert any("t.yaml:4:3: error: subtree 'wait' has the name of a node type" in f for f in found)
    assert any("t.yaml:6:3: error: subtree 'fetch' is defined twice (also at" in f for f in found)


def test_missing_include_is_reported_at_its_line():
    found = errors_of("version: 1\ninclude: [nope.yaml]\nroot: always_success\n", base_dir=DATA)
    assert found[0].startswith("t.yaml:2:11: error: included file 'nope.yaml' not found")


def test_subtree_expansion_is_bounded():
    subtrees = ["  s0:\n    root: always_success"]
    for i in range(1, 12):  # each level instantiates the one below 4 times: 4**11 nodes
        prev = f"s{i - 1}"
        subtrees.append(f"  s{i}:\n    root: {{sequence: [{prev}, {prev}, {prev}, {prev}]}}")
    text = "version: 1\nsubtrees:\n" + "\n".join(subtrees) + "\nroot: s11\n"
    found = errors_of(text)
    assert len(found) == 1 and "expands to more than" in found[0]


def test_shorthand_for_a_single_required_port():
    from hrc.orchestrator import load_tree_text

    tree = load_tree_text("version: 1\nroot:\n  wait: 0.5\n")
    assert tree.root is not None and tree.root.params == {"seconds": 0.5}
    found = errors_of("version: 1\nroot:\n  set: 3\n")
    assert found[0] == (
        "t.yaml:3:8: error: 'set' takes its ports as a mapping, not a bare value 3\n"
        "  hint: write 'set: {port: value}'; its ports are: key, value"
    )


def test_subtree_port_default_must_match_its_type():
    found = errors_of(
        "version: 1\nsubtrees:\n  s:\n    ports:\n      n: {type: integer, default: many}\n"
        "    root: always_success\nroot: s\n"
    )
    assert found == ["t.yaml:5:35: error: default 'many' of port 'n' is not of its type integer"]


def test_a_policy_parameter_naming_an_option_the_choose_node_lacks_is_located(tmp_path):
    """ERAO's prior names a sub-action: a misspelt one is found when the tree is validated, at the
    policy's line, not when the layer first chooses."""
    from hrc.orchestrator.treefile import builtin_trees_dir

    text = (builtin_trees_dir() / "birdhouse_handover.yaml").read_text()
    bad = text.replace("prior: {fear: stop}", "prior: {fear: halt}")
    assert bad != text
    tree = tmp_path / "birdhouse.yaml"
    tree.write_text(bad)
    with pytest.raises(TreeError) as info:
        load_tree(str(tree))
    line = next(i for i, t in enumerate(bad.splitlines(), 1) if "prior: {fear: halt}" in t)
    message = str(info.value)
    assert f"birdhouse.yaml:{line}:" in message and "'halt' is not one of" in message
    assert "choose node at line" in message
