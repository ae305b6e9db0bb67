"""The ERAO birdhouse tree: the person asks for parts, nested choose nodes adapt the handover, the
person's emotion is the reward of both layers, and what was learned is kept per participant."""

from __future__ import annotations

import io
import json

import pytest

from hrc.orchestrator import load_tree, run
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.runner import Runner
from hrc.scenes.world import MujocoWorld

PARTS = ["base", "front_panel", "back_panel", "left_panel", "right_panel", "roof_left", "roof_right", "perch"]


@pytest.fixture(scope="module")
def kinematic_run():
    world, log = MujocoWorld("birdhouse", physics="kinematic"), io.StringIO()
    return run(load_tree("birdhouse_handover"), world=world, episodes=2, seed=0, log=log), world, log


def test_every_part_ends_with_the_person(kinematic_run):
    result, world, _ = kinematic_run
    assert result.ok, [e.outcomes for e in result.episodes]
    for episode in result.episodes:
        assert sorted(episode.blackboard["done"]) == sorted(PARTS)
        assert len(episode.record["emotions"]) == len(PARTS)
    assert world.min_limit_margin >= 0.0


def test_both_layers_decide_and_learn_from_each_emotion(kinematic_run):
    result, _, _ = kinematic_run
    policies = result.episodes[0].record["policies"]
    assert policies["adjustment"]["decisions"] == len(PARTS) and policies["adjustment"]["rewards"] == len(
        PARTS
    )
    low = sum(
        policies[name]["decisions"]
        for name in ("movement_speed", "drop_off_distance", "reaction_time", "success_rate")
    )
    assert low == len(PARTS)  # one sub-action per request, under the type the high layer chose


def test_a_wrong_part_is_refused_and_the_right_one_fetched(kinematic_run):
    result, _, _ = kinematic_run
    skills = [s for e in result.episodes for s in e.record["skills"]]
    rejected = [s for s in skills if s["type"] == "handover" and s["reason"] == "rejected"]
    assert rejected, "the seeded run fetches a wrong part at least once"
    for refusal in rejected:
        assert refusal["part"] != refusal["requested"] and refusal["right_part"] is False
    returns = [s for s in skills if s["type"] == "place" and s["place"] == "start"]
    assert len(returns) == len(rejected)


def test_the_learned_tables_are_kept_per_participant(tmp_path):
    world = MujocoWorld("birdhouse", physics="kinematic")
    tree = load_tree("birdhouse_handover")
    Runner(tree, world=world, profile_dir=tmp_path / "cautious").run(episodes=1, seed=1)
    saved = sorted(p.name for p in (tmp_path / "cautious").iterdir() if p.name != ".hrc-lock")
    assert saved == [
        f"{n}.npz"
        for n in sorted(
            ["adjustment", "drop_off_distance", "movement_speed", "reaction_time", "success_rate"]
        )
    ]
    from hrc.policies.erao import EraoLayer
    from hrc.policies.store import load_state

    first = EraoLayer(layer="high")
    load_state(tmp_path / "cautious" / "adjustment.npz", first)
    runner = Runner(tree, world=world, profile_dir=tmp_path / "cautious")
    runner.run(episodes=1, seed=2)
    after = run_policies(runner)["adjustment"].policy.state()
    # the second run started from the first one's table and went on learning
    assert after["steps"] == first.state()["steps"] + len(PARTS)
    assert after["choices"].sum() == first.state()["choices"].sum() + len(PARTS)


def test_the_next_birdhouse_starts_with_the_settings_and_mood_the_last_one_ended_with(kinematic_run):
    result, _, log = kinematic_run
    first, second = result.episodes
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    start = [i for i, e in enumerate(events) if e["event"] == "episode_start"][1]
    decision = next(e for e in events[start:] if e["event"] == "decision" and e["policy"] == "adjustment")
    assert decision["observation"]["emotion"] == first.blackboard["emotion"]  # the mood carried
    handover = next(s for s in second.record["skills"] if s["type"] == "handover")
    if decision["option"] != "movement_speed":  # what the first request did not change is carried
        assert handover["speed"] == first.blackboard["speed"]
    if decision["option"] != "drop_off_distance":
        assert handover["drop_off_distance"] == first.blackboard["drop_off"]
