"""choose and reward: a policy picks the branch, a reward reaches its decision, states persist."""

from __future__ import annotations

import io
import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import pytest
from conftest import errors_of

from hrc.errors import FileError
from hrc.orchestrator import Registry, load_tree_text, run
from hrc.orchestrator.runner import Runner
from hrc.policies.baselines import Fixed
from hrc.policies.policy import Decision, Param, Policy
from hrc.policies.store import PolicyStateError, load_state, save_state

TREE = """\
version: 1
name: learn
blackboard: {mood: calm, score: 1.0}
policies:
  pick_branch: {kind: fixed, option: right}
root:
  sequence:
    - choose:
        policy: pick_branch
        observe: {mood: "{mood}"}
        decision: chosen
        children:
          - set: {name: left, key: went, value: left}
          - set: {name: right, key: went, value: right}
    - reward: {value: "{score}"}
"""


def test_choose_runs_only_the_chosen_branch_and_reward_reaches_its_decision():
    log = io.StringIO()
    result = run(load_tree_text(TREE), log=log)
    episode = result.episodes[0]
    assert result.ok and episode.blackboard["went"] == "right" and episode.blackboard["chosen"] == "right"
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    decision = next(e for e in events if e["event"] == "decision")
    assert decision["policy"] == "pick_branch" and decision["option"] == "right"
    assert decision["options"] == ["left", "right"] and decision["observation"] == {"mood": "calm"}
    reward = next(e for e in events if e["event"] == "reward")
    assert (
        reward["reward"] == 1.0
        and reward["option"] == "right"
        and reward["decision_path"] == "/sequence/choose"
    )
    assert episode.record["policies"] == {
        "pick_branch": {"decisions": 1, "rewards": 1, "reward_sum": 1.0, "reward_mean": 1.0}
    }


def test_choose_validation():
    broken = TREE.replace("policy: pick_branch", "policy: pick_brunch").replace("name: left", "name: right")
    found = errors_of(broken)
    assert any("no policy 'pick_brunch' is declared\n  hint: did you mean 'pick_branch'?" in f for f in found)
    assert any("two branches of 'choose' are both called 'right'" in f for f in found)
    found = errors_of(TREE.replace("{kind: fixed, option: right}", "{kind: fixd, optoin: right}"))
    assert any("unknown policy kind 'fixd'\n  hint: did you mean 'fixed'?" in f for f in found)
    found = errors_of(TREE.replace("{kind: fixed, option: right}", "{kind: fixed, optoin: right}"))
    assert any(
        "unknown parameter 'optoin' of policy kind 'fixed'\n  hint: did you mean 'option'?" in f
        for f in found
    )
    found = errors_of(TREE.replace('observe: {mood: "{mood}"}', 'observe: {mood: "{mod}"}'))
    assert any("key 'mod' is read here but nothing in the tree gives it a value" in f for f in found)


class Counter(Policy):
    """Chooses by a running count, to see learning carry over episodes and through saved files."""

    kind = "counter"
    params = (Param("step", float, 1.0, "added per reward"),)

    def __init__(self, rng=None, **config):
        super().__init__(rng, **config)
        self.total = np.zeros(2)

    def act(self, observation: Mapping[str, Any], options):
        return Decision(options[int(self.total[0]) % len(options)], tuple(options), dict(observation))

    def learn(self, decision, reward, next_observation=None):
        self.total[0] += reward * self.config["step"]
        return {"total": float(self.total[0])}

    def state(self):
        return {"total": self.total, "note": "plain values travel too"}

    def load(self, state):
        if state["total"].shape != (2,):
            raise ValueError("total must have 2 entries")
        self.total = np.array(state["total"])


@pytest.fixture
def with_counter(monkeypatch):
    import hrc.policies.registry as registry

    kinds = {**registry.policy_kinds(), "counter": Counter}
    monkeypatch.setattr(registry, "_cache", kinds)
    return Registry.default()


def test_learning_carries_over_episodes_and_survives_in_a_profile(with_counter, tmp_path):
    tree = load_tree_text(TREE.replace("{kind: fixed, option: right}", "{kind: counter, step: 1.0}"))
    first = Runner(tree, profile_dir=tmp_path).run(episodes=3, seed=0)
    went = [e.blackboard["went"] for e in first.episodes]
    assert went == ["left", "right", "left"]  # the count goes up by one reward per episode
    assert (tmp_path / "pick_branch.npz").exists()
    again = Runner(tree, profile_dir=tmp_path).run(episodes=1, seed=0)
    assert again.episodes[0].blackboard["went"] == "right"  # picked up at a total of 3


def test_a_crash_mid_save_leaves_the_previous_file(tmp_path, monkeypatch):
    policy = Counter()
    policy.total[:] = (4.0, 2.0)
    path = tmp_path / "p.npz"
    save_state(path, policy)
    before = path.read_bytes()
    policy.total[:] = (9.0, 9.0)

    def crash(*args, **kwargs):
        raise OSError("disk pulled out")

    monkeypatch.setattr("hrc.files.os.replace", crash)
    with pytest.raises(FileError, match="disk pulled out"):
        save_state(path, policy)
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["p.npz"]  # no temporary file left
    restored = Counter()
    load_state(path, restored)
    assert restored.total.tolist() == [4.0, 2.0]


def test_corrupt_or_mismatched_states_are_clear_errors(tmp_path):
    path = tmp_path / "p.npz"
    path.write_bytes(b"not a zip file")
    with pytest.raises(PolicyStateError, match="not a readable policy state"):
        load_state(path, Counter())
    save_state(path, Counter())
    with pytest.raises(PolicyStateError, match="holds a 'counter' policy, not 'fixed'"):
        load_state(path, Fixed())
    assert path.exists()  # never overwritten by a failed load


def test_a_bad_profile_stops_the_run_before_it_starts(with_counter, tmp_path, capsys):
    from hrc.orchestrator.cli import main

    tree = tmp_path / "t.yaml"
    tree.write_text(TREE.replace("{kind: fixed, option: right}", "{kind: counter}"))
    (tmp_path / "profile").mkdir()
    (tmp_path / "profile" / "pick_branch.npz").write_bytes(b"garbage")
    code = main(["run", str(tree), "--profile-dir", str(tmp_path / "profile")])
    assert code == 2
    assert "pick_branch.npz: not a readable policy state" in capsys.readouterr().err
    assert (tmp_path / "profile" / "pick_branch.npz").read_bytes() == b"garbage"


def test_hrc_list_shows_policy_kinds(capsys):
    from hrc.orchestrator.cli import main

    assert main(["list", "--json"]) == 0
    kinds = {k["kind"]: k for k in json.loads(capsys.readouterr().out)["policy_kinds"]}
    assert {"fixed", "uniform"} <= set(kinds)
    assert kinds["fixed"]["params"][0]["name"] == "option"
