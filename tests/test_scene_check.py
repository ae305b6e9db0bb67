"""A tree is checked against its scene before it runs: every literal part, place and frame name
and the scene's name itself, each error at FILE:LINE:COL with a did-you-mean."""

from __future__ import annotations

import textwrap

import pytest
from conftest import errors_of

from hrc.errors import TreeError
from hrc.orchestrator import Node, Registry, Status, cli, load_tree, load_tree_text, run, scene_names
from hrc.orchestrator.ports import REQUIRED, Input, Key, Port
from hrc.orchestrator.treefile import shipped_trees
from hrc.scenes.world import MujocoWorld


def box(body: str, blackboard: str = "", subtrees: str = "") -> str:
    """A tree of the box_assembly scene with ``body`` as its root."""
    return (
        "version: 1\nscene: box_assembly\n"
        + (f"blackboard:\n{textwrap.indent(blackboard, '  ')}" if blackboard else "")
        + (f"subtrees:\n{textwrap.indent(subtrees, '  ')}" if subtrees else "")
        + "root:\n"
        + textwrap.indent(body, "  ")
    )


def test_an_unknown_part_is_an_error_at_its_value_with_a_did_you_mean():
    text = box("person_place: {part: rnig, place: place_box}\n")
    assert errors_of(text) == [
        "t.yaml:4:24: error: no part 'rnig' in scene 'box_assembly'\n  hint: did you mean 'ring'?"
    ]


def test_unknown_places_and_frames_are_errors():
    text = box(
        "sequence:\n"
        "  - person_place: {part: base, place: place_bx}\n"
        "  - move_to: {target: handover_regoin}\n"
        "  - move_to: {target: home}\n"
        "  - place: {part: ring, place: start}\n"
    )
    assert errors_of(text) == [
        "t.yaml:5:41: error: no place 'place_bx' in scene 'box_assembly'\n"
        "  hint: did you mean 'place_box' or 'place_tray' or 'place_ring'?",
        "t.yaml:6:25: error: no frame 'handover_regoin' in scene 'box_assembly'\n"
        "  hint: did you mean 'handover_region'?",
    ]


def test_without_a_close_name_the_hint_lists_the_scenes_names():
    (error,) = errors_of(box("pick: {part: lid}\n"))
    assert error == (
        "t.yaml:4:16: error: no part 'lid' in scene 'box_assembly'\n"
        "  hint: the parts of 'box_assembly': base, heater, tray, ring"
    )


def test_list_items_and_mapping_keys_are_checked_where_a_port_names_parts():
    text = box("deviate: {parts: [heater, trya], plan: {rign: slip}}\n")
    assert errors_of(text) == [
        "t.yaml:4:29: error: no part 'trya' in scene 'box_assembly'\n  hint: did you mean 'tray'?",
        "t.yaml:4:43: error: no part 'rign' in scene 'box_assembly'\n  hint: did you mean 'ring'?",
    ]


def test_the_starting_value_of_a_key_that_feeds_a_part_port_is_checked():
    text = box('deviate: {parts: "{parts}"}\n', blackboard="parts: [heater, tary]\n")
    assert errors_of(text) == [
        "t.yaml:4:19: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?"
    ]


def test_literals_given_to_subtree_ports_are_checked_through_nested_subtrees():
    subtrees = (
        "fetch:\n"
        "  ports: {part: {}}\n"
        '  root: {pick: {part: "{part}"}}\n'
        "put:\n"
        "  ports: {thing: {}, where: {default: place_tary}}\n"
        "  root:\n"
        "    sequence:\n"
        '      - fetch: {part: "{thing}"}\n'
        '      - place: {part: "{thing}", place: "{where}"}\n'
    )
    text = box("put: {thing: heatr}\n", subtrees=subtrees)
    assert errors_of(text) == [
        "t.yaml:8:24: error: no place 'place_tary' in scene 'box_assembly'\n"
        "  hint: did you mean 'place_tray' or 'place_heater' or 'place_ring'?",
        "t.yaml:14:16: error: no part 'heatr' in scene 'box_assembly'\n  hint: did you mean 'heater'?",
    ]


def test_an_unknown_scene_lists_the_shipped_scenes():
    (error,) = errors_of("version: 1\nscene: box_asembly\nroot: {pick: {part: ring}}\n")
    assert error.startswith("t.yaml:2:8: error: unknown scene 'box_asembly' (shipped scenes: birdhouse, ")
    assert error.endswith("\n  hint: did you mean 'box_assembly'?")


def test_a_key_given_at_run_time_is_not_checked_statically():
    tree = load_tree_text(box('pick: {part: "{p}"}\n'), blackboard_keys=["p"])
    assert tree.scene == "box_assembly"


@pytest.mark.parametrize("plugin", [None, lambda scene, **options: None], ids=["none", "plain factory"])
def test_a_tree_without_a_scene_or_without_a_plugin_that_describes_scenes_is_not_checked(monkeypatch, plugin):
    load_tree_text("version: 1\nroot: {pick: {part: rnig}}\n")
    monkeypatch.setattr(scene_names, "world_plugin", lambda kind: plugin)
    load_tree_text(box("pick: {part: rnig}\n"))
    load_tree_text("version: 1\nscene: box_asembly\nroot: {pick: {part: rnig}}\n")


@pytest.mark.parametrize("name", shipped_trees())
def test_every_shipped_tree_passes_its_scene_check(name):
    load_tree(name)


def test_hrc_validate_exits_2_on_a_misspelt_place(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    path = tmp_path / "bad.yaml"
    root = "sequence:\n  - pick: {part: heater}\n  - place: {part: heater, place: place_heatr}\n"
    path.write_text(box(root))
    assert cli.main(["validate", "bad.yaml"]) == 2
    assert capsys.readouterr().err == (
        "bad.yaml:6:36: error: no place 'place_heatr' in scene 'box_assembly'\n"
        "  hint: did you mean 'place_heater' or 'place_tray' or 'place_ring'?\n1 error\n"
    )


def test_an_unknown_part_known_only_at_run_time_fails_the_node_not_with_a_key_error():
    tree = load_tree_text(box('person_place: {part: "{p}", place: place_box}\n'), blackboard_keys=["p"])
    result = run(tree, world=MujocoWorld("box_assembly", physics="kinematic"), blackboard={"p": "rnig"})
    episode = result.episodes[0]
    assert episode.error is None and episode.stop_reason == "finished"
    assert episode.outcomes["person_place"]["reasons"] == {"object_missing": 1}


def test_a_sections_scene_names_are_checked_the_knowledge_targets_and_places():
    text = (
        "version: 1\nscene: box_assembly\n"
        "knowledge:\n  relations: [[person, pick_place, base]]\n  places: {base: place_bx}\n"
        "root: {person_place: {part: base, place: place_box}}\n"
    )
    assert errors_of(text) == [
        "t.yaml:5:18: error: no place 'place_bx' in scene 'box_assembly'\n"
        "  hint: did you mean 'place_box' or 'place_tray' or 'place_ring'?"
    ]


def test_literals_that_set_append_and_for_each_write_to_a_key_a_part_port_reads_are_checked():
    text = box(
        "sequence:\n"
        "  - set: {key: p, value: heatr}\n"
        '  - pick: {part: "{p}"}\n'
        "  - for_each:\n"
        "      items: [tray, rnig]\n"
        "      as: q\n"
        '      child: {pick: {part: "{q}"}}\n'
        "  - append: {key: parts, value: bse}\n"
        '  - deviate: {parts: "{parts}"}\n'
        "  - set: {key: other, value: not_a_part}\n"
    )
    assert errors_of(text) == [
        "t.yaml:5:28: error: no part 'heatr' in scene 'box_assembly'\n  hint: did you mean 'heater'?",
        "t.yaml:8:23: error: no part 'rnig' in scene 'box_assembly'\n  hint: did you mean 'ring'?",
        "t.yaml:11:35: error: no part 'bse' in scene 'box_assembly'\n  hint: did you mean 'base'?",
    ]


# -- names that reach a scene-name port through the blackboard ------------------------------------
def test_a_name_copied_from_key_to_key_is_checked_where_it_is_first_written():
    text = box(
        "sequence:\n"
        "  - set: {key: chosen, value: heatr}\n"
        '  - set: {key: p, value: "{chosen}"}\n'
        '  - pick: {part: "{p}"}\n'
    )
    assert errors_of(text) == [
        "t.yaml:5:33: error: no part 'heatr' in scene 'box_assembly'\n  hint: did you mean 'heater'?"
    ]


def test_a_name_a_condition_compares_with_a_key_of_parts_is_checked():
    # check, wait_for and guard share their ports: value is compared with what key holds
    text = box(
        "sequence:\n"
        "  - set: {key: p, value: ring}\n"
        '  - check: {key: p, op: "==", value: rnig}\n'
        '  - check: {key: p, op: "in", value: [ring, tary]}\n'
        '  - pick: {part: "{p}"}\n'
    )
    assert errors_of(text) == [
        "t.yaml:6:40: error: no part 'rnig' in scene 'box_assembly'\n  hint: did you mean 'ring'?",
        "t.yaml:7:47: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?",
    ]


def test_a_list_that_for_each_goes_through_is_checked_item_by_item_where_set_and_append_write_it():
    text = box(
        "sequence:\n"
        "  - set: {key: todo, value: [ring, tary]}\n"
        "  - append: {key: todo, value: bse}\n"
        '  - for_each: {items: "{todo}", as: p, child: {pick: {part: "{p}"}}}\n'
    )
    assert errors_of(text) == [
        "t.yaml:5:38: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?",
        "t.yaml:6:34: error: no part 'bse' in scene 'box_assembly'\n  hint: did you mean 'base'?",
    ]


def test_the_starting_value_of_a_queue_a_loop_pops_into_a_part_key_is_checked():
    text = box('loop: {queue: "{todo}", value: p, child: {pick: {part: "{p}"}}}\n', "todo: [heater, rnig]\n")
    assert errors_of(text) == [
        "t.yaml:4:18: error: no part 'rnig' in scene 'box_assembly'\n  hint: did you mean 'ring'?"
    ]


def test_what_append_contains_and_remove_give_a_list_that_pop_takes_parts_from_is_checked():
    text = box(
        "sequence:\n"
        "  - append: {key: todo, value: tary}\n"
        "  - contains: {key: todo, value: rign}\n"
        "  - remove: {key: todo, value: heatr}\n"
        "  - pop: {key: todo, value: p}\n"
        '  - pick: {part: "{p}"}\n'
    )
    assert errors_of(text) == [
        "t.yaml:5:34: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?",
        "t.yaml:6:36: error: no part 'rign' in scene 'box_assembly'\n  hint: did you mean 'ring'?",
        "t.yaml:7:34: error: no part 'heatr' in scene 'box_assembly'\n  hint: did you mean 'heater'?",
    ]


def test_a_name_a_subtree_writes_to_an_out_port_is_checked_inside_the_subtree():
    subtrees = (
        "choose_part:\n  ports: {result: {direction: out}}\n  root: {set: {key: result, value: heatr}}\n"
    )
    root = 'sequence:\n  - choose_part: {result: wanted}\n  - pick: {part: "{wanted}"}\n'
    assert errors_of(box(root, subtrees=subtrees)) == [
        "t.yaml:6:38: error: no part 'heatr' in scene 'box_assembly'\n  hint: did you mean 'heater'?"
    ]


def test_a_name_the_parent_writes_to_a_key_it_gives_a_subtree_in_port_is_checked():
    subtrees = 'fetch:\n  ports: {part: {}}\n  root: {pick: {part: "{part}"}}\n'
    root = (
        "sequence:\n"
        "  - set: {key: p, value: [tary]}\n"
        '  - for_each: {items: "{p}", as: q, child: {fetch: {part: "{q}"}}}\n'
    )
    assert errors_of(box(root, subtrees=subtrees)) == [
        "t.yaml:9:29: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?"
    ]


def test_the_branch_names_of_a_choose_whose_decision_reaches_a_part_port_are_checked():
    text = (
        "version: 1\nscene: box_assembly\npolicies:\n  which: {kind: uniform}\nroot:\n  sequence:\n"
        "    - choose:\n"
        "        policy: which\n"
        "        decision: p\n"
        "        children:\n"
        "          - always_success: {name: heater}\n"
        "          - sequence: {name: tary, children: [always_success]}\n"
        '    - pick: {part: "{p}"}\n'
    )
    assert errors_of(text) == [
        # at the branch's name: itself
        "t.yaml:12:30: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?"
    ]
    load_tree_text(text.replace("tary", "tray"))
    load_tree_text(text.replace('"{p}"', "ring"))  # a decision no scene-name port reads: any names


def test_a_port_of_a_plugin_declares_its_flow_and_is_followed_like_the_builtins():
    class Shuffle(Node):
        """Write the items of a list to ``out`` in some order."""

        type_name = "shuffle"
        ports = (Input("items", list, names_as="out"), Port("out", Key, REQUIRED, "", "out"))

        def update(self) -> Status:
            return Status.SUCCESS

    registry = Registry.default().copy()
    registry.register(Shuffle, "test")
    text = box('sequence:\n  - shuffle: {items: [base, rnig], out: todo}\n  - deviate: {parts: "{todo}"}\n')
    with pytest.raises(TreeError) as info:
        load_tree_text(text, file="t.yaml", registry=registry)
    assert [str(d) for d in info.value.diagnostics] == [
        "t.yaml:5:31: error: no part 'rnig' in scene 'box_assembly'\n  hint: did you mean 'ring'?"
    ]


def test_keys_that_hold_names_of_two_kinds_keywords_and_references_are_no_errors():
    text = box(
        "sequence:\n"
        "  - set: {key: x, value: heater}\n"  # x holds a part, then a place
        '  - pick: {part: "{x}"}\n'
        "  - set: {key: x, value: place_box}\n"
        '  - place: {part: heater, place: "{x}"}\n'
        "  - set: {key: back, value: start}\n"  # place's keyword
        '  - set: {key: there, value: "{back}"}\n'
        '  - place: {part: heater, place: "{there}"}\n'
        "  - set: {key: t, value: [home, handover_region]}\n"  # move_to's keyword, a frame
        '  - for_each: {items: "{t}", as: target, child: {move_to: {target: "{target}"}}}\n'
        '  - set: {key: todo, value: ["{given}", ring]}\n'  # a reference is not a name
        '  - loop: {queue: "{todo}", value: p, child: {pick: {part: "{p}"}}}\n'
        "  - length: {key: todo, count: n}\n"
        "  - set: {key: n, value: 3}\n"
    )
    tree = load_tree_text(text, blackboard_keys=["given"])
    assert tree.scene == "box_assembly"
    (error,) = errors_of(text.replace("value: place_box", "value: plce_box"), base_dir=".")
    assert error.startswith("t.yaml:7:28: error: no part or place 'plce_box' in scene 'box_assembly'")


def test_a_list_literal_that_reaches_pick_is_checked_in_a_btcpp_xml_tree_too(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "t.xml").write_text(
        '<root BTCPP_format="4" main_tree_to_execute="t">\n'
        '  <BehaviorTree ID="t">\n'
        "    <Sequence>\n"
        '      <set key="{todo}" value="json:[&quot;ring&quot;,&quot;tary&quot;]" />\n'
        '      <append key="{todo}" value="bse" />\n'
        '      <pop key="{todo}" value="{p}" />\n'
        '      <pick part="{p}" />\n'
        "    </Sequence>\n"
        "  </BehaviorTree>\n"
        '  <hrc version="1">{scene: box_assembly}</hrc>\n'
        "</root>\n"
    )
    with pytest.raises(TreeError) as info:
        load_tree("t.xml")
    assert [str(d) for d in info.value.diagnostics] == [
        "t.xml:4:32: error: no part 'tary' in scene 'box_assembly'\n  hint: did you mean 'tray'?",
        "t.xml:5:35: error: no part 'bse' in scene 'box_assembly'\n  hint: did you mean 'base'?",
    ]


def test_a_long_or_escaped_name_is_shown_escaped_and_cut_in_the_scene_error():
    from conftest import errors_of

    name = "\\e[2J" + "x" * 80  # YAML's escape for ESC, as a terminal-clearing name would be written
    errors = errors_of(f'version: 1\nname: t\nscene: workcell_demo\nroot:\n  pick: {{part: "{name}"}}\n')
    (error,) = [e for e in errors if "no part" in e]
    assert "\\x1b[2J" in error and "\x1b" not in error and "xxx…'" in error and "x" * 80 not in error
