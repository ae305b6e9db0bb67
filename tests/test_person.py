"""The simulated person's hand: comes to the handover region, reaches for an offered part, takes it."""

from __future__ import annotations

import numpy as np
import pytest

from hrc.scenes.person import PersonBody, PersonParams

REST, REGION = np.array([1.12, 0.2, 0.22]), np.array([0.62, 0.0, 0.30])


def test_the_hand_takes_an_offered_part_and_puts_it_down_later():
    params = PersonParams(reach_speed=0.5, reaction_time_s=0.2, hold_time_s=0.5)
    body, hand, dt = PersonBody(params), REST.copy(), 0.02
    body.expect("block_red", 0.0)
    part_at = REGION + np.array([-0.1, 0.0, 0.03])  # held out 10 cm short of the waiting hand
    events, offered_from = [], 1.5
    for i in range(1, 400):
        t = i * dt
        offered = ("block_red", part_at) if t >= offered_from and body.holding is None else (None, None)
        new, event = body.step(t, dt, hand, REGION, REST, *offered)
        assert np.linalg.norm(new - hand) <= params.reach_speed * dt + 1e-9  # the hand never jumps
        hand = new
        if event:
            events.append((round(t, 2), *event))
        if t < offered_from:
            assert body.state == "expecting"
    assert [e[1:] for e in events] == [("take", "block_red"), ("put_down", "block_red")]
    took_at = events[0][0]
    # it reacts after its reaction time, then reaches the 10 cm at its reach speed
    assert (
        took_at
        >= offered_from + params.reaction_time_s + (0.1 - params.grasp_distance) / params.reach_speed - dt
    )
    assert body.waited_s == pytest.approx(took_at)
    assert np.allclose(hand, REST)


def test_nothing_offered_means_the_hand_waits_in_the_region():
    body, hand = PersonBody(), REST.copy()
    body.expect(None, 0.0)
    for i in range(200):
        hand, event = body.step(i * 0.02, 0.02, hand, REGION, REST, None, None)
        assert event is None
    assert body.state == "expecting" and np.allclose(hand, REGION)
    body.relax()
    for i in range(200):
        hand, _ = body.step(4 + i * 0.02, 0.02, hand, REGION, REST, None, None)
    assert body.state == "rest" and np.allclose(hand, REST)
