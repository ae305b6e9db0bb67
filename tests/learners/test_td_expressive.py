"""``td_expressive`` (paper 003): Eq. 8-9 against numbers worked by hand, Table I's faces, and the
stored TD error that picks the next epoch's movement and gaze."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from hrc.policies.policy import PolicyError
from hrc.policies.registry import policy_kinds
from hrc.policies.td_expressive import FACES, TdExpressive, face_for, td_error

BALLS = ["red", "green", "blue", "yellow", "purple"]


def test_eq9_td_error_by_hand():
    # r + gamma * max Q(s') - Q(s, a) = 0.5 + 0.9 * 0.4 - 0.2 = 0.66
    assert td_error(0.5, 0.2, [0.1, 0.4, -0.3], 0.9) == pytest.approx(0.66)
    # the final state: no bootstrap, -0.3 - 0.1 = -0.4
    assert td_error(-0.3, 0.1, None, 0.9) == pytest.approx(-0.4)


def test_eq8_update_by_hand_with_the_papers_alpha_and_gamma():
    policy = TdExpressive(np.random.default_rng(0))
    assert policy.config["alpha"] == 0.8 and policy.config["gamma"] == 0.9
    d = policy.act({"step": 1}, BALLS)
    policy.q[2] = [0.0, 0.5, 0.0, 0.0, 0.0]  # max Q(s' = 2) = 0.5
    a = BALLS.index(d.option)
    policy.q[1, a] = 0.1
    info = policy.learn(d, 0.6, {"step": 2})
    # TD = 0.6 + 0.9 * 0.5 - 0.1 = 0.95; Q = 0.1 + 0.8 * 0.95 = 0.86
    assert info["td"] == pytest.approx(0.95)
    assert policy.q[1, a] == pytest.approx(0.86)
    assert info["face"] == "happy"  # 0.95 rounds to 1


def test_the_fifth_action_ends_the_epoch_without_bootstrap():
    policy = TdExpressive(np.random.default_rng(0))
    policy.act({"step": 0}, BALLS)
    policy.q[:] = 1.0
    d = policy.act({"step": 4}, BALLS)
    info = policy.learn(d, -0.5, {"step": 5})  # step 5: the final state
    assert info["td"] == pytest.approx(-0.5 - 1.0)
    with pytest.raises(PolicyError, match=r"0\.\.4"):
        policy.act({"step": 5}, BALLS)  # the final state is never acted in


@pytest.mark.parametrize(
    ("td", "face"),
    [
        (-2.0, "very_sad"),
        (-1.0, "sad"),
        (0.0, "neutral"),
        (1.0, "happy"),
        (2.0, "very_happy"),
        (-1.5, "very_sad"),  # a half: away from zero
        (-0.5, "sad"),
        (0.49, "neutral"),
        (0.5, "happy"),
        (1.5, "very_happy"),
        (-7.3, "very_sad"),  # beyond the range: the end expressions
        (9.0, "very_happy"),
    ],
)
def test_table_one_maps_the_td_error_to_the_nearest_expression(td, face):
    assert face_for(td) == face


def test_table_one_has_five_faces_in_order():
    assert [face_for(v) for v in (-2, -1, 0, 1, 2)] == list(FACES)
    with pytest.raises(PolicyError):
        face_for(float("nan"))


def test_the_stored_td_error_of_a_state_picks_the_next_epochs_movement_and_gaze():
    policy = TdExpressive(np.random.default_rng(1))
    first = policy.act({"step": 2}, BALLS)
    assert first.info == {"td": None, "movement": "uncertain", "gaze": "none"}  # no TD yet
    policy.learn(first, 0.8, {"step": 3})
    again = policy.act({"step": 2}, BALLS)
    assert again.info["movement"] == "certain" and again.info["gaze"] == "anticipatory"
    assert again.info["td"] == pytest.approx(0.8)
    policy.learn(again, -0.7, {"step": 3})
    third = policy.act({"step": 2}, BALLS)
    assert third.info["movement"] == "uncertain" and third.info["gaze"] == "none"
    # a TD of exactly 0 is certain (TD >= 0)
    policy.td[2] = 0.0
    assert policy.act({"step": 2}, BALLS).info["movement"] == "certain"
    # other states are untouched
    assert policy.act({"step": 0}, BALLS).info["movement"] == "uncertain"


def test_epsilon_decreases_after_each_action():
    """The ablation's schedule (before issue 26): x decay per action."""
    policy = TdExpressive(
        np.random.default_rng(0), epsilon_start=1.0, epsilon_decay=0.5, epsilon_schedule="exponential"
    )
    assert policy.epsilon == 1.0
    policy.act({"step": 0}, BALLS)
    policy.act({"step": 1}, BALLS)
    assert policy.epsilon == pytest.approx(0.25)


def test_the_default_schedule_still_explores_in_the_sessions_last_epochs():
    """Issue 26: linear over the 100 actions of 20 epochs of five (papers/003 line 190)."""
    policy = TdExpressive(np.random.default_rng(0))
    seen = []
    for n in range(100):
        seen.append(policy.epsilon)
        policy.act({"step": n % 5}, BALLS)
    assert seen[80] == pytest.approx(0.2) and seen[95] == pytest.approx(0.05)
    assert all(b < a for a, b in itertools.pairwise(seen))  # after each action, less


def test_the_linear_schedule_reaches_zero_at_its_horizon():
    policy = TdExpressive(np.random.default_rng(0), epsilon_schedule="linear", epsilon_horizon=4)
    seen = []
    for step in range(5):
        seen.append(policy.epsilon)
        policy.act({"step": step}, BALLS)
    assert seen == pytest.approx([1.0, 0.75, 0.5, 0.25, 0.0])


def test_greedy_after_learning_and_frozen_learns_nothing():
    policy = TdExpressive(np.random.default_rng(0), epsilon_start=0.0)
    for step, ball in enumerate(["blue", "red", "red", "green", "purple"]):
        policy.act({"step": step}, BALLS)
        policy.q[step, BALLS.index(ball)] = 1.0
    assert policy.greedy() == ["blue", "red", "red", "green", "purple"]
    policy.q[4] = 0.0
    assert policy.greedy()[4] is None  # a tie: nothing learned there
    frozen = TdExpressive(np.random.default_rng(0), frozen=True)
    frozen.load(policy.state())
    d = frozen.act({"step": 0}, BALLS)
    assert d.option == "blue" and not d.explored
    before = frozen.q.copy()
    info = frozen.learn(d, -1.0, {"step": 1})
    assert info["frozen"] and np.array_equal(frozen.q, before)


def test_state_round_trip_keeps_the_missing_td_errors_missing():
    policy = TdExpressive(np.random.default_rng(0))
    d = policy.act({"step": 3}, BALLS)
    policy.learn(d, 0.3, {"step": 4})
    other = TdExpressive(np.random.default_rng(0))
    other.load(policy.state())
    assert np.array_equal(other.q, policy.q)
    assert other.td[3] == pytest.approx(policy.td[3]) and np.isnan(other.td[0])
    with pytest.raises(PolicyError, match="does not fit"):
        TdExpressive(steps=4).load(policy.state())


def test_bad_observations_and_parameters_are_refused():
    policy = TdExpressive()
    with pytest.raises(PolicyError, match="'step'"):
        policy.act({"step": "one"}, BALLS)
    with pytest.raises(PolicyError, match="at most 1"):
        TdExpressive(epsilon_decay=1.5)
    with pytest.raises(PolicyError, match="finite"):
        d = policy.act({"step": 0}, BALLS)
        policy.learn(d, float("inf"), {"step": 1})


def test_it_is_an_installed_policy_kind():
    assert policy_kinds()["td_expressive"] is TdExpressive
