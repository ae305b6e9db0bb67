"""MRLC's perception of the person (papers/004, Sec. 3.3-3.4): Table 1's keywords, the gesture
classifiers' errors, spoken feedback scored by sentiment (Eq. 2), and the person's profile."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hrc.errors import TreeError
from hrc.orchestrator import load_tree_text
from hrc.orchestrator.hri.mrlc_participant import (
    MrlcParticipant,
    misread_phrases,
    read_profile,
    reads_as_meant,
)
from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
from hrc.orchestrator.hri.perception import keyword_class, sentiment
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import MemoryWorld
from hrc.policies.ddqn import feedback_reward
from hrc.source import load_yaml_text

PROFILE = Path(__file__).parent / "data" / "mrlc_user.yaml"
TABLE_1 = {
    "stop": 1,
    "take a block": 2,
    "put the block on": 3,
    "hand me the block": 4,
    "take the block": 5,
    "put the block aside": 6,
    "there is your block": 7,
}


@pytest.mark.parametrize("phrase, number", list(TABLE_1.items()))
def test_table_1_keywords_are_classified(phrase, number):
    assert keyword_class(phrase, TABLE_1) == number
    assert keyword_class(f"Okay, {phrase.upper()}, please!", TABLE_1) == number


def test_keyword_matching_is_by_whole_words_longest_first():
    assert keyword_class("put the block on the tower", TABLE_1) == 3
    assert keyword_class("put the block aside", TABLE_1) == 6  # not 'put the block on'
    assert keyword_class("stopwatch", TABLE_1) == 0  # 'stop' is not a word of it
    assert keyword_class("hello there", TABLE_1) == 0
    assert keyword_class(None, TABLE_1) == 0
    assert keyword_class("take the block, no, stop", TABLE_1) == 5  # longest keyword wins


def test_sentiment_and_eq2_on_positive_negative_and_silent_feedback():
    assert sentiment("good job") > 0.5 and feedback_reward(sentiment("good job")) == 10.0
    assert sentiment("no, that is wrong") < 0.5 and feedback_reward(sentiment("no, that is wrong")) == -10.0
    assert feedback_reward(None) == 10.0  # silence: tacit approval
    assert sentiment("the tower") == 0.5  # no sentiment words: neutral
    # VADER's lexicon is not about Jenga: 'block' is a negative word (-1.9) to it, so praise that
    # names the block can read as disapproval; the analyser errs as the paper's snownlp could
    assert sentiment("that is the block I wanted") < 0.5


def test_a_profile_reads_and_its_person_expresses_by_habit():
    person = open_participant(str(PROFILE))
    assert isinstance(person, MrlcParticipant) and person.name == "mrlc_user"
    person.reset(seed=1)
    # with the robot holding a block, only the intentions whose 'when' holds are meant (or stop)
    meant = {person.intend({"robot_holding": True, "person_holding": False}) for _ in range(200)}
    assert meant == {"stop", "put_aside", "put_on_tower"}
    shown = person.express("take_from_user")
    assert shown == {"utterance": "there is your block", "body": 4, "hand": 3}


def test_the_gesture_classifiers_err_as_the_profile_says():
    person = open_participant(str(PROFILE))
    person.reset(seed=2)
    reads = np.array([person.recognised("hand", 4) for _ in range(4000)])
    assert abs(np.mean(reads == 4) - 0.8) < 0.03  # accuracy 0.8
    wrong = reads[reads != 4]
    assert set(wrong.tolist()) == {1, 2, 3, 5}  # the errors spread over the other gestures
    assert all(person.recognised("body", 0) == 0 for _ in range(50))  # no gesture is never misread


def test_feedback_follows_what_they_meant():
    person = open_participant(str(PROFILE))
    person.reset(seed=3)
    right = [person.feedback("give_block", "give_block") for _ in range(1000)]
    wrong = [person.feedback("give_block", "stop") for _ in range(200)]
    assert abs(sum(s is None for s in right) / 1000 - 0.3) < 0.04  # silent_when_right
    assert all(s in ("no, that is wrong", "terrible, not that") for s in wrong)  # silent_when_wrong 0


def _broken(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new)


@pytest.mark.parametrize(
    "old, new, message",
    [
        (
            "recognition: {body: {accuracy: 0.9}",
            "recognition: {body: {accuracy: 1.9}",
            "'recognition.body.accuracy' must be a probability",
        ),
        ("hand: {accuracy: 0.8}}", "hand: {acc: 0.8}}", "'recognition.hand' has no setting 'acc'"),
        ("{2: 0.7, 0: 0.3}", "{2: 0.7, 0: 0.2}", "add up to 0.9"),
        ("body: {4: 1.0}", "body: {9: 1.0}", "not a class 0..4"),
        ("  put_aside: {weight: 0.3,", "  put_aside: {weight: -1,", "weight must be a number >= 0"),
        ('  negative: ["no, that is wrong", "terrible, not that"]', "  negative: []", "list of sentences"),
        ("  stop: {say:", "  halt: {say:", "habits.stop: how they express"),
    ],
)
def test_bad_profiles_are_located_errors(old, new, message):
    text = _broken(PROFILE.read_text(), old, new)
    with pytest.raises(TreeError) as info:
        read_profile(load_yaml_text(text, "bad.yaml"), "bad.yaml")
    assert message in str(info.value) and "bad.yaml:" in str(info.value)


TREE = """
version: 1
name: perceive_and_learn
blackboard:
  keywords: {"stop": 1, "take a block": 2, "put the block on": 3, "hand me the block": 4,
             "take the block": 5, "put the block aside": 6, "there is your block": 7}
  holding: false
  in_hand: false
policies:
  intent: {kind: ddqn, epsilon: 0.0}
root:
  sequence:
    - perceive: {situation: {robot_holding: holding, person_holding: in_hand}, keywords: "{keywords}",
                 speech: speech, body: body, hand: hand, utterance: said}
    - choose:
        policy: intent
        observe: {speech: speech, body: body, hand: hand}
        decision: done
        children:
          - always_success: {name: stop}
          - always_success: {name: give_block}
          - always_success: {name: pick_block}
          - always_success: {name: take_from_user}
          - always_success: {name: put_aside}
          - always_success: {name: put_on_tower}
    - spoken_feedback: {done: "{done}", reward: r, sentence: sentence}
    - reward: {value: "{r}"}
"""


def test_a_tree_perceives_chooses_and_learns_from_spoken_feedback():
    tree = load_tree_text(TREE)
    runner = Runner(tree, world=MemoryWorld(), provide={PARTICIPANT: open_participant(str(PROFILE))})
    result = runner.run(5, seed=4)
    for episode in result.episodes:
        assert episode.ok, episode.error
        (seen,) = episode.record["intentions"]
        (said,) = episode.record["feedback"]
        assert said["meant"] == seen["meant"]
        assert said["reward"] == (10.0 if said["sentence"] is None or said["sentiment"] > 0.5 else -10.0)
        assert said["right"] == (said["done"] == seen["meant"])
        assert seen["speech"] == keyword_class(seen["utterance"], TABLE_1)


def test_a_participant_of_another_model_is_refused_before_the_run():
    from hrc.errors import ParticipantError

    tree = load_tree_text(TREE)
    with pytest.raises(ParticipantError, match="cannot intend or express or recognised"):
        Runner(tree, world=MemoryWorld(), provide={PARTICIPANT: open_participant("cautious")}).run(1, seed=0)


SHIPPED = [f"mrlc_{i:02d}" for i in range(1, 11)]


def _usual(person, intention: str, modality: str):
    habit = person.profile.habits[intention]
    table = {"say": habit.say, "body": habit.body, "hand": habit.hand}[modality]
    usual = max(table, key=lambda k: table[k])
    return keyword_class(usual, TABLE_1) if modality == "say" else usual


def test_the_ten_shipped_users_differ_as_the_papers_fig_8_describes():
    """Fig. 8: most users express intention #1 (stop) alike (8-9 of 10 in a modality), while #3
    (pick a block) and #6 (put it on the tower) vary widely. Counted as the paper counts: the most
    users sharing one expression in one modality (speech by its keyword class)."""
    people = [open_participant(name) for name in SHIPPED]
    assert all(isinstance(p, MrlcParticipant) for p in people)

    def shared(intention: str, modality: str) -> int:
        values = [_usual(p, intention, modality) for p in people]
        return max(values.count(v) for v in values)

    for modality in ("say", "body", "hand"):
        assert shared("stop", modality) >= 8, modality
        assert shared("pick_block", modality) <= 5, modality
        assert shared("put_on_tower", modality) <= 6, modality


def test_a_gesture_recogniser_takes_confusion_rows_as_the_erao_recogniser_does(tmp_path):
    text = PROFILE.read_text().replace(
        "hand: {accuracy: 0.8}}", "hand: {accuracy: 0.8, confusion: {4: {4: 0.5, 1: 0.5}}}}"
    )
    person = MrlcParticipant(read_profile(load_yaml_text(text, "p.yaml"), "p.yaml"))
    person.reset(seed=5)
    reads = [person.recognised("hand", 4) for _ in range(2000)]
    assert set(reads) == {1, 4} and abs(reads.count(4) / 2000 - 0.5) < 0.04
    assert person.profile.confusion["hand"][2].tolist() == pytest.approx([0.0, 0.05, 0.8, 0.05, 0.05, 0.05])


def test_a_boolean_when_asks_whether_the_situation_value_is_there():
    """tower_state writes the block the robot holds (or null): ``robot_holding: true`` fits a name."""
    person = open_participant(str(PROFILE))
    person.reset(seed=6)
    meant = {person.intend({"robot_holding": "jenga_3", "person_holding": None}) for _ in range(200)}
    assert meant == {"stop", "put_aside", "put_on_tower"}


@pytest.mark.parametrize("name", [f"mrlc_{k:02d}" for k in range(1, 11)])
def test_each_shipped_user_is_read_as_they_mean_when_they_speak(name):
    """Issue 26: P(+10 | right intention, spoken) >= 0.9 and P(-10 | wrong, spoken) >= 0.9, each
    sentence of the bank drawn equally often, by the shipped VADER under Eq. 2 (0.5: positive)."""
    person = open_participant(name)
    reads = reads_as_meant(person.profile)
    assert reads["right"] >= 0.9 and reads["wrong"] >= 0.9, reads
    # The same from the participant's own draws, the sentences it actually says:
    person.reset(seed=3)
    said = [person.feedback("stop", "stop") for _ in range(400)] + [person.feedback("stop", "pick_block")]
    spoken = [s for s in said[:400] if s is not None]
    assert np.mean([feedback_reward(sentiment(s)) > 0 for s in spoken]) >= 0.9
    assert person.calibration() == []


def test_the_profiles_before_issue_26_are_named_at_each_misread_sentence():
    """The old phrase banks, kept as the ablation's input, depart from the calibration: each misread
    sentence is a warning at its own line and column."""
    old = Path(__file__).parents[1] / "docs" / "ablations" / "profiles" / "mrlc_before_26"
    warnings = {f.stem: open_participant(str(f)).calibration() for f in sorted(old.glob("mrlc_*.yaml"))}
    assert len(warnings) == 10
    assert sum(len(w) for w in warnings.values()) == 12  # the 11 negatives at 0.5 and "no no" (0.61)
    first = warnings["mrlc_01"]
    text = (old / "mrlc_01.yaml").read_text().splitlines()
    assert [d.severity for d in first] == ["warning", "warning"]
    for d in first:
        line = text[d.location.line - 1]
        assert line.strip().startswith("negative:") and line[d.location.col - 1 :].startswith('"no')
    assert "'not that'" in first[0].message and "approval (+10)" in first[0].message
    assert reads_as_meant(open_participant(str(old / "mrlc_01.yaml")).profile) == {
        "right": 1.0,
        "wrong": pytest.approx(1 / 3),
    }
    # Read the old way (0.5 is not approval) the praise is misread instead:
    assert len(misread_phrases(open_participant(str(old / "mrlc_07.yaml")).profile, "negative")) == 2
