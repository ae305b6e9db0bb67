"""TLPC's DQN from demonstrations (papers/001, Eqs. 3-8), by hand, and what it learns."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.policies.dqfd import Dqfd, encode, huber_loss, margin_loss, n_step_return
from hrc.policies.policy import Decision, PolicyError
from hrc.policies.store import load_state, save_state

PARTS = ["R", "O", "B", "M", "T"]


def test_eq3_to_5_robot_and_romot_by_hand():
    # Eq. 3-4: RO as a (LT x NA) matrix, LT = 5, NA = 5 parts R O B M T
    assert encode(["R", "O"], PARTS, 5).tolist() == [
        [1, 0, 0, 0, 0],
        [0, 1, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
        [0, 0, 0, 0, 0],
    ]
    d = Dqfd(np.random.default_rng(0), max_length=5, n_step=2, gamma=0.5)
    assert d.demonstrate(list("ROBOT"), PARTS) == 5 and d.demonstrate(list("ROMOT"), PARTS) == 5
    # Eq. 5: tau_2 of ROBOT = {sigma(RO), v(B), r, sigma(ROB), d = False}
    s, a, r, s1, done, ret, sn, done_n, k = d.beta[2]
    assert s.reshape(5, 5).tolist() == encode(list("RO"), PARTS, 5).tolist()
    assert (a, r, done) == (PARTS.index("B"), 1.0, False)
    assert s1.reshape(5, 5).tolist() == encode(list("ROB"), PARTS, 5).tolist()
    # its 2-step return: r + 0.5 r, bootstrapped from ROBO
    assert (ret, k, done_n) == (1.5, 2, False) and sn.reshape(5, 5)[3].tolist() == [0, 1, 0, 0, 0]
    # the last transition ends the ordering: d is set, the n-step return is cut at the end
    assert d.beta[4][4] is True and d.beta[4][5] == 1.0 and d.beta[4][8] == 1
    assert d.beta[7][1] == PARTS.index("M")  # ROMOT's third part
    with pytest.raises(PolicyError, match="not an option"):
        d.demonstrate(list("RAT"), PARTS)


def test_eq7_huber_on_both_sides_of_delta():
    loss, grad = huber_loss(np.array([0.5]), np.array([0.0]), 1.0)  # |0.5| <= 1: 0.5 * 0.25
    assert loss == 0.125 and grad.tolist() == [0.5]
    loss, grad = huber_loss(np.array([-3.0]), np.array([0.0]), 1.0)  # |3| > 1: 1 * 3 - 0.5
    assert loss == 2.5 and grad.tolist() == [-1.0]
    loss, _ = huber_loss(np.array([2.0]), np.array([0.0]), 2.0)  # at delta: both pieces agree (2)
    assert loss == 2.0


def test_eq8_margin_loss_by_hand():
    q = np.array([1.0, 2.0, 0.5])
    assert margin_loss(q, 0, 0.8) == pytest.approx(1.8)  # max(1, 2 + 0.8, 0.5 + 0.8) - 1
    assert margin_loss(q, 1, 0.8) == 0.0  # the expert's action is ahead by more than the margin
    assert margin_loss(np.array([1.0, 0.5]), 0, 0.8) == pytest.approx(0.3)  # 0.5 + 0.8 - 1


def test_the_n_step_return():
    assert n_step_return([1.0, -1.0, 1.0], 0.9) == pytest.approx(1 - 0.9 + 0.81)


def pretrained(seed: int = 0) -> Dqfd:
    d = Dqfd(np.random.default_rng(seed), max_length=6, retrain_steps=30)
    d.demonstrate(list("ROBOT"), PARTS)
    d.demonstrate(list("ROMOT"), PARTS)
    d.simulate()
    d.pretrain(600)
    return d


def test_pretrained_on_demonstrations_it_predicts_each_next_part():
    d = pretrained()
    for prefix, expected in (("", {"R"}), ("R", {"O"}), ("RO", {"B", "M"}), ("ROB", {"O"}), ("ROBO", {"T"})):
        assert d.act({"sequence": list(prefix)}, PARTS).option in expected, prefix


def test_rejections_teach_it_the_other_branch():
    d = pretrained(1)
    first = d.act({"sequence": list("RO")}, PARTS).option
    other = "M" if first == "B" else "B"
    for _ in range(10):
        decision = d.act({"sequence": list("RO")}, PARTS)
        if decision.option == other:
            break
        d.learn(decision, -1.0, {"sequence": list("RO")})  # rejected: put back, the state stays
    assert d.act({"sequence": list("RO")}, PARTS).option == other


def test_state_round_trips_through_the_store(tmp_path):
    d = pretrained()
    d.learn(d.act({"sequence": ["R"]}, PARTS), 1.0, {"sequence": ["R", "O"]})
    save_state(tmp_path / "dqfd.npz", d)
    again = Dqfd(np.random.default_rng(5), max_length=6)
    load_state(tmp_path / "dqfd.npz", again)
    for prefix in ("", "RO", "ROM"):
        obs = {"sequence": list(prefix)}
        assert again.act(obs, PARTS).values == d.act(obs, PARTS).values
    assert len(again.beta) == len(d.beta) and len(again.own) == len(d.own) and again.demos == d.demos


def test_the_state_machine_baseline_follows_the_demonstrations_and_learns_nothing():
    from hrc.policies.state_machine import StateMachine

    sm = StateMachine()
    sm.demonstrate(list("ROBOT"), PARTS)
    sm.demonstrate(list("ROMOT"), PARTS)
    at = {"sequence": list("RO")}
    first = sm.act(at, PARTS)
    assert first.option == "B"  # ROBOT was demonstrated first
    sm.learn(first, -1.0, at)  # rejected: the next demonstration that matches
    assert sm.act(at, PARTS).option == "M"
    assert sm.act({"sequence": list("ROM")}, PARTS).option == "O"
    # back at RO in a later collaboration: the same order as before, nothing was learned
    assert sm.act({"sequence": ["R"]}, PARTS).option == "O"
    assert sm.act(at, PARTS).option == "B"
    # a sequence it was never shown: the first part not used yet
    assert sm.act({"sequence": ["T"]}, PARTS).option == "R"


def test_it_fetches_only_available_parts_and_not_one_rejected_here_already():
    d = pretrained(2)
    at = {"sequence": list("RO")}
    first = d.act(at, PARTS)
    d.learn(first, -1.0, at)  # rejected, the state stays: not fetched again here
    second = d.act(at, PARTS)
    assert second.option != first.option
    d.learn(second, -1.0, at)
    left = [p for p in PARTS if p not in (first.option, second.option)]
    assert d.act(at, PARTS).option in left
    # a new state forgets what was rejected at RO
    assert d.act({"sequence": list("ROB")}, PARTS).option == "O"
    # only the parts the scene still has: T is the one left here
    assert d.act({"sequence": list("ROB"), "available": ["T"]}, PARTS).option == "T"
    with pytest.raises(PolicyError, match="available"):
        d.act({"sequence": [], "available": "T"}, PARTS)


def test_frozen_it_learns_nothing_but_still_moves_on_after_a_rejection():
    d = pretrained(3)
    d.config["frozen"] = True
    at = {"sequence": list("RO")}
    before = d.act(at, PARTS)
    steps = d.learn_steps
    assert d.learn(before, -1.0, at) == {"frozen": True} and d.learn_steps == steps
    assert d.act(at, PARTS).option != before.option


def test_the_state_machine_goes_through_the_other_parts_once_its_transitions_are_rejected():
    from hrc.policies.state_machine import StateMachine

    sm = StateMachine()
    sm.demonstrate(list("BOAT"), [*PARTS, "A"])
    at = {"sequence": ["B"], "available": ["R", "O", "M", "A"]}
    seen = []
    for _ in range(4):
        decision = sm.act(at, [*PARTS, "A"])
        seen.append(decision.option)
        sm.learn(decision, -1.0, at)
    assert seen == ["O", "R", "M", "A"]  # the demonstrated O, then the parts left in order
    assert sm.demonstrations() == 1 and sm.simulate() == 0 and sm.pretrain(10) == []


def test_online_the_demonstrations_can_be_only_a_starting_point():
    d = Dqfd(np.random.default_rng(4), max_length=6, retrain_steps=3, online_demo_fraction=0.0)
    d.demonstrate(list("ROBOT"), PARTS)
    d.simulate()
    d.pretrain(5)
    shares = []
    original = d.train_step
    d.train_step = lambda share=None: shares.append(share) or original(share)  # type: ignore[method-assign]
    d.learn(d.act({"sequence": ["R"]}, PARTS), 1.0, {"sequence": ["R", "O"]})
    assert shares == [0.0, 0.0, 0.0]
    with pytest.raises(PolicyError, match="online_demo_fraction"):
        Dqfd(online_demo_fraction=1.5)


def test_the_robots_own_transitions_carry_their_n_step_returns_by_hand():
    """n = 3, gamma = 0.5, a weight of 1: reject B at the empty row (-1), accept A (+1), then B
    (+1), then C ends it (+1). Each transition's return is along the collaboration, cut at n and
    at its end: -1 + 0.5 + 0.25 = -0.25 (bootstrapped from AB), 1 + 0.5 + 0.25 = 1.75, 1.5, 1."""
    parts = ["A", "B", "C"]
    d = Dqfd(
        np.random.default_rng(0), max_length=4, n_step=3, gamma=0.5, physical_weight=1.0, retrain_steps=0
    )
    d.demonstrate(parts, parts)
    steps = [
        ([], "B", -1.0, []),
        ([], "A", 1.0, ["A"]),
        (["A"], "B", 1.0, ["A", "B"]),
        (["A", "B"], "C", 1.0, None),
    ]
    for before, part, reward, after in steps:
        decision = Decision(part, tuple(parts), {"sequence": before}, {}, False)
        d.learn(decision, reward, None if after is None else {"sequence": after})
    assert [(t[1], t[2]) for t in d.own] == [(1, -1.0), (0, 1.0), (1, 1.0), (2, 1.0)]
    assert [t[5] for t in d.own] == pytest.approx([-0.25, 1.75, 1.5, 1.0])
    assert [t[8] for t in d.own] == [3, 3, 2, 1]
    assert [t[7] for t in d.own] == [False, True, True, True]  # the first bootstraps from AB
    assert np.array_equal(d.own[0][6], d._flat(["A", "B"]))
    # A new collaboration (another state than the last led to) starts a new return:
    d.learn(Decision("A", tuple(parts), {"sequence": []}, {}, False), 1.0, {"sequence": ["A"]})
    assert d.own[-1][8] == 1 and d.own[3][8] == 1
    # The ablation, 1-step only, as before issue 26:
    old = Dqfd(np.random.default_rng(0), max_length=4, n_step=3, own_n_step=False, retrain_steps=0)
    old.demonstrate(parts, parts)
    for before, part, reward, after in steps:
        old.learn(Decision(part, tuple(parts), {"sequence": before}, {}, False), reward,
                  None if after is None else {"sequence": after})  # fmt: skip
    assert [t[8] for t in old.own] == [1, 1, 1, 1] and [t[5] for t in old.own] == [-2.0, 2.0, 2.0, 2.0]
