"""The TLPC teacher (papers/001): orderings by weight, a head start, changing their mind, a new
habit after a switch, and accepting only the part they want next; profiles checked with lines."""

from __future__ import annotations

from pathlib import Path

import pytest

from hrc.errors import TreeError
from hrc.orchestrator.hri.participant import open_participant
from hrc.orchestrator.hri.tlpc_teacher import TlpcTeacher, read_profile
from hrc.source import load_yaml_text

PROFILE = """\
model: tlpc
name: tlpc_test
orderings: {ROBOT: 3, ROMOT: 1}
head_start: {0: 0.5, 2: 0.5}
change_mind: 0.0
switch: {after: 2, orderings: {BOAT: 1}}
"""


def teacher(text: str = PROFILE) -> TlpcTeacher:
    return TlpcTeacher(read_profile(load_yaml_text(text, "tlpc_test.yaml"), "tlpc_test.yaml"))


def test_they_build_their_orderings_by_weight_then_switch():
    person = teacher()
    person.reset(1)
    words, heads = [], set()
    for _ in range(2):
        word, head = person.begin()
        words.append(word)
        heads.add(head)
    assert set(words) <= {"ROBOT", "ROMOT"} and heads <= {0, 2}
    assert person.begin()[0] == "BOAT"  # collaboration 3 > switch.after 2: the new habit
    assert [person.wants_next(list("BOAT"[:k])) for k in range(5)] == ["B", "O", "A", "T", None]
    assert person.accept("A", "A") and not person.accept("M", "A") and not person.accept("A", None)


def test_over_many_collaborations_the_weights_show():
    person = teacher(PROFILE.replace("switch: {after: 2, orderings: {BOAT: 1}}\n", ""))
    person.reset(2)
    words = [person.begin()[0] for _ in range(400)]
    assert abs(words.count("ROBOT") / 400 - 0.75) < 0.06


def test_changing_their_mind_keeps_what_is_built():
    person = teacher(PROFILE.replace("change_mind: 0.0", "change_mind: 1.0"))
    person.reset(3)
    person.word = "ROBOT"
    assert person.wants_next(["R", "O"]) == "M"  # ROMOT begins with RO: they go over to it
    assert person.wants_next(["R", "O", "M"]) == "O"  # ROBOT does not begin with ROM: they stay


def test_a_bad_profile_names_the_file_the_line_and_the_value():
    bad = (
        "model: tlpc\norderings: {ROBOT: 1, robot: 1, ROMQT: -1, ROOOT: 1}\n"
        "head_start: {0: 0.4}\nchange_mind: 2\n"
    )
    with pytest.raises(TreeError) as error:
        read_profile(load_yaml_text(bad, "bad.yaml"), "bad.yaml")
    text = str(error.value)
    assert "bad.yaml:2:30: error: orderings: 'robot' is not a word of capital letters" in text
    assert "ROMQT: needs more parts with the letter(s) Q than there are (Q: 0)" in text
    assert "ROOOT: needs more parts with the letter(s) O than there are (O: 2)" in text
    assert "head_start's chances must add up to 1" in text and "change_mind must be a chance" in text


def test_the_shipped_teachers_load_by_name():
    from hrc.orchestrator.hri.participant import open_participant, profiles_by_model

    names = profiles_by_model()["tlpc"]
    assert names == [f"tlpc_{k:02d}" for k in range(1, 6)]
    for name in names:
        person = open_participant(name)
        assert isinstance(person, TlpcTeacher) and person.profile.demonstrate
        assert len(person.profile.demonstrate) == 3  # three demonstrated orderings (the paper's)


def test_they_demonstrate_their_orderings_in_turn_then_none():
    person = teacher(
        PROFILE.replace(
            "orderings: {ROBOT: 3, ROMOT: 1}", "orderings: {ROBOT: 3, ROMOT: 1}\ndemonstrate: [ROMOT, ROBOT]"
        )
    )
    assert [person.demonstration(), person.demonstration(), person.demonstration()] == [
        list("ROMOT"), list("ROBOT"), None,
    ]  # fmt: skip


def test_a_script_fixes_the_next_collaborations_and_a_partial_start_is_drawn():
    person = teacher()
    person.reset(4)
    person.script = [("ROMOT", 0), ("ROBOT", -1)]
    assert person.head_start() == []
    assert person.word == "ROMOT"
    head = person.head_start()
    assert person.word == "ROBOT" and 1 <= len(head) <= 4 and "ROBOT".startswith("".join(head))


def test_they_make_up_their_mind_once_per_sequence():
    person = teacher(PROFILE.replace("change_mind: 0.0", "change_mind: 0.5"))
    for seed in range(20):
        person.reset(seed)
        person.word = "ROBOT"
        person._minded = None
        first = person.wants_next(["R", "O"])
        # asked again at the same sequence (after a rejection), they want the same
        assert all(person.wants_next(["R", "O"]) == first for _ in range(5))


def test_they_keep_a_part_handed_to_them_until_they_decide():
    assert teacher().body()["hold_time_s"] >= 60.0


def test_without_a_script_entry_for_it_the_head_start_is_their_own():
    person = teacher()
    person.reset(4)
    person.script = [("ROMOT", None)] * 200
    heads = [len(person.head_start()) for _ in range(200)]
    assert person.word == "ROMOT" and set(heads) <= set(person.profile.head_start)
    assert 0 not in heads or person.profile.head_start.get(0, 0) > 0


def test_every_shipped_teacher_begins_with_a_part_of_their_own_as_instructed():
    """papers/001 line 112: participants take the first one or few parts; never an empty row."""
    for k in range(1, 6):
        person = open_participant(f"tlpc_{k:02d}")
        assert 0 not in person.profile.head_start and person.calibration() == []
        person.reset(1)
        assert all(len(person.head_start()) >= 1 for _ in range(50))


def test_a_teacher_with_an_empty_head_start_is_warned_about_at_its_line():
    old = Path(__file__).parents[1] / "docs" / "ablations" / "profiles" / "tlpc_before_26" / "tlpc_01.yaml"
    (warning,) = open_participant(str(old)).calibration()
    line = old.read_text().splitlines()[warning.location.line - 1]
    assert line.startswith("head_start:") and line[warning.location.col - 1 :].startswith("0.3")
    assert warning.severity == "warning" and "0.3 of their collaborations" in warning.message
