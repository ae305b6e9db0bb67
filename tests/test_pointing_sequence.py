"""``trees/pointing_sequence.yaml`` (paper 003) run in the ``coloured_balls`` scene: what the robot
shows in each condition, measured from the skills it ran and the face it made."""

from __future__ import annotations

import io
import json

import numpy as np
import pytest

from hrc.orchestrator.cli import main
from hrc.orchestrator.experiments import drive, scene_world
from hrc.orchestrator.hri.participant import PARTICIPANT, open_participant
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.treefile import load_tree
from hrc.scenes.world import MujocoWorld

PERIOD_S = 0.05


def one_epoch(condition: str, td: float | None = None, hold_s: float = 3.0):
    """One epoch in kinematic physics; ``td``: the TD error stored for every step beforehand."""
    tree = load_tree("pointing_sequence")
    log = io.StringIO()
    runner = Runner(
        tree,
        world=scene_world(tree, "kinematic", PERIOD_S),
        blackboard={"condition": condition, "face_hold_s": hold_s},
        provide={PARTICIPANT: open_participant("td_01")},
        log=log,
    )
    results: list[EpisodeResult] = []

    def start() -> None:
        if td is not None:
            run_policies(runner)["pointer"].policy.td[:] = td

    def go_on(result: EpisodeResult) -> bool:
        results.append(result)
        return False

    drive(runner, 0, go_on, start=start)
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    return results[0], events


def actions(result: EpisodeResult) -> list[list[dict]]:
    """The skills of each action (between two joystick readings' starts and ends)."""
    out = []
    for reward in result.record["joystick_rewards"]:
        t0, t1 = reward["t_start"], reward["t_end"]
        out.append([s for s in result.record["skills"] if t0 - 1e-9 <= s["t_start"] <= t1 + 1e-9])
    return out


def onset(skills: list[dict], kind: str) -> float | None:
    starts = [s["t_start"] for s in skills if s["type"] == kind and s.get("target") != "head_rest"]
    return min(starts) if starts else None


def test_the_shipped_tree_is_valid_against_its_scene(capsys):
    assert load_tree("pointing_sequence").scene == "coloured_balls"
    assert main(["validate", "pointing_sequence"]) == 0
    assert "ok" in capsys.readouterr().out


@pytest.fixture(scope="module")
def mechanical():
    return one_epoch("mechanical", td=1.0)  # a stored TD >= 0 changes nothing when mechanical


@pytest.fixture(scope="module")
def certain():
    return one_epoch("transparent", td=0.3)


@pytest.fixture(scope="module")
def uncertain():
    return one_epoch("transparent")  # no TD yet: uncertain


def test_mechanical_never_looks_at_the_ball_and_keeps_a_neutral_face(mechanical):
    result, events = mechanical
    assert result.ok
    for skills in actions(result):
        assert onset(skills, "gaze") is None and onset(skills, "hesitate") is None
        assert [s["type"] for s in skills if s["type"] == "point"] == ["point"]
    assert not [e for e in events if e.get("event") == "face"]


def test_certain_actions_look_at_the_ball_before_the_arm_moves(certain):
    result, events = certain
    assert result.ok
    decisions = [e for e in events if e.get("event") == "decision"]
    assert {d["info"]["movement"] for d in decisions} == {"certain"}
    for skills in actions(result):
        gaze, point = onset(skills, "gaze"), onset(skills, "point")
        assert gaze is not None and point is not None and gaze < point
        assert onset(skills, "hesitate") is None
        looked = next(s for s in skills if s["type"] == "gaze")
        pointed = next(s for s in skills if s["type"] == "point")
        assert looked["target"] == pointed["target"] and looked["gaze_error_deg"] <= 2.0
        assert pointed["ray_miss_m"] < 0.01  # it points at the ball it looked at


def test_uncertain_actions_move_the_arm_first_with_a_face_of_doubt(uncertain):
    result, events = uncertain
    assert result.ok
    faces = [e for e in events if e.get("event") == "face"]
    for skills in actions(result):
        hesitate, gaze, point = onset(skills, "hesitate"), onset(skills, "gaze"), onset(skills, "point")
        assert hesitate is not None and gaze is not None and point is not None
        assert hesitate < gaze < point  # the arm moves before the gaze: not anticipatory
        doubt = [f for f in faces if f["expression"] == "doubt" and abs(f["t"] - hesitate) <= PERIOD_S + 1e-9]
        assert doubt, "a face of doubt as the hesitation begins"
        neutral = [f for f in faces if f["expression"] == "neutral" and hesitate < f["t"] <= gaze + 1e-9]
        assert neutral, "back to neutral for the gaze and the pointing"


def test_the_face_shows_the_td_error_and_returns_to_neutral_after_its_hold(uncertain):
    _, events = uncertain
    rewards = [e for e in events if e.get("event") == "reward"]
    faces = [e for e in events if e.get("event") == "face"]
    assert len(rewards) == 5
    for reward in rewards:
        shown = next(f for f in faces if f["t"] >= reward["t"])
        assert shown["expression"] == reward["face"]
        if shown["expression"] != "neutral":
            back = next(f for f in faces if f["t"] > shown["t"])
            assert back["expression"] == "neutral" and back.get("because") == "held"
            assert back["t"] - shown["t"] == pytest.approx(3.0, abs=PERIOD_S + 1e-9)


def test_the_joystick_is_read_at_100_hz_over_each_action(certain):
    result, _ = certain
    for reward in result.record["joystick_rewards"]:
        duration = reward["t_end"] - reward["t_start"]
        assert len(reward["readings"]) == pytest.approx(duration * 100 + 1, abs=1)
        assert all(-100 <= v <= 100 for v in reward["readings"])
        assert reward["reward"] == pytest.approx(np.mean(reward["readings"]) / 100, abs=1e-5)  # Eq. 10


@pytest.mark.parametrize("expression", ["very_sad", "sad", "neutral", "happy", "very_happy", "doubt"])
def test_the_face_is_drawn_on_the_head(expression):
    world = MujocoWorld("coloured_balls", physics="kinematic")
    world.reset(0)
    assert world.has_face and world.face_expression == "neutral"
    world.show_face(expression)
    world.advance()
    heights = np.array(world.face.mouth_heights())
    corners, middle = (heights[0] + heights[-1]) / 2, heights[2]
    rise = {"very_sad": -0.009, "sad": -0.005, "neutral": 0.0, "happy": 0.005, "very_happy": 0.009}
    if expression == "doubt":
        assert heights[-1] - heights[0] == pytest.approx(0.008, abs=1e-6)  # slanted
    else:
        assert corners - middle == pytest.approx(rise[expression], abs=1e-6)
    # the geoms themselves moved: the rendered face shows it (to a micrometre: the iCub's URDF turns
    # its head by rpy values of 1.5708, not quite pi / 2)
    m = world.model
    mouth = [m.geom(f"head_mouth_{i}").id for i in range(1, 6)]
    drawn = world.data.geom_xpos[mouth][:, 2]
    assert np.allclose(drawn - drawn[2], heights - middle, atol=1e-6)
    world.close()


def test_a_condition_that_is_neither_fails_at_once_saying_so():
    tree = load_tree("pointing_sequence")
    runner = Runner(
        tree,
        world=scene_world(tree, "kinematic", PERIOD_S),
        blackboard={"condition": "mechancal"},
        provide={PARTICIPANT: open_participant("td_01")},
    )
    result = runner.run(episodes=1).episodes[0]
    assert not result.ok and result.sim_time_s == 0.0
    assert "condition is 'mechancal', not in ['mechanical', 'transparent']" in (result.failure_message or "")
