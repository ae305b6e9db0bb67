"""``model: scripted``: the participant whose profile says what they do, field by field."""

from __future__ import annotations

import textwrap

import pytest

from hrc.errors import FailureReason, TreeError
from hrc.orchestrator import load_tree, load_tree_text, run
from hrc.orchestrator.export import to_btcpp
from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
from hrc.orchestrator.hri.scripted_participant import ScriptedParticipant
from hrc.orchestrator.runner import Runner
from hrc.scenes.world import MujocoWorld


def scripted(tmp_path, text: str) -> ScriptedParticipant:
    path = tmp_path / "person.yaml"
    path.write_text("model: scripted\n" + textwrap.dedent(text))
    person = open_participant(str(path))
    assert isinstance(person, ScriptedParticipant)
    return person


def test_every_field_has_its_stated_default(tmp_path):
    person = scripted(tmp_path, "")
    person.reset(0)
    assert person.name == "person"  # the file's stem
    assert person.request(["b", "a"]) == "b" and person.request([]) is None  # as offered
    assert person.accept("a", "a") and not person.accept("b", "a") and person.accept("b", None)
    assert person.react({"peak_tool_speed": 3.0}) == "neutral"
    assert person.choose({"step": "heater"}, ["skip", "retry"]) == "skip"  # the first card
    assert person.judge({}, "skip") is True
    assert person.intend({}) == "give_block"
    assert person.express("give_block") == {"utterance": "give block", "body": 0, "hand": 0}
    assert person.feedback("stop", "give_block") is None
    assert person.response_time_s("choose") == 0.0 and person.body() == {}


def test_they_ask_for_the_listed_parts_in_order_and_then_for_nothing(tmp_path):
    person = scripted(tmp_path, "asks_for: [roof, base]\n")
    assert person.request(["base", "roof", "perch"]) == "roof"
    assert person.request(["base", "perch"]) == "base"
    assert person.request(["perch"]) is None  # not on their list: they want nothing more


@pytest.mark.parametrize(
    ("accepts", "taken"),
    [
        ("requested", {"a"}),
        ("any", {"a", "b", "c"}),
        ("[c]", {"a", "c"}),
    ],
)
def test_what_they_accept(tmp_path, accepts, taken):
    person = scripted(tmp_path, f"accepts: {accepts}\n")
    assert {p for p in "abc" if person.accept(p, "a")} == taken


def test_the_first_rule_that_holds_gives_the_emotion(tmp_path):
    person = scripted(
        tmp_path,
        """\
        emotion:
          rules:
            - {when: {peak_tool_speed: {above: 0.5}}, feel: fear}
            - {when: {waited_s: {above: 5, below: 20}}, feel: anger}
            - {when: {right_part: false}, feel: surprise}
          otherwise: happiness
        """,
    )
    assert person.react({"peak_tool_speed": 0.7, "right_part": False}) == "fear"  # the first of two
    assert person.react({"peak_tool_speed": 0.5, "waited_s": 6.0}) == "anger"  # 0.5 is not above 0.5
    assert person.react({"waited_s": 25.0}) == "happiness"  # not below 20
    assert person.react({"right_part": False, "release_distance_m": None}) == "surprise"
    assert person.react({"peak_tool_speed": None}) == "happiness"  # not measured: no rule holds


def test_cards_likes_intentions_sentences_and_feedback(tmp_path):
    person = scripted(
        tmp_path,
        """\
        picks: {heater: ask_for_help, unreachable: wait, default: skip}
        likes: [ask_for_help]
        means: [give_block, stop]
        says: {give_block: "a block, please"}
        feedback: {right: "good job", wrong: "no, not that"}
        answers_in_s: 1.5
        body: {reach_speed: 0.3}
        """,
    )
    options = ["skip", "wait", "ask_for_help"]
    assert person.choose({"step": "heater", "deviation": "unreachable"}, options) == "ask_for_help"
    assert person.choose({"step": "roof", "deviation": "unreachable"}, options) == "wait"
    assert person.choose({"step": "roof"}, options) == "skip"
    assert person.choose({"step": "heater"}, ["retry", "wait"]) == "retry"  # their card is not offered
    assert person.judge({}, "ask_for_help") and not person.judge({}, "skip")
    person.reset(0)
    assert [person.intend({}) for _ in range(3)] == ["give_block", "stop", "give_block"]
    person.reset(1)
    assert person.intend({}) == "give_block"  # each episode from the first
    assert person.express("give_block")["utterance"] == "a block, please"
    assert person.express("stop")["utterance"] == "stop"
    assert person.feedback("stop", "stop") == "good job"
    assert person.feedback("stop", "put_aside") == "no, not that"
    assert person.response_time_s("judge") == 1.5 and person.body() == {"reach_speed": 0.3}


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("asks_fro: [a]\n", 2, "unknown field 'asks_fro'"),
        ("accepts: 3\n", 2, "'accepts' must be 'requested' or 'any' or a list of names, got 3"),
        ("emotion: happy\n", 2, "unknown 'emotion' emotion 'happy'"),
        ("emotion:\n  rules:\n    - {when: {peak: {above: 1}}, feel: fear}\n", 4, "unknown measurement"),
        ("emotion:\n  rules:\n    - {when: {waited_s: {above: soon}}, feel: anger}\n", 4, "needs a number"),
        ("emotion:\n  rules:\n    - {when: {waited_s: {after: 1}}, feel: anger}\n", 4, "unknown comparison"),
        ("emotion:\n  rules:\n    - {if: {waited_s: 1}, feel: anger}\n", 4, "a rule is {when:"),
        ("means: [give_blocks]\n", 2, "unknown intention 'give_blocks'"),
        ("says: {stopp: halt}\n", 2, "unknown says 'stopp'"),
        ("answers_in_s: -1\n", 2, "'answers_in_s' must be a number >= 0"),
        ("body: {reach: 1}\n", 2, "unknown key of 'body' 'reach'"),
    ],
)
def test_a_bad_field_names_its_line_and_what_was_expected(tmp_path, text, line, message):
    with pytest.raises(TreeError) as err:
        scripted(tmp_path, text)
    diagnostic = err.value.diagnostics[0]
    assert diagnostic.location.line == line and message in diagnostic.message, str(err.value)
    assert diagnostic.location.file.endswith("person.yaml")


def test_a_misspelt_field_suggests_the_right_one(tmp_path):
    with pytest.raises(TreeError) as err:
        scripted(tmp_path, "asks_fro: [a]\n")
    assert "did you mean 'asks_for'?" in (err.value.diagnostics[0].hint or "")


HANDOVER = """\
version: 1
name: handover_to_a_scripted_person
scene: workcell_demo
participant: person.yaml
root:
  sequence:
    - request_part: {parts: [block_red, block_blue], part: wanted}
    - pick: {part: block_blue}
    - handover: {part: block_blue, requested: "{wanted}", max_wait_s: 5}
"""


@pytest.mark.parametrize(("accepts", "ok"), [("requested", False), ("[block_blue]", True), ("any", True)])
def test_the_worlds_person_takes_what_the_profile_accepts(tmp_path, accepts, ok):
    # they ask for the red block; the robot hands over the blue one
    (tmp_path / "person.yaml").write_text(f"model: scripted\nasks_for: [block_red]\naccepts: {accepts}\n")
    (tmp_path / "tree.yaml").write_text(HANDOVER)
    world = MujocoWorld("workcell_demo", physics="kinematic")
    episode = run(load_tree(tmp_path / "tree.yaml"), world=world).episodes[0]
    assert episode.blackboard["wanted"] == "block_red"
    if ok:
        assert episode.ok and world.in_person_hand("block_blue")
    else:
        assert episode.failure_reason == FailureReason.REJECTED
        assert world.in_gripper("block_blue") and not world.in_person_hand("block_blue")


def test_another_participant_after_a_scripted_one_refuses_as_the_world_does_by_default(tmp_path):
    (tmp_path / "person.yaml").write_text("model: scripted\nasks_for: [block_red]\naccepts: any\n")
    (tmp_path / "tree.yaml").write_text(HANDOVER)
    world = MujocoWorld("workcell_demo", physics="kinematic")
    Runner(load_tree(tmp_path / "tree.yaml"), world=world)
    assert world.person.accepts is not None
    tree = load_tree_text(HANDOVER.replace("participant: person.yaml\n", ""))
    Runner(tree, world=world, provide={PARTICIPANT: open_participant("cautious")})
    assert world.person.accepts is None and world.person.refuses("block_blue") is False  # expects none yet
    world.person.expect("block_red", 0.0)
    assert world.person.refuses("block_blue")


def test_a_profile_file_is_found_beside_the_tree_not_in_the_working_folder(tmp_path, monkeypatch):
    (tmp_path / "people").mkdir()
    (tmp_path / "people" / "asker.yaml").write_text("model: scripted\nasks_for: [block_green]\n")
    tree_file = tmp_path / "tree.yaml"
    tree_file.write_text(
        "version: 1\nname: t\nparticipant: people/asker.yaml\n"
        "root:\n  request_part: {parts: [block_red, block_green], part: wanted}\n"
    )
    monkeypatch.chdir(tmp_path / "people")  # anywhere but beside the tree
    result = run(load_tree(tree_file))
    assert result.ok and result.episodes[0].blackboard["wanted"] == "block_green"


def test_a_missing_profile_file_is_a_validation_error_with_the_path_tried(tmp_path):
    tree_file = tmp_path / "tree.yaml"
    tree_file.write_text("version: 1\nname: t\nparticipant: people/nobody.yaml\nroot: always_success\n")
    with pytest.raises(TreeError) as err:
        load_tree(tree_file)
    diagnostic = err.value.diagnostics[0]
    assert diagnostic.location.file == str(tree_file) and diagnostic.location.line == 3
    assert f"tried {tmp_path / 'people' / 'nobody.yaml'}" in diagnostic.message


def test_an_unknown_profile_name_is_a_validation_error(tmp_path):
    with pytest.raises(TreeError, match="unknown participant 'cautios'"):
        load_tree_text("version: 1\nname: t\nparticipant: cautios\nroot: always_success\n")


def test_the_shipped_loop_tree_hands_every_part_to_the_picky_person_refusals_included():
    # trees/hand_over_until_done.yaml with its participant, the shipped scripted profile 'picky'
    world = MujocoWorld("birdhouse", physics="kinematic")
    result = run(load_tree("hand_over_until_done"), world=world)
    episode = result.episodes[0]
    assert result.ok, episode.failure_message
    assert episode.outcomes["handover"]["SUCCESS"] == 3
    assert episode.outcomes["handover"]["reasons"] == {"rejected": 2}
    assert episode.blackboard["refused"] == ["base", "front_panel"] and episode.blackboard["parts_left"] == []
    assert result.world["participant"] == "picky"


def test_a_btcpp_xml_tree_finds_its_participant_file_beside_it_too(tmp_path, monkeypatch):
    (tmp_path / "people").mkdir()
    (tmp_path / "people" / "asker.yaml").write_text("model: scripted\nasks_for: [block_green]\n")
    yaml_tree = tmp_path / "tree.yaml"
    yaml_tree.write_text(
        "version: 1\nname: t\nparticipant: people/asker.yaml\n"
        "root:\n  request_part: {parts: [block_red, block_green], part: wanted}\n"
    )
    xml_tree = tmp_path / "tree.xml"
    xml_tree.write_text(to_btcpp(load_tree(yaml_tree)))
    monkeypatch.chdir(tmp_path / "people")
    result = run(load_tree(xml_tree))
    assert result.ok and result.episodes[0].blackboard["wanted"] == "block_green"
    (tmp_path / "people" / "asker.yaml").unlink()
    with pytest.raises(TreeError) as err:
        load_tree(xml_tree)
    assert err.value.diagnostics[0].location.file == str(xml_tree)
    assert f"tried {tmp_path / 'people' / 'asker.yaml'}" in err.value.diagnostics[0].message
