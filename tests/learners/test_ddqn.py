"""MRLC's Double-DQN (Eqs. 1-4, Algorithm 1) and the naive Bayes baseline (Eq. 6), by hand."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.policies.ddqn import INTENTIONS, Ddqn, feedback_reward
from hrc.policies.naive_bayes import NaiveBayes
from hrc.policies.nets import Sgd
from hrc.policies.policy import PolicyError
from hrc.policies.store import load_state, save_state


def tiny(**config):
    """One feature (speech), one hidden neuron, two intentions, weights set by hand."""
    d = Ddqn(np.random.default_rng(0), features=["speech"], classes=[7], hidden=1, **config)
    d.act({"speech": 1}, ["a", "b"])
    d.q_eval.weights = [np.array([[1.0]]), np.array([[1.0, 2.0]])]
    d.q_eval.biases = [np.array([0.0]), np.array([0.0, 0.0])]
    d.q_target.weights = [np.array([[1.0]]), np.array([[2.0, 1.0]])]
    d.q_target.biases = [np.array([0.0]), np.array([0.0, 0.0])]
    return d


def test_eq3_double_q_target_by_hand():
    d = tiny(gamma=0.9)
    # s' = [3]: hidden 3; Q(s'; θ) = (3, 6) picks intention b; Q(s'; θ⁻) = (6, 3) values it at 3
    y = d.targets(np.array([10.0]), np.array([[3.0]]), np.array([False]))
    assert y.tolist() == [pytest.approx(10 + 0.9 * 3)]  # 12.7; DQN's max over θ⁻ would be 15.4
    # the end of the collaboration: no bootstrap
    assert d.targets(np.array([-10.0]), np.array([[3.0]]), np.array([True])).tolist() == [-10.0]


def test_eq4_loss_and_its_gradient_step_by_hand():
    d = tiny(gamma=0.9)
    d.optimiser = Sgd(d.q_eval, lr=0.01)
    # s = [2], intention a: Q(s, a; θ) = 2; y' = 12.7; loss = (12.7 - 2)^2 = 114.49
    loss = d.train_batch(
        np.array([[2.0]]), np.array([0]), np.array([10.0]), np.array([[3.0]]), np.array([False])
    )
    assert loss == pytest.approx(114.49)
    # dLoss/dQ_a = -2 * 10.7 = -21.4; dQ_a/dW1[0, 0] = hidden = 2 -> W1[0, 0] = 1 + 0.01 * 42.8
    assert d.q_eval.weights[1][0, 0] == pytest.approx(1.428)
    assert d.q_eval.weights[1][0, 1] == 2.0  # intention b's output is not moved
    # dQ_a/dW0 = W1[0, 0] * s = 2 -> W0 = 1 + 0.01 * 21.4 * 2
    assert d.q_eval.weights[0][0, 0] == pytest.approx(1.428)


def test_q_target_is_replaced_every_replace_iter_learning_steps():
    d = tiny(replace_iter=3, batch_size=1)
    x = np.array([[1.0]])
    before = d.q_target.forward(x).copy()
    for step in (1, 2):
        d.learn(d.act({"speech": 1}, ["a", "b"]), 10.0, {"speech": 2})
        assert np.array_equal(d.q_target.forward(x), before), step  # θ⁻ stays between replacements
    out = d.learn(d.act({"speech": 1}, ["a", "b"]), 10.0, {"speech": 2})
    assert out["replaced"] and out["learn_steps"] == 3
    assert np.array_equal(d.q_target.forward(x), d.q_eval.forward(x))  # θ⁻ <- θ


def test_eq1_greedy_and_algorithm1_exploration():
    d = tiny(epsilon=0.0)
    assert d.act({"speech": 3}, ["a", "b"]).option == "b"  # Q = (3, 6): Eq. 1's argmax
    explorer = Ddqn(np.random.default_rng(1), epsilon=1.0)
    picks = {explorer.act({"speech": 1, "body": 1, "hand": 1}, INTENTIONS).option for _ in range(200)}
    assert picks == set(INTENTIONS)


def test_memory_keeps_the_last_transitions():
    d = Ddqn(np.random.default_rng(0), memory_size=3, batch_size=2)
    for k in range(5):
        d.learn(d.act({"speech": k + 1, "body": 1, "hand": 1}, INTENTIONS), 10.0, None)
    assert d.stored == 5
    assert sorted(d.memory_s[:, 0].tolist()) == [3.0, 4.0, 5.0]  # 1 and 2 made room
    assert d.memory_done.all()


def test_it_learns_a_users_habit():
    """A person who says keyword k for intention k - 1 and gestures at random: after 800 learning
    steps the greedy choice is right on almost every keyword."""
    rng = np.random.default_rng(3)
    d = Ddqn(np.random.default_rng(4), encoding="one_hot")
    for _ in range(800):
        truth = int(rng.integers(6))
        seen = {"speech": truth + 1, "body": int(rng.integers(1, 5)), "hand": int(rng.integers(1, 6))}
        decision = d.act(seen, INTENTIONS)
        d.learn(decision, feedback_reward(0.9 if decision.option == INTENTIONS[truth] else 0.1), None)
    d.config["epsilon"] = 0.0
    right = sum(
        d.act({"speech": t + 1, "body": b, "hand": h}, INTENTIONS).option == INTENTIONS[t]
        for t in range(6)
        for b in range(1, 5)
        for h in range(1, 6)
    )
    assert right / 120 >= 0.9


def test_state_round_trips_through_the_store(tmp_path):
    d = Ddqn(np.random.default_rng(0), batch_size=4)
    for k in range(6):
        d.learn(
            d.act({"speech": 1 + k % 7, "body": 2, "hand": 3}, INTENTIONS),
            10.0,
            {"speech": 1, "body": 1, "hand": 1},
        )
    save_state(tmp_path / "ddqn.npz", d)
    again = Ddqn(np.random.default_rng(9), batch_size=4)
    load_state(tmp_path / "ddqn.npz", again)
    seen = {"speech": 4, "body": 2, "hand": 5}
    assert again.act(seen, INTENTIONS).values == d.act(seen, INTENTIONS).values
    assert again.learn_steps == d.learn_steps == 6 and again.stored == 6


def test_bad_observations_and_configs_are_policy_errors():
    d = Ddqn()
    with pytest.raises(PolicyError, match=r"'body' must be a class number 1\.\.4"):
        d.act({"speech": 1, "body": 9, "hand": 1}, INTENTIONS)
    with pytest.raises(PolicyError, match="'classes'"):
        Ddqn(classes=[7, 4])
    with pytest.raises(PolicyError, match="<= 1"):
        Ddqn(epsilon=1.5)


def test_eq2_feedback_reward():
    assert feedback_reward(0.8) == 10.0  # positive sentiment
    assert feedback_reward(None) == 10.0  # silence is tacit approval
    assert feedback_reward(0.2) == -10.0  # read as -10 (the printed Eq. 2 shows 10 twice)
    assert feedback_reward(0.5) == 10.0  # neutral, as Fig. 7 reads "That is it": approval (issue 26)
    assert feedback_reward(0.5, neutral="negative") == -10.0  # the ablation: not "higher than 0.5"
    assert feedback_reward(0.5000001) == 10.0
    with pytest.raises(PolicyError):
        feedback_reward(1.5)


def test_eq6_naive_bayes_posterior_by_hand():
    nb = NaiveBayes(np.random.default_rng(0), features=["speech"], classes=[2], epsilon=0.0)
    for x, intention in ((1, "A"), (1, "A"), (2, "B")):
        nb.learn(_decision(nb, x, intention), 10.0)
    # P(A) = (2 + 1) / (3 + 2) = 0.6, P(B) = 0.4; P(x=1 | A) = (2 + 1) / (2 + 3) = 0.6,
    # P(x=1 | B) = (0 + 1) / (1 + 3) = 0.25 -> joint 0.36 and 0.1 -> posterior 0.36 / 0.46
    p = nb.posterior({"speech": 1})
    assert p.tolist() == [pytest.approx(0.36 / 0.46), pytest.approx(0.1 / 0.46)]
    assert nb.act({"speech": 1}, ["A", "B"]).option == "A"
    assert nb.learn(_decision(nb, 2, "A"), -10.0) == {"learned": False}  # a rejection counts nothing


def _decision(nb, x, intention):
    from hrc.policies.policy import Decision

    nb._tables(["A", "B"])
    return Decision(intention, ("A", "B"), {"speech": x})


def test_naive_bayes_state_round_trips(tmp_path):
    nb = NaiveBayes(np.random.default_rng(0))
    d = nb.act({"speech": 2, "body": 1, "hand": 3}, INTENTIONS)
    nb.learn(d, 10.0)
    save_state(tmp_path / "nb.npz", nb)
    again = NaiveBayes()
    load_state(tmp_path / "nb.npz", again)
    seen = {"speech": 2, "body": 1, "hand": 3}
    assert again.posterior(seen).tolist() == nb.posterior(seen).tolist()


def test_frozen_learners_are_greedy_and_learn_nothing():
    for cls in (Ddqn, NaiveBayes):
        learner = cls(np.random.default_rng(1), epsilon=1.0)
        seen = {"speech": 4, "body": 2, "hand": 1}
        for _ in range(20):  # learn something first, exploring every time (epsilon 1)
            learner.learn(learner.act(seen, INTENTIONS), 10.0, seen)
        state = learner.state()
        frozen = cls(np.random.default_rng(2), epsilon=1.0, frozen=True)
        frozen.load(state)
        choices = {frozen.act(seen, INTENTIONS).option for _ in range(30)}
        assert len(choices) == 1 and not frozen.act(seen, INTENTIONS).explored  # epsilon ignored
        decision = frozen.act(seen, INTENTIONS)
        for _ in range(5):
            frozen.learn(decision, -10.0, seen)
        for key, value in frozen.state().items():
            np.testing.assert_array_equal(np.asarray(value), np.asarray(state[key]), err_msg=key)
