"""ERAO (papers/000): the equations with numbers worked by hand, the layer's contract, pre-training.

Each equation test writes the paper's arithmetic out beside the expected literal.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from hrc.policies.erao import EMOTIONS, PAPER_ACTIONS, EraoLayer, emotion_reward, pretrain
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
        {"layer": layer.config["layer"], "options": list(options), "q": table, "choices": counts, "steps": 0}
    )
    return layer


def q_of(layer: EraoLayer, emotion: str, option: str) -> float:
    return float(layer.q[EMOTIONS.index(emotion), layer.options.index(option)])


def chose(emotion: str, option: str, options=SPEED) -> Decision:
    return Decision(option, tuple(options), {"emotion": emotion})


# Eq. 1 ---------------------------------------------------------------------------------------


def test_eq1_pleasant_emotions_reward_negative_ones_penalise_surprise_is_neutral():
    assert EMOTIONS == ("anger", "disgust", "fear", "happiness", "neutral", "sadness", "surprise")
    assert {e: emotion_reward(e) for e in EMOTIONS} == {
        "anger": -1.0,
        "disgust": -1.0,
        "fear": -1.0,
        "happiness": 1.0,
        "neutral": 1.0,
        "sadness": -1.0,
        "surprise": 0.0,
    }
    assert emotion_reward("happiness", r=2.5) == 2.5
    assert emotion_reward("sadness", r=2.5) == -2.5
    assert emotion_reward("surprise", r=2.5) == 0.0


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


def test_eq3_epsilon_decays_by_its_factor_after_every_update_down_to_the_floor():
    speed = EraoLayer(np.random.default_rng(0), epsilon_start=1.0, epsilon_decay=0.5, epsilon_min=0.1)
    seen = []
    for _ in range(6):
        d = speed.act({"emotion": "anger"}, SPEED)
        seen.append(d.info["epsilon"])
        speed.learn(d, -1.0, {"emotion": "anger"})
    # 1, 0.5, 0.25, 0.125, then max(0.1, 0.0625) = 0.1, max(0.1, 0.03125) = 0.1
    assert seen == pytest.approx([1.0, 0.5, 0.25, 0.125, 0.1, 0.1])
    assert speed.state()["steps"] == 6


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
    distance = EraoLayer()
    distance.act({"emotion": "fear"}, ["close", "middle", "far"])
    with pytest.raises(
        PolicyError, match=r"for options \['stop', 'slow', 'default'\].*\['close', 'middle', 'far'\]"
    ):
        distance.load(good)


# pre-training (Fig. 5) -------------------------------------------------------------------------


def paper_layers(seed: int) -> tuple[dict[str, EraoLayer], EraoLayer, np.random.Generator]:
    root = np.random.default_rng(seed)
    lows = {name: EraoLayer(np.random.default_rng(root.integers(2**31)), layer="low") for name in TYPES}
    high = EraoLayer(np.random.default_rng(root.integers(2**31)), layer="high")
    return lows, high, np.random.default_rng(root.integers(2**31))


def test_pretraining_on_random_emotions_settles_at_the_expected_reward_of_eq1():
    lows, high, rng = paper_layers(0)
    curves = pretrain(lows, high, 2000, rng)
    assert {k: len(v) for k, v in curves.items()} == {
        k: 2000 for k in ("low", "high", "low_running", "high_running")
    }
    assert (
        sum(layer.state()["steps"] for layer in lows.values()) == 4 * 2000 and high.state()["steps"] == 2000
    )
    # The first episodes are single rewards of Eq. 1 (averaged over the four low layers): extremes.
    assert curves["low"][0] in {-1.0, -0.75, -0.5, -0.25, 0.0, 0.25, 0.5, 0.75, 1.0}
    # A random next emotion, whatever the robot does: E[Eq. 1] = (2 * 1 + 0 - 4 * 1) / 7 = -2/7 = -0.286
    # (happiness, neutral +1; surprise 0; anger, disgust, fear, sadness -1). Measured: -0.284, not the
    # paper's 0.3 to 0.4: random emotions carry no information about the action, so the settle value
    # is fixed by Eq. 1's mapping alone.
    late = curves["low_running"][1000:]
    assert late[-1] == pytest.approx(-2 / 7, abs=0.03)
    assert max(late) - min(late) < 0.03  # it has stopped fluctuating (measured range 0.012)
    # The high layer learns from -2/7 * w, w in [1 - alpha, 1] = [0.9, 1] (Eq. 5). Measured: -0.271.
    late = curves["high_running"][1000:]
    assert -2 / 7 - 0.03 < late[-1] < -0.9 * 2 / 7 + 0.03
    assert max(late) - min(late) < 0.05  # one reward per episode here, not four (measured range 0.043)


def test_pretraining_with_a_persons_preferences_learns_them():
    preferences = {
        "high": {"fear": "movement_speed", "anger": "reaction_time"},
        "movement_speed": {"fear": "slow"},
        "reaction_time": {"anger": "heavy_delay"},
    }
    lows, high, rng = paper_layers(1)
    curves = pretrain(lows, high, 2000, rng, preferences)

    def best(layer: EraoLayer, emotion: str) -> str:  # the greedy choice of Eq. 3
        return layer.options[int(np.argmax(layer.q[EMOTIONS.index(emotion)]))]

    assert best(lows["movement_speed"], "fear") == "slow"
    assert best(lows["reaction_time"], "anger") == "heavy_delay"
    assert best(high, "fear") == "movement_speed"
    assert best(high, "anger") == "reaction_time"
    # Rewards rise above the random baseline of -2/7 where a preference is met, and settle.
    # Low: 2 of the 4 layers have a preference in 1 of the 7 emotions; measured -0.196.
    assert np.mean(curves["low"][1000:]) > -2 / 7 + 0.05
    # High: a preference in 2 of the 7 emotions, met through the trained low layer; measured 0.059.
    assert np.mean(curves["high"][1000:]) > -2 / 7 + 0.2
    late = curves["high_running"][1000:]
    assert max(late) - min(late) < 0.05  # measured range 0.022


def test_pretraining_needs_the_two_layers_declared():
    lows, high, rng = paper_layers(0)
    with pytest.raises(PolicyError, match="layer: high"):
        pretrain(lows, lows["movement_speed"], 10, rng)
    with pytest.raises(PolicyError, match="'mystery' has no options"):
        pretrain({"mystery": EraoLayer(layer="low")}, high, 10, rng)
    with pytest.raises(PolicyError, match=r"preferences\['movement_speed'\]\['fear'\] = 'fast'"):
        pretrain(lows, high, 10, rng, {"movement_speed": {"fear": "fast"}})
