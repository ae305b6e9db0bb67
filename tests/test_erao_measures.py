"""The ERAO experiment's measures, with numbers worked by hand: the chance of a negative emotion
from the profile's own equations, the online windows, the targets, the figures over seeds."""

from __future__ import annotations

import doctest
import math

import pytest

import hrc.orchestrator.experiments.erao as erao
import hrc.policies.erao as erao_policy
from hrc.orchestrator.hri.participant import open_participant


def test_the_doctests_hold():
    for module in (erao, erao_policy):
        failed, tried = doctest.testmod(module)
        assert tried > 0 and failed == 0, module.__name__


def test_negative_chances_follow_p1_to_p8_by_hand():
    cautious = open_participant("cautious").profile  # v_c 0.25 sigma_v 0.15, r* 0 sigma_r 0.05, ...
    calm = {"peak_tool_speed": 0.2, "reach_m": 0.0, "waited_s": 2.0, "right_part": True}
    judged = erao.negative_chances(
        cautious,
        [{"peak_tool_speed": 0.55, "reach_m": 0.10, "waited_s": 2.0, "right_part": True}, calm, calm, calm],
    )
    # 1: D_speed (0.55 - 0.25) / 0.15 = 2, D_reach 0.10 / 0.05 = 2: D = 4, the tie goes to speed: fear
    # 2: nothing fresh; carried 0.5 * 2 = 1 each: D = 2, fear
    # 3: 0.5 each: D = 1.0 = theta_n: fear, and a chance of 1/2 with the noise
    # 4: 0.25 each: D = 0.5, neutral; P(eps >= 1 - 0.5) = P(Z >= 0.5 / 0.15 = 3.333) = 0.000429
    assert [j["emotion"] for j in judged] == ["fear", "fear", "fear", "neutral"]
    assert [j["discomfort"] for j in judged] == [4.0, 2.0, 1.0, 0.5]
    assert judged[0]["negative_chance"] == pytest.approx(1.0)
    assert judged[2]["negative_chance"] == pytest.approx(0.5)
    assert judged[3]["negative_chance"] == pytest.approx(0.000429, abs=2e-6)


def test_a_discomfort_felt_as_no_negative_emotion_has_no_negative_chance():
    # the indifferent person feels an awkward reach as neutral (emotions.reach: neutral)
    indifferent = open_participant("indifferent").profile  # r* 0.08, sigma_r 0.25
    far = {"peak_tool_speed": 0.1, "reach_m": 0.58, "waited_s": 1.0, "right_part": True}  # D_reach 2
    (judged,) = erao.negative_chances(indifferent, [far])
    assert judged["emotion"] == "neutral" and judged["negative_chance"] == 0.0
    (wrong,) = erao.negative_chances(indifferent, [{**far, "reach_m": 0.08, "right_part": False}])
    # P_wrong 1.2 = theta_n 1.2, felt as disgust: negative half the time
    assert wrong["emotion"] == "disgust" and wrong["negative_chance"] == pytest.approx(0.5)


def test_online_windows_split_the_handovers_by_their_time():
    records = [
        {"at_s": 0.0, "felt": "fear"},
        {"at_s": 899.9, "felt": "neutral"},
        {"at_s": 900.0, "felt": "anger"},  # 15 min: the second window
        {"at_s": 1799.0, "felt": "happiness"},
        {"at_s": 1800.0, "felt": "anger"},  # 30 min: past the end, in neither
    ]
    assert [len(w) for w in erao.windows(records, (15.0, 30.0))] == [2, 2]
    assert erao.window_rates(records, (15.0, 30.0)) == [0.5, 0.5]


def test_the_targets_by_hand():
    def cell(mean: float, spread: float) -> dict[str, float]:
        return {"mean": mean, "sd": spread}

    # the default does not suit (0.9 >= 0.2): ERAO's 0.5 must be below 0.8 - max(0.1, 0.1) = 0.7 and
    # below 0.9 - max(0.1, 0.05) = 0.8
    assert erao.online_target(cell(0.8, 0.1), cell(0.5, 0.1), cell(0.9, 0.05), True)[::2] == (False, True)
    # ... but 0.65 is not below its own 0-15 rate by more than the larger sd (0.2)
    assert erao.online_target(cell(0.8, 0.1), cell(0.65, 0.2), cell(0.9, 0.05), True)[2] is False
    # the default suits (0.1 < 0.2): ERAO's 0.15 <= 0.1 + max(0.05, 0.02); 0.2 is not
    assert erao.online_target(cell(0.3, 0.1), cell(0.15, 0.05), cell(0.1, 0.02), True)[::2] == (True, True)
    assert erao.online_target(cell(0.3, 0.1), cell(0.2, 0.05), cell(0.1, 0.02), True)[2] is False
    # a window without any handover (a phase too short): nothing to judge
    none = {"mean": None, "sd": None}
    assert erao.online_target(cell(0.8, 0.1), none, cell(0.9, 0.05), True) == (
        False,
        "none: a window had no handover",
        None,
    )
    # no setting the action set can reach avoids negative emotions: the target does not apply
    assert erao.online_target(cell(0.8, 0.1), cell(0.5, 0.1), cell(0.9, 0.05), False)[2] is None


def test_figures_over_seeds_keep_each_seeds_value():
    cell = erao.seed_stats([0.2, None, 0.4], [3, 4, 5])
    assert cell["mean"] == pytest.approx(0.3) and cell["sd"] == pytest.approx(math.sqrt(0.02))
    assert cell["seeds"] == {"3": 0.2, "4": None, "5": 0.4}
    assert erao.seed_stats([None], [0]) == {"mean": None, "sd": None, "seeds": {"0": None}}


def test_error_bars_of_a_rate_stay_within_0_and_1():
    from hrc.orchestrator.experiments import clipped  # every experiment's error bars

    bars = clipped([0.05, 0.9, 0.5], [0.2, 0.3, 0.1])
    assert bars.tolist() == [[0.05, 0.3, 0.1], [0.2, pytest.approx(0.1), 0.1]]
