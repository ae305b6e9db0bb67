"""ERAO (papers/000): the equations with numbers worked by hand, the layer's contract, pre-training.

Each equation test writes the paper's arithmetic out beside the expected literal.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from hrc.policies.erao import (
    EMOTIONS,
    OUTCOME,
    PAPER_ACTIONS,
    EraoLayer,
    emotion_reward,
    pretrain,
    prior_case,
)
from hrc.policies.policy import Decision, PolicyError

SPEED = ["stop", "slow", "default"]
TYPES = list(PAPER_ACTIONS)  # movement_speed, drop_off_distance, reaction_time, success_rate


def layer_with(q: dict[str, list[float]], options=SPEED, choices=None, **config) -> EraoLayer:
    """A layer whose Q-table (and choice counts) start from the given rows; other rows are zero."""
    layer = EraoLayer(np.random.default_rng(0), **config)
    table = np.zeros((len(EMOTIONS), len(options)))
    counts = np.zeros((len(EMOTIONS), len(options)), dtype=np.int64)
    for emotion, row in q.items():
        table[EMOTIONS.index(emotion)] = row
    for emotion, row in (choices or {}).items():
        counts[EMOTIONS.index(emotion)] = row
    layer.load(
        {
            "layer": layer.config["layer"],
            "options": list(options),
            "q": table,
            "choices": counts,
            "visits": np.zeros(len(EMOTIONS), dtype=np.int64),
            "steps": 0,
        }
    )
    return layer


def q_of(layer: EraoLayer, emotion: str, option: str) -> float:
    return float(layer.q[EMOTIONS.index(emotion), layer.options.index(option)])


def chose(emotion: str, option: str, options=SPEED) -> Decision:
    return Decision(option, tuple(options), {"emotion": emotion})


# Eq. 1 ---------------------------------------------------------------------------------------


def test_eq1_outcome_happiness_rewards_neutral_is_zero_negative_and_surprise_penalise():
    assert EMOTIONS == ("anger", "disgust", "fear", "happiness", "neutral", "sadness", "surprise")
    assert OUTCOME == {
        "anger": -1,
        "disgust": -1,
        "fear": -1,
        "happiness": 1,  # Reward
        "neutral": 0,  # Eq. 1's literal "0 Neutral"
        "sadness": -1,
        "surprise": -1,  # not among the "neutral and happy responses": Penalty
    }
    assert emotion_reward("happiness", r=2.5) == 2.5
    assert emotion_reward("sadness", r=2.5) == -2.5
    assert emotion_reward("neutral", r=2.5) == 0.0
    assert emotion_reward("surprise", r=2.5) == -2.5


def test_eq1_the_magnitude_is_r_of_the_state_and_action_pair():
    speed = layer_with({"fear": [0.5, 0.0, 0.0]}, reward=1.0, reward_table={"fear": {"stop": 2.0}}, gamma=0.9)
    assert (
        speed.r("fear", "stop") == 2.0 and speed.r("fear", "slow") == 1.0 and speed.r("anger", "stop") == 1.0
    )
    out = speed.learn(chose("fear", "stop"), -1.0, None)  # a Penalty for (fear, stop): -R[fear, stop] = -2
    assert out["reward"] == -2.0
    # Eq. 2 (terminal): 0.5 + 0.1 * (-2 - 0.5) = 0.25
    assert q_of(speed, "fear", "stop") == pytest.approx(0.25)
    out = speed.learn(chose("fear", "slow"), 1.0, None)  # a Reward for (fear, slow): +R = +1
    assert out["reward"] == 1.0 and q_of(speed, "fear", "slow") == pytest.approx(0.1)  # 0 + 0.1 * 1
    assert speed.learn(chose("fear", "stop"), 0.0, None)["reward"] == 0.0  # Neutral: 0 whatever R


def test_eq1_in_pretraining_the_preferred_action_is_rewarded_another_penalised_no_preference_neutral():
    prior = {"fear": "stop"}
    assert prior_case(prior, "fear", "stop") == 1
    assert [prior_case(prior, "fear", o) for o in ("slow", "default")] == [-1, -1]
    assert prior_case(prior, "happiness", "default") == 0


@pytest.mark.parametrize(
    ("config", "message"),
    [
        ({"prior": {"joy": "stop"}}, "'prior'.*'joy'"),
        ({"reward_table": {"fear": {"stop": -1}}}, r"'reward_table'.*fear\.stop must be a number >= 0"),
        ({"reward_table": {"rage": {"stop": 1}}}, "'reward_table'.*'rage'"),
    ],
)
def test_a_bad_prior_or_reward_table_is_refused_when_the_layer_is_built(config, message):
    with pytest.raises(PolicyError, match=message):
        EraoLayer(**config)


def test_a_prior_naming_an_option_the_layer_does_not_have_is_refused_at_the_first_choice():
    with pytest.raises(PolicyError, match=r"'prior'.*fear: 'fast' is not one of"):
        EraoLayer(prior={"fear": "fast"}).act({"emotion": "fear"}, SPEED)


# Eq. 2 ---------------------------------------------------------------------------------------


def test_eq2_q_update_bootstraps_on_the_best_action_of_the_next_emotion():
    speed = layer_with({"fear": [0.5, 0.0, 0.0], "happiness": [-0.3, 0.2, 0.1]}, alpha=0.1, gamma=0.9)
    out = speed.learn(chose("fear", "stop"), 1.0, {"emotion": "happiness"})
    # a' = argmax Q[happiness] = slow (0.2), not the chosen 'stop' (-0.3):
    # 0.5 + 0.1 * (1 + 0.9 * 0.2 - 0.5) = 0.5 + 0.1 * 0.68 = 0.568
    assert q_of(speed, "fear", "stop") == pytest.approx(0.568)
    assert out["td_error"] == pytest.approx(0.68)  # 1 + 0.18 - 0.5
    assert out["reward"] == 1.0 and "weight" not in out  # a low layer learns from the reward as given
    assert (
        q_of(speed, "fear", "slow") == 0.0 and q_of(speed, "happiness", "slow") == 0.2
    )  # nothing else moved


@pytest.mark.parametrize("next_observation", [None, {"emotion": None}])
def test_eq2_without_a_next_emotion_is_a_terminal_update(next_observation):
    speed = layer_with({"fear": [0.5, 0.0, 0.0], "happiness": [9.0, 9.0, 9.0]}, alpha=0.1, gamma=0.9)
    out = speed.learn(chose("fear", "stop"), 1.0, next_observation)
    # 0.5 + 0.1 * (1 - 0.5) = 0.55
    assert q_of(speed, "fear", "stop") == pytest.approx(0.55)
    assert out["td_error"] == pytest.approx(0.5)


# Eqs. 4 and 5 --------------------------------------------------------------------------------


def test_eq4_eq5_high_layer_reward_is_weighted_by_how_often_the_type_was_chosen():
    high = layer_with({}, TYPES, choices={"fear": [3, 1, 0, 0]}, layer="high", alpha=0.1, gamma=0.9)
    out = high.learn(chose("fear", "movement_speed", TYPES), -1.0, {"emotion": "neutral"})
    # Eq. 5: w = 1 - 0.1 * 3 / (3 + 1 + 0 + 0) = 0.925;  Eq. 4: R_high = -1 * 0.925 = -0.925
    assert out["weight"] == pytest.approx(0.925)
    assert out["reward"] == pytest.approx(-0.925)
    # Eq. 2: 0 + 0.1 * (-0.925 + 0.9 * 0 - 0) = -0.0925
    assert q_of(high, "fear", "movement_speed") == pytest.approx(-0.0925)

    out = high.learn(chose("fear", "movement_speed", TYPES), 1.0, {"emotion": "neutral"})
    # the choice was counted: w = 1 - 0.1 * 4 / 5 = 0.92; R_high = 1 * 0.92 = 0.92
    assert out["weight"] == pytest.approx(0.92)
    assert out["reward"] == pytest.approx(0.92)
    # -0.0925 + 0.1 * (0.92 + 0.9 * 0 + 0.0925) = -0.0925 + 0.10125 = 0.00875
    assert q_of(high, "fear", "movement_speed") == pytest.approx(0.00875)


@pytest.mark.parametrize(
    ("option", "weight"),
    [
        ("drop_off_distance", 0.975),  # 1 - 0.1 * 1 / 4
        ("reaction_time", 1.0),  # 1 - 0.1 * 0 / 4
    ],
)
def test_eq5_a_rarely_chosen_type_keeps_more_of_the_reward(option, weight):
    high = layer_with({}, TYPES, choices={"fear": [3, 1, 0, 0]}, layer="high", alpha=0.1)
    assert high.learn(chose("fear", option, TYPES), 1.0, None)["weight"] == pytest.approx(weight)


def test_eq5_first_choice_in_an_emotion_has_nothing_to_balance():
    high = layer_with({}, TYPES, choices={"fear": [5, 0, 0, 0]}, layer="high", alpha=0.1)
    out = high.learn(chose("sadness", "movement_speed", TYPES), 1.0, None)  # no choices yet in sadness
    assert out["weight"] == 1.0 and out["reward"] == 1.0


# Eq. 3 ---------------------------------------------------------------------------------------


def test_eq3_with_epsilon_zero_the_greedy_option_is_always_taken():
    speed = layer_with({"fear": [0.0, 0.3, -0.1]}, epsilon_start=0.0, epsilon_min=0.0)
    decisions = [speed.act({"emotion": "fear"}, SPEED) for _ in range(200)]
    assert {d.option for d in decisions} == {"slow"}
    assert not any(d.explored for d in decisions)
    assert decisions[0].values == {"stop": 0.0, "slow": 0.3, "default": -0.1}
    assert decisions[0].info["epsilon"] == 0.0


def test_eq3_greedy_ties_are_broken_at_random():
    speed = EraoLayer(np.random.default_rng(1), epsilon_start=0.0, epsilon_min=0.0)
    assert {speed.act({"emotion": "neutral"}, SPEED).option for _ in range(200)} == set(SPEED)


def test_eq3_with_epsilon_one_every_option_is_taken():
    speed = layer_with({"fear": [0.0, 5.0, 0.0]}, epsilon_start=1.0, epsilon_decay=1.0)
    decisions = [speed.act({"emotion": "fear"}, SPEED) for _ in range(300)]
    assert {d.option for d in decisions} == set(SPEED)
    assert all(d.explored for d in decisions)


def test_eq3_epsilon_is_the_probability_of_exploring_not_of_exploiting():
    speed = EraoLayer(np.random.default_rng(2), epsilon_start=0.2, epsilon_decay=1.0, epsilon_min=0.2)
    explored = np.mean([speed.act({"emotion": "fear"}, SPEED).explored for _ in range(4000)])
    assert explored == pytest.approx(0.2, abs=0.02)  # the printed conditions taken literally would give 0.8


def test_eq3_epsilon_decays_per_visit_of_the_state_down_to_the_floor():
    speed = EraoLayer(np.random.default_rng(0), epsilon_start=1.0, epsilon_decay=0.5, epsilon_min=0.1)
    seen = []
    for _ in range(6):
        d = speed.act({"emotion": "anger"}, SPEED)
        seen.append(d.info["epsilon"])
        speed.learn(d, -1.0, {"emotion": "anger"})
    # 1, 0.5, 0.25, 0.125, then max(0.1, 0.0625) = 0.1, max(0.1, 0.03125) = 0.1
    assert seen == pytest.approx([1.0, 0.5, 0.25, 0.125, 0.1, 0.1])
    assert speed.state()["steps"] == 6
    # another state has not been visited: it still explores at epsilon_start
    assert speed.epsilon("fear") == 1.0 and speed.act({"emotion": "fear"}, SPEED).info["epsilon"] == 1.0


def test_eq3_a_new_phase_starts_the_schedule_again_and_keeps_what_was_learned():
    speed = EraoLayer(np.random.default_rng(0), epsilon_start=0.3, epsilon_decay=0.5, epsilon_min=0.05)
    for _ in range(3):
        speed.learn(speed.act({"emotion": "fear"}, SPEED), 1.0, None)
    assert speed.epsilon("fear") == pytest.approx(0.05)  # max(0.05, 0.3 * 0.5^3 = 0.0375)
    q = speed.q.copy()
    speed.new_phase()
    assert speed.epsilon("fear") == 0.3
    np.testing.assert_array_equal(speed.q, q)
    assert speed.choices.sum() == 3 and speed.steps == 3


def test_the_default_schedule_is_the_personalisation_one():
    layer = EraoLayer()
    # 0.3 * 0.95^n: 0.3 at the first visit, 0.3 * 0.95^14 = 0.146 (about half) after 14
    assert layer.epsilon("fear") == 0.3
    layer.visits[EMOTIONS.index("fear")] = 14
    assert layer.epsilon("fear") == pytest.approx(0.3 * 0.95**14) == pytest.approx(0.1463, abs=1e-4)


def test_a_frozen_layer_chooses_greedily_and_learns_nothing():
    speed = layer_with({"fear": [0.0, 0.3, -0.1]}, frozen=True, epsilon_start=1.0, epsilon_decay=1.0)
    decisions = [speed.act({"emotion": "fear"}, SPEED) for _ in range(50)]
    assert {d.option for d in decisions} == {"slow"} and decisions[0].info["epsilon"] == 0.0
    before = speed.state()
    out = speed.learn(decisions[0], -1.0, {"emotion": "anger"})
    assert out == {"reward": -1.0, "frozen": True}
    np.testing.assert_array_equal(speed.state()["q"], before["q"])
    assert speed.state()["steps"] == before["steps"] == 0


# state and load --------------------------------------------------------------------------------


def test_a_trained_layer_saved_and_loaded_acts_the_same():
    rng = np.random.default_rng(3)
    lows = {name: EraoLayer(np.random.default_rng(i), layer="low") for i, name in enumerate(TYPES)}
    high = EraoLayer(np.random.default_rng(9), layer="high")
    pretrain(lows, high, 200, rng)

    saved = high.state()
    plain = {k: v for k, v in saved.items() if not isinstance(v, np.ndarray)}
    json.dumps(plain)  # everything but the arrays is plain JSON: no pickle needed
    assert saved["options"] == TYPES and saved["q"].shape == (7, 4) and saved["choices"].sum() == 200

    again = EraoLayer(np.random.default_rng(123), layer="high", epsilon_start=0.0, epsilon_min=0.0)
    again.load(saved)
    for emotion in EMOTIONS:
        assert again.act({"emotion": emotion}, TYPES).values == high.act({"emotion": emotion}, TYPES).values
    assert again.state()["steps"] == saved["steps"] == 200
    assert saved["visits"].sum() == 0  # pre-training ended with a new phase
    np.testing.assert_array_equal(again.state()["choices"], saved["choices"])
    # the choice counts came along, so Eq. 5 goes on from where it was
    d = chose("fear", "movement_speed", TYPES)
    assert again.learn(d, 1.0, None)["weight"] == high.learn(d, 1.0, None)["weight"]


def test_a_layer_survives_the_policy_store_without_pickle(tmp_path):
    store = pytest.importorskip("hrc.policies.store")
    speed = layer_with({"fear": [0.5, 0.0, -0.2]}, choices={"fear": [2, 0, 1]})
    speed.learn(chose("fear", "stop"), 1.0, {"emotion": "neutral"})
    store.save_state(tmp_path / "speed.npz", speed)
    again = EraoLayer()
    store.load_state(tmp_path / "speed.npz", again)
    np.testing.assert_array_equal(again.q, speed.q)
    np.testing.assert_array_equal(again.choices, speed.choices)
    assert again.options == speed.options and again.steps == speed.steps == 1


def test_a_state_is_a_copy_not_a_view_of_the_table():
    speed = layer_with({"fear": [0.5, 0.0, 0.0]})
    saved = speed.state()
    speed.learn(chose("fear", "stop"), 1.0, None)
    assert saved["q"][EMOTIONS.index("fear"), 0] == 0.5


# errors ----------------------------------------------------------------------------------------


@pytest.mark.parametrize("observation", [{"emotion": "joy"}, {"emotion": None}, {}, {"emotion": "Happiness"}])
def test_an_observation_without_one_of_the_seven_emotions_is_refused(observation):
    with pytest.raises(PolicyError, match="anger, disgust, fear, happiness, neutral, sadness, surprise"):
        EraoLayer().act(observation, SPEED)


def test_an_unknown_emotion_has_no_reward():
    with pytest.raises(PolicyError, match="'joy'"):
        emotion_reward("joy")


def test_an_unknown_next_emotion_is_refused():
    speed = EraoLayer()
    d = speed.act({"emotion": "fear"}, SPEED)
    with pytest.raises(PolicyError, match="next observation has emotion 'joy'"):
        speed.learn(d, 1.0, {"emotion": "joy"})


def test_the_options_of_a_layer_cannot_change():
    speed = EraoLayer()
    speed.act({"emotion": "fear"}, SPEED)
    with pytest.raises(PolicyError, match=r"\['stop', 'slow', 'default'\].*\['stop', 'slow'\]"):
        speed.act({"emotion": "fear"}, ["stop", "slow"])
    with pytest.raises(PolicyError, match="distinct options"):
        EraoLayer().act({"emotion": "fear"}, ["stop", "stop"])


def test_learning_needs_a_decision_of_this_layer():
    with pytest.raises(PolicyError, match="before it chose"):
        EraoLayer().learn(chose("fear", "stop"), 1.0, None)
    speed = EraoLayer()
    speed.act({"emotion": "fear"}, SPEED)
    with pytest.raises(PolicyError, match="chooses among"):
        speed.learn(chose("fear", "close", ["close", "middle", "far"]), 1.0, None)
    with pytest.raises(PolicyError, match="finite number"):
        speed.learn(chose("fear", "stop"), float("nan"), None)


@pytest.mark.parametrize(
    ("config", "message"),
    [
        ({"layer": "middle"}, "'layer'.*one of 'high', 'low'"),
        ({"alpha": 1.5}, "'alpha'.*<= 1"),
        ({"alpha": "fast"}, "'alpha'.*expected float"),
        ({"gamma": -0.1}, "'gamma'.*>= 0"),
        ({"epsilon_decay": 2.0}, "'epsilon_decay'.*<= 1"),
        ({"epsilon_start": 0.2, "epsilon_min": 0.5}, "'epsilon_min'.*above epsilon_start"),
        ({"beta": 0.3}, "no parameter 'beta'"),
    ],
)
def test_bad_parameters_are_refused_when_the_layer_is_built(config, message):
    with pytest.raises(PolicyError, match=message):
        EraoLayer(**config)


def test_a_state_that_does_not_fit_is_refused_with_the_reason():
    good = layer_with({"fear": [0.5, 0.0, 0.0]}).state()
    with pytest.raises(PolicyError, match=r"'q' has shape \(7, 2\), expected \(7, 3\)"):
        EraoLayer().load({**good, "q": np.zeros((7, 2))})
    with pytest.raises(PolicyError, match="'choices' has shape"):
        EraoLayer().load({**good, "choices": np.zeros((6, 3))})
    with pytest.raises(PolicyError, match="of a 'low' layer, this is a 'high' layer"):
        EraoLayer(layer="high").load(good)
    with pytest.raises(PolicyError, match="lacks q"):
        EraoLayer().load({k: v for k, v in good.items() if k != "q"})
    with pytest.raises(PolicyError, match=r"'visits' has shape \(3,\), expected \(7,\)"):
        EraoLayer().load({**good, "visits": np.zeros(3)})
    distance = EraoLayer()
    distance.act({"emotion": "fear"}, ["close", "middle", "far"])
    with pytest.raises(
        PolicyError, match=r"for options \['stop', 'slow', 'default'\].*\['close', 'middle', 'far'\]"
    ):
        distance.load(good)


# pre-training (Fig. 5) -------------------------------------------------------------------------


SCHEDULE = {"epsilon_start": 1.0, "epsilon_decay": 0.99, "epsilon_min": 0.05}
PRIOR = {
    "movement_speed": {"fear": "stop"},
    "drop_off_distance": {"disgust": "far"},
    "reaction_time": {"anger": "no_delay"},
    "success_rate": {"surprise": "correct"},
}


def prior_layers(seed: int) -> tuple[dict[str, EraoLayer], EraoLayer, np.random.Generator]:
    root = np.random.default_rng(seed)
    lows = {
        name: EraoLayer(
            np.random.default_rng(root.integers(2**31)), layer="low", prior=PRIOR[name], **SCHEDULE
        )
        for name in TYPES
    }
    high = EraoLayer(np.random.default_rng(root.integers(2**31)), layer="high", **SCHEDULE)
    return lows, high, np.random.default_rng(root.integers(2**31))


def best(layer: EraoLayer, emotion: str) -> str:  # the greedy choice of Eq. 3
    return layer.options[int(np.argmax(layer.q[EMOTIONS.index(emotion)]))]


def test_pretraining_rewards_depend_on_the_action_through_the_declared_prior():
    lows, high, rng = prior_layers(0)
    curves = pretrain(lows, high, 2000, rng)
    assert {k: len(v) for k, v in curves.items()} == {
        k: 2000 for k in ("low", "high", "low_running", "high_running")
    }
    assert sum(layer.steps for layer in lows.values()) == 4 * 2000 and high.steps == 2000
    # each episode's low reward is one of Eq. 1's cases (+1, 0, -1), averaged over the four layers
    assert set(np.round(np.array(curves["low"]) * 4).astype(int)) <= set(range(-4, 5))
    # the low layers learned the prior; the high layer the type that has a preference there
    assert best(lows["movement_speed"], "fear") == "stop"
    assert best(lows["drop_off_distance"], "disgust") == "far"
    assert best(lows["reaction_time"], "anger") == "no_delay"
    assert best(lows["success_rate"], "surprise") == "correct"
    felt = ("fear", "disgust", "anger", "surprise")
    assert [best(high, e) for e in felt] == [
        "movement_speed",
        "drop_off_distance",
        "reaction_time",
        "success_rate",
    ]
    # Where it settles. Low: each layer has a preference in 1 of the 7 emotions, so once learned
    # a layer earns about +1 in 1/7 of its episodes and 0 in the rest: 1/7 = 0.143 minus what
    # exploring costs; the running mean also carries the first, exploring episodes. Measured 0.079.
    assert curves["low_running"][-1] == pytest.approx(0.08, abs=0.03)
    late = curves["low_running"][1000:]
    assert max(late) - min(late) < 0.05  # it has stopped fluctuating
    # High: 4 of the 7 emotions have a type whose trained sub-action earns +1, weighted by Eq. 5
    # (w in [0.9, 1]): about 4/7 * 0.95 = 0.54 once learned, less what exploring costs: the last
    # 500 episodes average 0.46 (measured). The running mean, which carries the exploring start,
    # is in the paper's band of 0.3-0.4 at episode 2000 (measured 0.376) but has not settled
    # there: it was 0.29 at episode 1000 and is still rising towards the episodes' mean.
    assert np.mean(curves["high"][1500:]) == pytest.approx(0.46, abs=0.05)
    assert 0.3 <= curves["high_running"][-1] <= 0.4
    assert curves["high_running"][1000] < curves["high_running"][-1] - 0.05
    # the person's phase starts the schedule again
    assert all(layer.epsilon("fear") == 1.0 for layer in (*lows.values(), high))


def test_pretraining_without_any_prior_has_nothing_to_learn():
    lows = {
        name: EraoLayer(np.random.default_rng(i), layer="low", **SCHEDULE) for i, name in enumerate(TYPES)
    }
    high = EraoLayer(np.random.default_rng(9), layer="high", **SCHEDULE)
    curves = pretrain(lows, high, 300, np.random.default_rng(1))
    # every case is Eq. 1's Neutral: every reward 0, every Q-value 0
    assert set(curves["low"]) == {0.0} and set(curves["high"]) == {0.0}
    assert not np.any(high.q) and not any(np.any(layer.q) for layer in lows.values())


def test_pretraining_needs_the_two_layers_declared():
    lows, high, rng = prior_layers(0)
    with pytest.raises(PolicyError, match="layer: high"):
        pretrain(lows, lows["movement_speed"], 10, rng)
    with pytest.raises(PolicyError, match="'mystery' has no options"):
        pretrain({"mystery": EraoLayer(layer="low")}, high, 10, rng)
    with pytest.raises(PolicyError, match=r"'prior'.*fear: 'fast' is not one of"):
        pretrain({"movement_speed": EraoLayer(layer="low", prior={"fear": "fast"})}, high, 10, rng)


def test_the_other_reading_of_random_emotions_rewards_a_random_reaction_whatever_was_done():
    # reward_from="random_emotion": the next emotion is drawn at random and Eq. 1's case of it is
    # the reward (x R = 1), so each low episode's reward is OUTCOME of the emotion drawn after it
    low = EraoLayer(np.random.default_rng(3), layer="low", prior={"fear": "stop"}, **SCHEDULE)
    high = EraoLayer(np.random.default_rng(4), layer="high", **SCHEDULE)
    curves = pretrain(
        {"movement_speed": low}, high, 5, np.random.default_rng(7), reward_from="random_emotion"
    )
    draws = np.random.default_rng(7)
    emotions = [EMOTIONS[draws.integers(len(EMOTIONS))] for _ in range(6)]  # the start, then s' x 5
    assert curves["low"] == [float(OUTCOME[e]) for e in emotions[1:]]


def test_with_random_reactions_every_action_earns_the_mean_case_of_eq1():
    # E[case] over the seven emotions: (+1 happiness + 0 neutral - 5 others) / 7 = -4/7 = -0.571,
    # for every action: no action-reward association to learn, far from Fig. 5's 0.3-0.4
    lows, high, rng = prior_layers(1)
    curves = pretrain(lows, high, 2000, rng, reward_from="random_emotion")
    assert np.mean(curves["low"]) == pytest.approx(-4 / 7, abs=0.02)
    # Eqs. 4-5: w = 1 - alpha * share, about 1 - 0.1 / 4 = 0.975 with the four types chosen evenly
    assert np.mean(curves["high"]) == pytest.approx(-4 / 7 * 0.975, abs=0.03)
    with pytest.raises(PolicyError, match="reward_from must be one of prior, random_emotion"):
        pretrain(lows, high, 10, rng, reward_from="made_up")


def test_settled_at_is_where_a_running_average_stays_in_the_band_to_the_end():
    from hrc.policies.erao import settled_at

    assert settled_at([0.9, 0.35, 0.5, 0.38, 0.33]) == 4  # in at 2, out at 3, in from 4 to the end
    assert settled_at([0.3, 0.4]) == 1  # the band's edges are inside
    assert settled_at([0.35, 0.2]) is None and settled_at([]) is None
    assert settled_at([0.1, 0.15], band=(0.1, 0.2)) == 1
