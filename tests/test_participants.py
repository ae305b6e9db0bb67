"""Simulated participants react to what the robot measurably did; a person can take their place."""

from __future__ import annotations

import io
import textwrap

import pytest

from hrc.orchestrator import TreeError, load_tree_text, run
from hrc.orchestrator.hri.erao_participant import EraoParticipant
from hrc.orchestrator.hri.participant import (
    EMOTIONS,
    InteractiveParticipant,
    ParticipantError,
    open_participant,
)

PROFILE = """\
model: erao
name: tester
preferences:
  comfort_speed: 0.25
  speed_tolerance: 0.15
  preferred_reach: 0.03
  reach_tolerance: 0.05
  patience_s: 8.0
  wait_tolerance_s: 4.0
  wrong_part: 1.5
  noise: 0.0
  happy_below: 0.4
  negative_above: 1.0
emotions: {speed: fear, reach: disgust, wait: sadness, part: surprise}
order: [roof_left, base]
carry_over: 0.0
recogniser: {accuracy: 1.0}
"""


@pytest.fixture
def tester(tmp_path) -> EraoParticipant:
    path = tmp_path / "tester.yaml"
    path.write_text(PROFILE)
    person = open_participant(str(path))
    assert isinstance(person, EraoParticipant)
    person.reset(0)
    return person


def test_discomfort_terms_by_hand(tester):
    # P1: (0.55 - 0.25) / 0.15 = 2.0; P2: |0.08 - 0.03| / 0.05 = 1.0; P3: (10 - 8) / 4 = 0.5; P4: 1.5
    terms = tester.discomfort(
        {"peak_tool_speed": 0.55, "reach_m": 0.08, "waited_s": 10.0, "right_part": False}
    )
    assert terms == pytest.approx({"speed": 2.0, "reach": 1.0, "wait": 0.5, "part": 1.5})


def test_emotions_follow_the_thresholds_and_the_strongest_discomfort(tester):
    calm = {"peak_tool_speed": 0.2, "reach_m": 0.03, "waited_s": 3.0, "right_part": True}
    assert tester.react(calm) == "happiness"  # P6: total 0 < 0.4
    # reach 0.06 m: |0.06 - 0.03| / 0.05 = 0.6, between the thresholds 0.4 and 1.0: neutral
    assert tester.react({**calm, "reach_m": 0.06}) == "neutral"
    assert tester.react({**calm, "peak_tool_speed": 0.55}) == "fear"  # speed 2.0 dominates (P7)
    assert tester.react({**calm, "right_part": False}) == "surprise"  # part 1.5
    assert tester.react({**calm, "waited_s": 14.0}) == "sadness"  # wait (14 - 8) / 4 = 1.5


def profile(tmp_path, text: str) -> EraoParticipant:
    path = tmp_path / "p.yaml"
    path.write_text(text)
    person = open_participant(str(path))
    assert isinstance(person, EraoParticipant)
    person.reset(0)
    return person


def test_discomfort_carries_over_to_the_next_handover_and_fades(tmp_path):
    person = profile(tmp_path, PROFILE.replace("carry_over: 0.0", "carry_over: 0.5"))
    calm = {"peak_tool_speed": 0.2, "reach_m": 0.03, "waited_s": 3.0, "right_part": True}
    # P1: (0.55 - 0.25) / 0.15 = 2.0 >= theta_n 1.0: fear
    assert person.react({**calm, "peak_tool_speed": 0.55}) == "fear"
    # P8: a calm handover, but 0.5 * 2.0 = 1.0 of the fear is left: still fear (1.0 >= 1.0)
    assert person.react(calm) == "fear" and person.carried["speed"] == pytest.approx(1.0)
    # then 0.5 * 1.0 = 0.5: between theta_h 0.4 and theta_n 1.0, neutral; then 0.25 < 0.4: happiness
    assert person.react(calm) == "neutral" and person.carried["speed"] == pytest.approx(0.5)
    assert person.react(calm) == "happiness"
    # a fresh discomfort (reach 0.08: |0.08 - 0.03| / 0.05 = 1.0) is felt beside what is left of
    # the fear, 0.5 * 0.25 = 0.125: total 1.125 >= 1.0, the largest term is reach: disgust
    assert person.react({**calm, "reach_m": 0.08}) == "disgust" and person.carried["reach"] == 1.0
    assert person.carried["speed"] == pytest.approx(0.125)


def test_a_constant_mild_discomfort_does_not_build_up(tmp_path):
    person = profile(tmp_path, PROFILE.replace("carry_over: 0.0", "carry_over: 0.9"))
    mild = {"peak_tool_speed": 0.2, "reach_m": 0.06, "waited_s": 3.0, "right_part": True}
    # |0.06 - 0.03| / 0.05 = 0.6 every time; max(0.6, 0.9 * 0.6) = 0.6: neutral, never more
    assert [person.react(mild) for _ in range(20)] == ["neutral"] * 20


def test_the_robot_sees_the_emotion_through_the_recognisers_confusion_matrix(tmp_path):
    text = PROFILE.replace(
        "recogniser: {accuracy: 1.0}",
        "recogniser:\n  accuracy: 1.0\n  confusion:\n    fear: {surprise: 0.75, fear: 0.25}\n",
    )
    person = profile(tmp_path, text)
    fast = {"peak_tool_speed": 0.9, "reach_m": 0.03, "waited_s": 3.0, "right_part": True}
    seen = [person.react(fast) for _ in range(4000)]
    assert person.felt() == "fear"  # what they truly felt, every time
    assert set(seen) == {"fear", "surprise"}
    assert seen.count("surprise") / len(seen) == pytest.approx(0.75, abs=0.03)
    # the rows not given keep the accuracy: 1.0 for happiness
    assert person.profile.confusion[EMOTIONS.index("happiness")][EMOTIONS.index("happiness")] == 1.0


def test_the_default_recogniser_has_the_sourced_accuracy_spread_evenly(tmp_path):
    from hrc.orchestrator.hri.erao_participant import DEFAULT_ACCURACY

    person = profile(tmp_path, PROFILE.replace("recogniser: {accuracy: 1.0}\n", ""))
    row = person.profile.confusion[EMOTIONS.index("fear")]
    assert DEFAULT_ACCURACY == 0.751
    assert row[EMOTIONS.index("fear")] == 0.751
    assert row[EMOTIONS.index("anger")] == pytest.approx((1 - 0.751) / 6)  # 0.0415
    assert sum(row) == pytest.approx(1.0)


def test_the_shipped_profiles_state_carry_over_and_the_default_recogniser():
    for name in ("cautious", "impatient", "indifferent"):
        person = open_participant(name)
        assert isinstance(person, EraoParticipant)
        assert person.profile.carry_over == 0.5
        assert person.profile.confusion[0][0] == 0.751


def test_assume_puts_the_person_in_an_emotion_as_a_handover_would_have(tester):
    tester.assume("fear")  # fear is how they feel D_speed: D_speed = theta_n = 1.0
    assert tester.carried == {"speed": 1.0, "reach": 0.0, "wait": 0.0, "part": 0.0}
    assert tester.felt() == "fear"
    tester.assume("anger")  # none of their discomforts is felt as anger: nothing carried
    assert set(tester.carried.values()) == {0.0}


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("carry_over: 0.0", "carry_over: 1.5", "'carry_over' must be a number from 0 to below 1"),
        ("carry_over: 0.0", "carry_over: lots", "'carry_over' must be a number from 0 to below 1"),
        (
            "recogniser: {accuracy: 1.0}",
            "recogniser: {accuracy: 1.2}",
            "'recogniser.accuracy' must be a probability",
        ),
        (
            "recogniser: {accuracy: 1.0}",
            "recogniser: {acuracy: 0.7}",
            "'recogniser' has no setting 'acuracy'",
        ),
        (
            "recogniser: {accuracy: 1.0}",
            "recogniser: {confusion: {fear: {fear: 0.5, surprise: 0.2}}}",
            "'recogniser.confusion.fear' must sum to 1",
        ),
        (
            "recogniser: {accuracy: 1.0}",
            "recogniser: {confusion: {fear: {glee: 1.0}}}",
            "'recogniser.confusion.fear.glee' must be a probability",
        ),
    ],
)
def test_a_bad_carry_over_or_recogniser_names_the_line(tmp_path, old, new, message):
    path = tmp_path / "bad.yaml"
    text = PROFILE.replace(old, new)
    path.write_text(text)
    with pytest.raises(TreeError) as info:
        open_participant(str(path))
    line = next(i for i, t in enumerate(text.splitlines(), 1) if new.split(":")[0] in t)
    assert f"{path}:{line}:" in str(info.value) and message in str(info.value)


def test_noise_comes_from_the_seed(tmp_path):
    path = tmp_path / "noisy.yaml"
    path.write_text(PROFILE.replace("noise: 0.0", "noise: 0.6"))
    experience = {"peak_tool_speed": 0.3, "reach_m": 0.05, "waited_s": 8.0, "right_part": True}

    def feelings(seed: int) -> list[str]:
        person = open_participant(str(path))
        person.reset(seed)
        return [person.react(experience) for _ in range(30)]

    assert feelings(1) == feelings(1) and feelings(1) != feelings(2)
    assert set(feelings(1)) <= set(EMOTIONS)


def test_requests_follow_the_profiles_order(tester):
    assert tester.request(["base", "perch", "roof_left"]) == "roof_left"
    assert tester.request(["perch", "base"]) == "base"
    assert tester.request(["perch"]) == "perch" and tester.request([]) is None


def test_the_shipped_profiles_differ():
    fast = {"peak_tool_speed": 0.7, "reach_m": 0.04, "waited_s": 2.0, "right_part": True}
    slow = {"peak_tool_speed": 0.15, "reach_m": 0.04, "waited_s": 9.0, "right_part": True}
    felt = {}
    for name in ("cautious", "impatient", "indifferent"):
        person = open_participant(name)
        person.reset(0)
        felt[name] = (person.react(fast), person.react(slow))
    assert felt["cautious"][0] == "fear"  # 0.7 m/s near them is far too fast
    assert felt["impatient"][1] == "anger"  # 9 s of waiting
    assert felt["indifferent"] == ("happiness", "happiness") or "neutral" in felt["indifferent"]


def test_a_bad_profile_names_the_line(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(
        PROFILE.replace("comfort_speed: 0.25", "comfort_speed: fast").replace("speed: fear", "speed: glee")
    )
    with pytest.raises(TreeError) as info:
        open_participant(str(path))
    text = str(info.value)
    assert f"{path}:4:18: error: 'comfort_speed' must be a number >= 0, got 'fast'" in text
    assert "emotions.speed must be one of anger, disgust" in text
    with pytest.raises(ParticipantError, match="participant 'nobody' not found"):
        open_participant("nobody")


def test_interactive_participant_reads_the_terminal():
    out = io.StringIO()
    person = InteractiveParticipant(stdin=io.StringIO("9\nroof\n2\nhappiness\n"), stdout=out)
    assert person.request(["base", "roof"]) == "roof"  # 9 is refused, then the name is taken
    assert person.request(["base", "roof"]) == "roof"
    assert person.react({"peak_tool_speed": 0.4}) == "happiness"
    assert "please type a number from 1 to 2" in out.getvalue() and "How do you feel?" in out.getvalue()


def test_a_tree_asks_the_participant_and_rewards_their_emotion(tmp_path):
    tree = load_tree_text(
        textwrap.dedent(
            """\
            version: 1
            participant: cautious
            blackboard: {parts: [base, perch], fast: {peak_tool_speed: 0.9, waited_s: 1.0, right_part: true}}
            policies:
              speed: {kind: fixed, option: slow}
            root:
              sequence:
                - request_part: {parts: "{parts}", part: wanted}
                - choose:
                    policy: speed
                    children:
                      - set: {name: slow, key: how, value: slow}
                      - set: {name: quick, key: how, value: quick}
                - react: {experience: "{fast}", emotion: felt}
                - reward:
                    signal: "{felt}"
                    table: {anger: -1, disgust: -1, fear: -1, sadness: -1, surprise: 0,
                            neutral: 0.5, happiness: 1}
            """
        )
    )
    result = run(tree)
    episode = result.episodes[0]
    assert result.ok and episode.blackboard["wanted"] == "base" and episode.blackboard["felt"] == "fear"
    assert episode.record["emotions"] == ["fear"]
    assert episode.record["policies"]["speed"]["reward_sum"] == -1.0
    assert result.world["participant"] == "cautious"


def test_unknown_participant_on_the_command_line(capsys):
    from hrc.orchestrator.cli import main

    assert main(["run", "assembly_demo", "--participant", "nobody"]) == 2
    assert "participant 'nobody' not found" in capsys.readouterr().err


def test_the_profiles_body_moves_the_simulated_hand():
    from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
    from hrc.orchestrator.runner import Runner
    from hrc.scenes.world import MujocoWorld

    world = MujocoWorld("workcell_demo", physics="kinematic")
    tree = load_tree_text("version: 1\nname: t\nscene: workcell_demo\nroot: always_success\n")
    default_reach = world.person.params.reach_speed
    Runner(tree, world=world, provide={PARTICIPANT: open_participant("cautious")})
    assert world.person.params.reach_speed == 0.25 != default_reach  # cautious.yaml: body.reach_speed
    assert world.person.params.reaction_time_s == 0.5


def test_the_interactive_participant_means_says_shows_and_answers_at_the_terminal():
    out = io.StringIO()
    typed = "3\nplease take a block\npoint to the pile\n6\nthat's it, good job\n\n"
    person = InteractiveParticipant(stdin=io.StringIO(typed), stdout=out)
    meant = person.intend({"robot_holding": None, "person_holding": None})
    assert meant == "pick_block" and "robot_holding: nothing" in out.getvalue()
    shown = person.express(meant)
    assert shown == {"utterance": "please take a block", "body": 2, "hand": 5}
    assert person.recognised("hand", 5) == 5
    assert person.feedback(meant, "pick_block") == "that's it, good job"
    assert person.feedback(meant, "stop") is None  # an empty line: silence


def test_the_interactive_participant_teaches_and_builds_words_at_the_terminal():
    out = io.StringIO()
    typed = "robot\n\nr\no\n\n"
    person = InteractiveParticipant(stdin=io.StringIO(typed), stdout=out)
    assert person.demonstration() == list("ROBOT")
    assert person.demonstration() is None  # Enter: no more orderings
    assert person.head_start() == ["R"]
    assert person.wants_next(["R"]) == "O" and "reads R" in out.getvalue()
    assert person.wants_next(["R"]) == "O"  # asked again at R (after a rejection): not asked twice
    assert person.wants_next(list("RO")) is None  # Enter: the word is complete
