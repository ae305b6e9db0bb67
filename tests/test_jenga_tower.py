"""trees/jenga_tower.yaml (MRLC, paper 004): the tower is built together until it is complete,
a ``choose`` picks the intention branch from what the robot perceives, the branch runs the
robot's share of the motions (Motion_robot = Motion - Motion_user), the person does theirs, and
every decision is rewarded once its next state is perceived — the last one as terminal."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import pytest

from hrc.orchestrator import Runner
from hrc.orchestrator.hri.mrlc_participant import MrlcParticipant, read_profile
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import PoliciesSection, PolicySpec, policy_specs
from hrc.orchestrator.treefile import load_tree
from hrc.policies import registry
from hrc.policies.policy import Decision, Param, Policy
from hrc.policies.registry import policy_kinds
from hrc.scenes.world import MujocoWorld
from hrc.skills.tower import TowerLayout, tower_blocks
from hrc.source import load_yaml_text

pytestmark = pytest.mark.filterwarnings("ignore::DeprecationWarning")

#: Table 1's category of each intention's sentence, for a person who always says it.
SAYS = {
    "stop": "stop",
    "give_block": "hand me the block",
    "pick_block": "take a block",
    "take_from_user": "take the block",
    "put_aside": "put the block aside",
    "put_on_tower": "put the block on the tower",
}
CLASS = {"stop": 1, "give_block": 4, "pick_block": 2, "take_from_user": 5, "put_aside": 6, "put_on_tower": 3}


def person(weights: Mapping[str, float]) -> MrlcParticipant:
    """A person who says exactly what they mean and whose gestures are read without error."""
    when = {
        "give_block": "{robot_holding: false, person_holding: false}",
        "pick_block": "{robot_holding: false, person_holding: false}",
        "take_from_user": "{robot_holding: false, person_holding: false}",
        "put_aside": "{robot_holding: true}",
        "put_on_tower": "{robot_holding: true}",
    }
    lines = ["model: mrlc", "name: plain", "intentions:"]
    for name, w in weights.items():
        lines.append(f"  {name}: {{weight: {w}" + (f", when: {when[name]}" if name in when else "") + "}")
    lines.append("habits:")
    for name in weights:
        lines.append(f'  {name}: {{say: {{"{SAYS[name]}": 1.0}}, body: {{0: 1.0}}, hand: {{0: 1.0}}}}')
    lines += [
        "recognition: {body: {accuracy: 1.0}, hand: {accuracy: 1.0}}",
        "feedback: {silent_when_right: 0.0, silent_when_wrong: 0.0,",
        '           positive: ["good job"], negative: ["no, that is wrong"]}',
    ]
    doc = load_yaml_text("\n".join(lines) + "\n", "plain.yaml")
    return MrlcParticipant(read_profile(doc, "plain.yaml"))


class BySpeech(Policy):
    """Reads the intention off the speech class (a stand-in for a learner that got it right), and
    keeps every learning call it is given."""

    kind = "by_speech"
    params = (Param("table", dict, {}, "speech class -> intention"),)
    calls: ClassVar[list[tuple[str, float, Any]]] = []

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        option = self.config["table"].get(observation["speech"], options[0])
        return Decision(option=option, options=tuple(options), observation=dict(observation))

    def learn(self, decision: Decision, reward: float, next_observation: Any = None) -> dict[str, Any]:
        BySpeech.calls.append((decision.option, reward, next_observation))
        return {}


@pytest.fixture
def by_speech(monkeypatch):
    monkeypatch.setattr(registry, "_cache", dict(policy_kinds()))
    registry.register(BySpeech)
    BySpeech.calls = []
    tree = load_tree("jenga_tower")
    spec = policy_specs(tree)[POLICY]
    table = {v: k for k, v in CLASS.items()}
    return PoliciesSection.replaced(
        tree, {POLICY: PolicySpec(POLICY, "by_speech", spec.loc, spec.kind_loc, {"table": table})}
    )


POLICY = "intent"


def build(tree, who: MrlcParticipant, physics: str = "kinematic", episodes: int = 1):
    world = MujocoWorld("jenga", physics=physics)
    runner = Runner(tree, world=world, provide={PARTICIPANT: who}, time_limit_s=1200.0)
    return world, runner.run(episodes=episodes, seed=3)


def test_the_shipped_tree_declares_the_ddqn_and_the_paper_databases():
    tree = load_tree("jenga_tower")
    assert policy_specs(tree)[POLICY].kind == "ddqn"
    assert tree.blackboard["keywords"] == {
        "stop": 1, "take a block": 2, "put the block on": 3, "hand me the block": 4,
        "take the block": 5, "put the block aside": 6, "there is your block": 7,
    }  # fmt: skip


def test_understood_every_time_robot_and_person_complete_the_tower(by_speech):
    who = person({"give_block": 1, "pick_block": 1, "take_from_user": 1, "put_on_tower": 1})
    world, result = build(by_speech, who)
    episode = result.episodes[0]
    assert result.ok, (episode.outcomes, episode.error)
    layout = TowerLayout(world.site_pos("place_tower"))
    placed = episode.record["feedback"]
    assert all(r["right"] for r in placed) and all(r["reward"] == 10.0 for r in placed)
    # all twelve blocks in their slots: three per layer, each layer turned, 1.5 cm apart
    on_tower = sorted(world.parts, key=lambda p: world.part_pos(p)[2])
    assert len(on_tower) == 12
    for n in range(12):
        centre, _ = layout.slot(n)
        assert min(np.linalg.norm(world.part_pos(p) - centre) for p in world.parts) < 0.003, n
    assert not any(world.in_gripper(p) or world.in_person_hand(p) for p in world.parts)
    meant = [r["meant"] for r in placed]
    assert {"give_block", "pick_block", "take_from_user", "put_on_tower"} <= set(meant)
    # every decision was rewarded with the next perceived state; the last one as terminal
    assert len(BySpeech.calls) == len(placed)
    assert all(nxt is not None for _, _, nxt in BySpeech.calls[:-1]) and BySpeech.calls[-1][2] is None


def test_the_person_picks_the_block_up_first_so_the_robot_only_takes_it(by_speech, tmp_path):
    who = person({"take_from_user": 1, "put_on_tower": 1})
    log = tmp_path / "events.jsonl"
    world = MujocoWorld("jenga", physics="kinematic")
    with log.open("w") as stream:
        result = Runner(
            by_speech, world=world, provide={PARTICIPANT: who}, log=stream, time_limit_s=1200.0
        ).run(episodes=1, seed=1)
    assert result.ok
    import json

    events = [json.loads(line) for line in log.read_text().splitlines()]
    assigned = [e for e in events if e["event"] == "assign"]
    takes = [e for e in assigned if e["intention"] == "take_from_user"]
    assert takes and all(e["motions"] == ["robot takes the block from the user's hand"] for e in takes)
    fetched = [e for e in events if e["event"] == "person" and e.get("action") == "fetch"]
    assert len(fetched) == len(takes)  # Motion_user: the person picked each of them up themselves


def test_a_misunderstood_person_is_never_rewarded_and_builds_the_tower_alone(monkeypatch):
    # a robot that always hands a block over, to a person who only ever asks the robot to pick one
    monkeypatch.setattr(registry, "_cache", dict(policy_kinds()))
    tree = load_tree("jenga_tower")
    spec = policy_specs(tree)[POLICY]
    always = PoliciesSection.replaced(
        tree, {POLICY: PolicySpec(POLICY, "fixed", spec.loc, spec.kind_loc, {"option": "give_block"})}
    )
    world, result = build(always, person({"pick_block": 1, "put_on_tower": 1}))
    episode = result.episodes[0]
    rounds = episode.record["feedback"]
    assert all(not r["right"] and r["reward"] == -10.0 for r in rounds)
    # the person put each block they were handed on the tower themselves: it still got built
    assert result.ok and len(rounds) == 12
    on_tower = tower_blocks(world, TowerLayout(world.site_pos("place_tower")))
    assert sorted(on_tower) == list(range(12))


# -- Table 2 through the shipped tree's own branches ---------------------------------------------
SETUP = {  # what the world is like when the intention comes
    "stop": "    - force_success:\n        child:\n          timeout:\n            seconds: 0.4\n"
    "            child: {move_to: {target: place_aside, speed: 1.0}}\n",
    "give_block": "",
    "pick_block": "",
    "take_from_user": "    - person_fetch: {part: jenga_12}\n",
    "put_aside": "    - pick: {part: jenga_1}\n",
    "put_on_tower": "    - pick: {part: jenga_1}\n    - stack: {part: jenga_1}\n"
    "    - pick: {part: jenga_2}\n",
}


@pytest.fixture(scope="module")
def dynamic():
    return MujocoWorld("jenga", physics="dynamic")


@pytest.mark.parametrize("intention", list(SETUP))
def test_each_branch_of_the_shipped_tree_does_what_table_2_says_with_physics(dynamic, intention):
    from hrc.orchestrator import load_tree_text, run

    shipped = (Path(load_tree("jenga_tower").file)).read_text()
    head = shipped[: shipped.index("\nroot:\n")]
    text = f"{head}\nroot:\n  sequence:\n{SETUP[intention]}    - intention: {{intention: {intention}}}\n"
    w = dynamic
    result = run(load_tree_text(text), world=w)
    episode = result.episodes[0]
    assert result.ok, (episode.outcomes, episode.error)
    assert w.min_limit_margin >= 0.0
    gripped = [p for p in w.parts if w.in_gripper(p)]
    in_hand = [p for p in w.parts if w.in_person_hand(p)]
    layout = TowerLayout(w.site_pos("place_tower"))
    if intention == "stop":  # braked to rest from a moving arm, nothing picked up
        assert np.abs(w.data.qvel[w.scene.robot.arm_qvel]).max() < 0.01 and gripped == in_hand == []
        (stop,) = [s for s in episode.record["skills"] if s["type"] == "stop"]
        assert stop["from_speed_rad_s"] > 0.3
    elif intention == "give_block":  # the first block of the pile is in the person's hand
        assert in_hand == ["jenga_1"] and gripped == []
    elif intention == "pick_block":
        assert gripped == ["jenga_1"] and w.part_pos("jenga_1")[2] > 0.1
    elif intention == "take_from_user":  # the block they held out is in the gripper
        assert gripped == ["jenga_12"] and in_hand == []
    elif intention == "put_aside":
        assert gripped == [] and w.on_place("jenga_1", "place_aside", tolerance=0.01)
    else:  # beside the first block, on the tower that still stands
        assert gripped == []
        for n, block in enumerate(("jenga_1", "jenga_2")):
            centre, _ = layout.slot(n)
            assert np.linalg.norm(w.part_pos(block) - centre) < 0.004, block
    motions = [e["type"] for e in episode.record.get("skills", [])]
    expected = {
        "stop": "stop", "give_block": "handover", "pick_block": "pick", "take_from_user": "receive",
        "put_aside": "place", "put_on_tower": "stack",
    }[intention]  # fmt: skip
    if intention in ("put_aside", "put_on_tower"):  # then out of the person's way, home
        assert motions[-2:] == [expected, "go_home"], motions
        assert np.abs(w.robot_q() - w.robot.home).max() < 0.01
    else:
        assert motions[-1] == expected, motions
