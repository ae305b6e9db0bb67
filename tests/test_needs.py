"""A tree whose nodes need a world it is not given (skills without a scene) is refused before it
runs, at each node's line, with the fix in the tree file's own terms; ``hrc validate`` warns."""

from __future__ import annotations

from pathlib import Path

from cli_run import hrc
from fake_world import FakeWorld

from hrc.orchestrator import MemoryWorld, load_tree_text
from hrc.orchestrator.needs import MAX_NAMED, unmet_needs

SKILLS = """\
version: 1
name: noscene
subtrees:
  fetch:
    root:
      pick: {part: cube}
  unused:
    root:
      face: {expression: happy}
root:
  sequence:
    children:
      - wait: {seconds: 0.1}
      - fetch: {}
      - place: {part: cube, place: bin}
"""


def test_each_node_that_needs_a_robot_world_is_named_at_its_line():
    tree = load_tree_text(SKILLS, file="t.yaml")
    problems = [str(p) for p in unmet_needs(tree, MemoryWorld())]
    # the subtree the tree runs is looked into; the one it never instantiates is not
    assert problems == [
        "t.yaml:15:9: error: 'place' needs a scene (RobotWorld), and the world here is MemoryWorld\n"
        "  hint: give the tree a 'scene:', or run it with --scene NAME",
        "t.yaml:6:7: error: 'pick' needs a scene (RobotWorld), and the world here is MemoryWorld\n"
        "  hint: give the tree a 'scene:', or run it with --scene NAME",
    ]
    assert unmet_needs(tree, FakeWorld()) == []  # a robot world: nothing unmet
    plain = load_tree_text("version: 1\nname: w\nroot: {wait: {seconds: 1}}\n")
    assert unmet_needs(plain, MemoryWorld()) == []  # nothing that needs a robot


def test_past_a_few_nodes_the_rest_are_counted():
    many = "version: 1\nname: many\nroot:\n  sequence:\n    children:\n" + "      - gaze: {target: t}\n" * 8
    problems = unmet_needs(load_tree_text(many), MemoryWorld())
    assert len(problems) == MAX_NAMED and problems[-1].message.endswith("(and 3 more such nodes)")


def test_hrc_run_refuses_it_with_exit_2_and_validate_warns(tmp_path: Path, capsys):
    tree = tmp_path / "t.yaml"
    tree.write_text(SKILLS)
    code, out, err = hrc(capsys, "run", str(tree))
    assert code == 2 and out == "" and f"{tree}:15:9: error: 'place' needs a scene" in err
    code, out, err = hrc(capsys, "validate", str(tree))
    assert code == 0 and out.startswith(f"{tree}: ok")
    assert f"{tree}:15:9: warning: 'place' needs a scene" in err


def test_an_xml_tree_is_told_what_to_add_in_xml_terms(tmp_path: Path, capsys):
    yaml_tree = tmp_path / "t.yaml"
    yaml_tree.write_text("version: 1\nname: t\nroot:\n  pick: {part: cube}\n")
    xml = tmp_path / "t.xml"
    assert hrc(capsys, "convert", str(yaml_tree), "--to", "btcpp", "--out", str(xml))[0] == 0
    code, _, err = hrc(capsys, "run", str(xml))
    assert code == 2 and f"{xml}:" in err and "error: 'pick' needs a scene" in err
    assert f'give {xml} a scene: <hrc version="1">scene: NAME</hrc> inside its <root>' in err
    assert f"or a sidecar {tmp_path / 't.hrc.yaml'} beside it with 'scene: NAME'" in err
