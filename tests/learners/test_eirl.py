"""eIRL's deviation Q-vectors (papers/002, Fig. 3), branch by branch, with the exact values."""

from __future__ import annotations

import pytest

from hrc.policies.eirl import DeviationQ, ExploreHandling, deviation_key
from hrc.policies.policy import PolicyError
from hrc.policies.store import load_state, save_state

SEEN = {"state": ["base"], "step": "heater", "deviation": "grasp_missed"}
ACTIONS = ["retry", "pick_place tray", "pick_place ring", "giveup"]


def test_first_occurrence_creates_a_zero_vector_and_asks_the_user():
    handler = DeviationQ(r_max=1.0)
    decision = handler.act(SEEN, ACTIONS)
    assert decision.info["ask"] is True  # lines 14-15: only initial values
    assert handler.vectors == {"base|heater": {"grasp_missed": dict.fromkeys(ACTIONS, 0.0)}}  # line 12
    assert handler.q_star == {"base|heater": 1.0}  # line 13: associated with Q*_{t,i}


def test_like_sets_the_chosen_action_to_r_max_and_the_others_to_zero():
    handler = DeviationQ(r_max=2.5)
    decision = handler.told(handler.act(SEEN, ACTIONS), "pick_place tray")
    handler.learn(decision, handler.feedback_reward(True))  # lines 19-24, alpha 1, gamma 0
    assert handler.vectors["base|heater"]["grasp_missed"] == {
        "retry": 0.0,
        "pick_place tray": 2.5,
        "pick_place ring": 0.0,
        "giveup": 0.0,
    }
    learned = handler.act(SEEN, ACTIONS)  # line 17: the next time, no question
    assert learned.option == "pick_place tray" and learned.info["ask"] is False


def test_dislike_sets_every_value_to_zero_and_the_user_is_asked_again():
    handler = DeviationQ()
    handler.learn(handler.told(handler.act(SEEN, ACTIONS), "retry"), handler.feedback_reward(True))
    assert handler.vectors["base|heater"]["grasp_missed"]["retry"] == 1.0
    decision = handler.act(SEEN, ACTIONS)
    assert decision.option == "retry" and not decision.info["ask"]
    handler.learn(decision, handler.feedback_reward(False))  # lines 25-26: r = 0 for the action taken
    assert handler.vectors["base|heater"]["grasp_missed"] == dict.fromkeys(ACTIONS, 0.0)
    again = handler.act(SEEN, ACTIONS)
    assert again.info["ask"] is True  # re-teaching: the user selects a different action
    handler.learn(handler.told(again, "giveup"), handler.feedback_reward(True))
    assert handler.vectors["base|heater"]["grasp_missed"] == {**dict.fromkeys(ACTIONS, 0.0), "giveup": 1.0}
    assert handler.act(SEEN, ACTIONS).option == "giveup"


def test_the_general_update_of_line_21_with_other_alpha_and_gamma():
    handler = DeviationQ(r_max=1.0, alpha=0.5, gamma=0.5)
    handler.vector({"state": ["base", "heater"], "step": "tray", "deviation": "x"}, ["retry"])  # Q* = 1
    decision = handler.told(handler.act(SEEN, ACTIONS), "retry")
    nxt = {"state": ["base", "heater"], "step": "tray"}
    handler.learn(decision, 1.0, nxt)
    # retry: 0 + 0.5 * (1 + 0.5 * 1 - 0) = 0.75; the others: 0 + 0.5 * (0 + 0.5 * 1 - 0) = 0.25
    assert handler.vectors["base|heater"]["grasp_missed"] == {**dict.fromkeys(ACTIONS, 0.25), "retry": 0.75}


def test_q_star_is_unchanged_by_deviations():
    handler = DeviationQ()
    for liked in (True, False, True):
        decision = handler.act(SEEN, ACTIONS)
        if decision.info["ask"]:
            decision = handler.told(decision, "giveup")
        handler.learn(decision, handler.feedback_reward(liked))
    assert handler.q_star == {"base|heater": 1.0}


def test_only_the_actions_feasible_now_are_chosen_and_new_ones_start_at_zero():
    handler = DeviationQ()
    handler.learn(handler.told(handler.act(SEEN, ACTIONS), "pick_place tray"), 1.0)
    without_tray = ["retry", "pick_place ring", "giveup", "pick_place lid"]
    decision = handler.act(SEEN, without_tray)
    assert decision.info["ask"] is True  # the taught action is not feasible: nothing known among these
    assert handler.vectors["base|heater"]["grasp_missed"]["pick_place lid"] == 0.0


def test_vectors_are_per_state_step_and_deviation():
    assert deviation_key(SEEN) == ("base|heater", "grasp_missed")
    handler = DeviationQ()
    handler.learn(handler.told(handler.act(SEEN, ACTIONS), "retry"), 1.0)
    other = {**SEEN, "deviation": "unreachable"}
    assert handler.act(other, ACTIONS).info["ask"] is True
    later = {**SEEN, "state": ["base", "tray"]}
    assert handler.act(later, ACTIONS).info["ask"] is True


def test_exploration_tries_every_action_in_turn_without_asking_then_keeps_the_liked_one():
    explorer = ExploreHandling()
    tried = []
    for _ in ACTIONS:
        decision = explorer.act(SEEN, ACTIONS)
        assert decision.info["ask"] is False and decision.explored
        tried.append(decision.option)
        explorer.learn(decision, explorer.feedback_reward(decision.option == "pick_place ring"))
    assert tried == ACTIONS
    assert explorer.vectors["base|heater"]["grasp_missed"] == {
        **dict.fromkeys(ACTIONS, 0.0),
        "pick_place ring": 1.0,
    }
    kept = explorer.act(SEEN, ACTIONS)
    assert kept.option == "pick_place ring" and not kept.explored and explorer.untried(SEEN, ACTIONS) == []


def test_an_action_that_failed_counts_as_tried_by_the_explorer():
    explorer = ExploreHandling()
    explorer.failed(explorer.act(SEEN, ACTIONS))  # retry did not reach its state
    assert explorer.act(SEEN, ACTIONS).option == "pick_place tray"


def test_state_survives_a_save_and_load(tmp_path):
    handler = DeviationQ()
    handler.learn(handler.told(handler.act(SEEN, ACTIONS), "pick_place ring"), 1.0)
    save_state(tmp_path / "deviations.npz", handler)
    loaded = DeviationQ()
    load_state(tmp_path / "deviations.npz", loaded)
    assert loaded.vectors == handler.vectors and loaded.q_star == handler.q_star
    assert loaded.act(SEEN, ACTIONS).option == "pick_place ring"


def test_bad_observations_and_choices_are_clear_errors():
    handler = DeviationQ()
    with pytest.raises(PolicyError, match="needs 'state', 'step' and 'deviation'"):
        handler.act({"state": []}, ACTIONS)
    with pytest.raises(PolicyError, match="not one of"):
        handler.told(handler.act(SEEN, ACTIONS), "dance")
    with pytest.raises(PolicyError, match="must be > 0"):
        DeviationQ(r_max=0.0)
