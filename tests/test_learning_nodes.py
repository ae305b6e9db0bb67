"""choose and reward: a policy picks the branch, a reward reaches its decision, states persist."""

from __future__ import annotations

import io
import json
from collections.abc import Mapping
from typing import Any

import numpy as np
import pytest
from conftest import errors_of

from hrc.errors import FileError, PolicyError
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


# -- a learner that raises (docs/policies.md, "When a learner raises") ----------------------------

REFUSING = """\
version: 1
name: refuse
policies:
  p: {kind: no_negatives, option: a}
root:
  sequence:
    - choose: {policy: p, children: [always_success: {name: a}, always_success: {name: b}]}
    - reward: {policies: [p], value: -1}
"""


class NoNegatives(Fixed):
    """Refuses a negative reward: bad data for this learner, a PolicyError."""

    kind = "no_negatives"

    def learn(self, decision, reward, next_observation=None):
        if reward < 0:
            raise PolicyError(f"reward must be >= 0, got {reward}")
        return {}


class Buggy(Fixed):
    """A learner with a bug in act."""

    kind = "buggy"

    def act(self, observation, options):
        raise ValueError("a bug in act")


class Interrupted(Fixed):
    """Ctrl-C while it learns."""

    kind = "interrupted"

    def learn(self, decision, reward, next_observation=None):
        raise KeyboardInterrupt


@pytest.fixture
def with_raising_learners(monkeypatch):
    import hrc.policies.registry as registry

    kinds = {
        **registry.policy_kinds(),
        "no_negatives": NoNegatives,
        "buggy": Buggy,
        "interrupted": Interrupted,
    }
    monkeypatch.setattr(registry, "_cache", kinds)


def test_a_policy_error_in_learn_fails_the_episode_at_the_reward_node_and_stops_the_run_with_2(
    with_raising_learners,
):
    log = io.StringIO()
    result = run(load_tree_text(REFUSING), episodes=3, log=log)
    (episode,) = result.episodes  # the run stopped after that episode
    assert (episode.status, episode.stop_reason) == ("FAILURE", "error")
    assert episode.error == "PolicyError: reward must be >= 0, got -1.0 (in node /sequence/reward)"
    message = "policy 'p' (no_negatives) refused the reward -1.0: reward must be >= 0, got -1.0"
    assert (episode.failed_node, episode.failure_reason, episode.failure_message) == (
        "/sequence/reward",
        "policy_error",
        message,
    )
    assert episode.outcomes["reward"]["reasons"] == {"policy_error": 1}
    assert result.exit_code == 2 and result.policy_error == f"/sequence/reward: {message}"
    report = result.report()
    assert report["summary"]["policy_error"] == result.policy_error
    assert report["episodes"][0]["failure"] == {
        "node": "/sequence/reward",
        "reason": "policy_error",
        "message": message,
    }
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    failed = [e for e in events if e["event"] == "status" and e["to"] == "FAILURE"]
    assert [(e["path"], e["reason"]) for e in failed] == [("/sequence/reward", "policy_error")]
    assert events[-1]["event"] == "episode_end" and events[-1]["error"] == episode.error


def test_hrc_run_exits_2_on_a_policy_error_names_the_node_and_writes_the_report(
    with_raising_learners, tmp_path, capsys
):
    from hrc.orchestrator.cli import main

    tree, report = tmp_path / "t.yaml", tmp_path / "r.json"
    tree.write_text(REFUSING)
    code = main(["run", str(tree), "--episodes", "3", "--report", str(report)])
    out, err = capsys.readouterr()
    assert code == 2, err
    assert "error: PolicyError: reward must be >= 0, got -1.0 (in node /sequence/reward)" in out
    assert (
        "hrc: error: /sequence/reward: policy 'p' (no_negatives) refused the reward -1.0: reward must be"
        " >= 0, got -1.0; the run stopped at the end of that episode (1 ran);"
        f" the report {report} is complete"
    ) in err
    data = json.loads(report.read_text())
    assert len(data["episodes"]) == 1 and data["episodes"][0]["failure"]["reason"] == "policy_error"
    assert "Traceback" not in err


def test_another_exception_from_a_learner_is_its_bug_every_episode_runs_and_the_exit_is_1(
    with_raising_learners, tmp_path, capsys
):
    from hrc.orchestrator.cli import main

    text = REFUSING.replace("{kind: no_negatives, option: a}", "{kind: buggy, option: a}")
    result = run(load_tree_text(text), episodes=3)
    assert len(result.episodes) == 3 and result.exit_code == 1 and result.policy_error is None
    episode = result.episodes[0]
    assert episode.error == "ValueError: a bug in act (in node /sequence/choose)"
    assert (episode.failed_node, episode.failure_reason) == ("/sequence/choose", "policy_error")
    assert (
        episode.failure_message
        == "policy 'p' (buggy) raised ValueError on the observation {} (options a, b): a bug in act"
    )
    tree = tmp_path / "t.yaml"
    tree.write_text(text)
    assert main(["run", str(tree), "--episodes", "2"]) == 1
    assert "hrc: error" not in capsys.readouterr().err


def test_ctrl_c_while_a_policy_learns_is_a_stop_not_a_policy_error(with_raising_learners):
    text = REFUSING.replace("{kind: no_negatives, option: a}", "{kind: interrupted, option: a}")
    result = run(load_tree_text(text), episodes=3)
    (episode,) = result.episodes
    assert episode.stop_reason == "interrupted" and episode.failure_reason is None
    assert result.exit_code == 130 and result.policy_error is None


TEACHING = """\
version: 1
name: teach
policies:
  p: {kind: state_machine}
root:
  sequence:
    - demonstrate: {policy: p, sequence: [a, z]}
    - pretrain: {policy: p, steps: 3}
    - choose: {policy: p, observe: {}, children: [always_success: {name: a}, always_success: {name: b}]}
"""


def test_demonstrate_and_pretrain_fail_at_their_node_naming_the_policy(monkeypatch):
    from hrc.policies.state_machine import StateMachine

    result = run(load_tree_text(TEACHING), episodes=2)  # z is not an option: bad data, exit 2
    (episode,) = result.episodes
    assert (episode.failed_node, episode.failure_reason) == ("/sequence/demonstrate", "policy_error")
    assert episode.failure_message == (
        "policy 'p' (state_machine) refused the demonstration 'az': "
        "parts ['z'] of the demonstration are not options (a, b)"
    )
    assert result.exit_code == 2

    def broken(self, steps):
        raise ZeroDivisionError("division by zero")

    monkeypatch.setattr(StateMachine, "pretrain", broken)
    result = run(load_tree_text(TEACHING.replace("[a, z]", "[b, a]")), episodes=2)
    assert len(result.episodes) == 2 and result.exit_code == 1
    episode = result.episodes[0]
    assert (episode.failed_node, episode.failure_message) == (
        "/sequence/pretrain",
        "policy 'p' (state_machine) raised ZeroDivisionError on the pre-training of 3 steps: "
        "division by zero",
    )


def test_recover_fails_at_its_node_when_its_policy_refuses_the_reward(monkeypatch):
    from test_recover import REG as RECOVER_REG
    from test_recover import TREE as RECOVER_TREE
    from test_recover import TableWorld, Teacher

    from hrc.orchestrator.hri.participant import PARTICIPANT
    from hrc.policies.eirl import DeviationQ

    def refuse(self, decision, reward, next_observation=None):
        raise PolicyError(f"no reward of {reward} here")

    monkeypatch.setattr(DeviationQ, "learn", refuse)
    tree = load_tree_text(RECOVER_TREE, registry=RECOVER_REG)
    teacher = Teacher(["retry"], [True])
    world = TableWorld({"heater": ["grasp_missed"]})
    result = Runner(tree, world=world, registry=RECOVER_REG, provide={PARTICIPANT: teacher}).run(3, seed=0)
    (episode,) = result.episodes
    assert (episode.failed_node, episode.failure_reason) == ("/sequence/recover", "policy_error")
    assert (
        episode.failure_message == "policy 'deviations' (eirl) refused the reward 2.0: no reward of 2.0 here"
    )
    assert result.exit_code == 2
