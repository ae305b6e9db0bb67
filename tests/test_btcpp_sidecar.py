"""A tree's XML saved without hrc's <hrc> element keeps its scene and sections in TREE.hrc.yaml."""

from __future__ import annotations

import re

import pytest

from hrc.orchestrator import TreeError, load_tree, run
from hrc.orchestrator.btcpp.reader import sidecar_path
from hrc.orchestrator.cli import main
from hrc.orchestrator.export import to_btcpp
from hrc.scenes.world import MujocoWorld

SECTIONS = re.compile(r"\s*<hrc[\s\S]*?</hrc>")


def xml_without_hrc(tmp_path, name: str = "pick_and_handover"):
    """The shipped tree's XML as an editor that drops <hrc> would save it."""
    text = to_btcpp(load_tree(name))
    assert "<hrc" in text
    path = tmp_path / f"{name}.xml"
    path.write_text(SECTIONS.sub("", text))
    return path


def test_the_sidecar_is_named_after_the_xml_file():
    assert str(sidecar_path("trees/demo.xml")) == "trees/demo.hrc.yaml"


def test_without_hrc_or_a_sidecar_the_scene_is_gone(tmp_path):
    assert load_tree(xml_without_hrc(tmp_path)).scene is None


def test_a_sidecar_gives_the_scene_and_the_sections_back_and_the_tree_runs(tmp_path):
    path = xml_without_hrc(tmp_path)
    sidecar_path(path).write_text("scene: workcell_demo\nparticipant: people/p.yaml\n")
    (tmp_path / "people").mkdir()
    (tmp_path / "people" / "p.yaml").write_text("model: scripted\n")  # beside the sidecar's tree
    tree = load_tree(path)
    assert tree.scene == "workcell_demo"
    world = MujocoWorld("workcell_demo", physics="kinematic")
    result = run(tree, world=world)
    assert result.ok and world.in_person_hand("block_red")


def test_a_bad_name_in_the_sidecar_is_an_error_at_its_line(tmp_path):
    path = xml_without_hrc(tmp_path)
    sidecar_path(path).write_text("# the scene\nscene: workcel_demo\n")
    with pytest.raises(TreeError) as err:
        load_tree(path)
    (diagnostic,) = err.value.diagnostics
    assert diagnostic.location.file == str(sidecar_path(path)) and diagnostic.location.line == 2
    assert "unknown scene 'workcel_demo'" in diagnostic.message


@pytest.mark.parametrize(
    ("sidecar", "message"),
    [
        ("root: always_success\n", "'root' comes from the XML's trees, not from the sidecar"),
        ("- scene\n", "a tree's sidecar holds a YAML mapping"),
    ],
)
def test_a_sidecar_that_is_not_sections_is_refused(tmp_path, sidecar, message):
    path = xml_without_hrc(tmp_path)
    sidecar_path(path).write_text(sidecar)
    with pytest.raises(TreeError, match=re.escape(message)):
        load_tree(path)


def test_hrc_and_a_sidecar_together_are_refused(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text(to_btcpp(load_tree("pick_and_handover")))
    sidecar_path(path).write_text("scene: workcell_demo\n")
    with pytest.raises(TreeError, match=r"both <hrc> and .*t\.hrc\.yaml give this tree's sections"):
        load_tree(path)


def test_an_xml_tree_without_its_scene_is_told_the_fix_in_xml_terms(tmp_path):
    path = xml_without_hrc(tmp_path)
    episode = run(load_tree(path)).episodes[0]  # no scene: the plain clock, no robot
    assert episode.stop_reason == "error"
    assert f'give {path} a scene: <hrc version="1">scene: NAME</hrc> inside its <root>' in episode.error
    assert f"or a sidecar {tmp_path / 'pick_and_handover.hrc.yaml'} beside it" in episode.error
    yaml_tree = tmp_path / "t.yaml"
    yaml_tree.write_text("version: 1\nname: t\nroot: {go_home: {}}\n")
    assert "give the tree a 'scene:'" in run(load_tree(yaml_tree)).episodes[0].error


def test_convert_with_sidecar_writes_the_xml_without_hrc_and_the_sections_beside_it(tmp_path, capsys):
    out = tmp_path / "b.xml"
    assert main(["convert", "birdhouse_handover", "--to", "btcpp", "--out", str(out), "--sidecar"]) == 0
    assert "<hrc" not in out.read_text()
    sections = sidecar_path(out).read_text()
    assert "scene: birdhouse\n" in sections and "participant: cautious\n" in sections  # one key a line
    tree, shipped = load_tree(out), load_tree("birdhouse_handover")
    assert (tree.scene, tree.sections.keys(), tree.blackboard) == (
        shipped.scene,
        shipped.sections.keys(),
        shipped.blackboard,
    )
    # converted again without --sidecar, the file has <hrc> and the old sidecar beside it: said
    assert main(["convert", "birdhouse_handover", "--to", "btcpp", "--out", str(out)]) == 0
    assert "b.hrc.yaml beside it gives the sections too" in capsys.readouterr().err
    assert main(["convert", "birdhouse_handover", "--to", "yaml", "--sidecar"]) == 2
    assert "--sidecar writes FILE.hrc.yaml beside --out FILE.xml" in capsys.readouterr().err
