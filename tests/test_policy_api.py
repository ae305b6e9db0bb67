"""The complete minimal learner of docs/policies.md runs as the page shows it, and learns."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from hrc.policies import registry
from hrc.policies.registry import policy_kinds

DOC = Path(__file__).resolve().parents[1] / "docs" / "policies.md"


def python_blocks(text: str) -> list[str]:
    return re.findall(r"```python\n(.*?)```", text, flags=re.S)


@pytest.fixture
def fresh_kinds(monkeypatch):
    """The installed kinds, in a copy that the example may add to."""
    monkeypatch.setattr(registry, "_cache", dict(policy_kinds()))


def test_the_minimal_learner_of_the_docs_runs_and_prefers_the_paying_branch(fresh_kinds, tmp_path):
    (block,) = python_blocks(DOC.read_text())
    namespace: dict = {"__name__": "docs_policies_example"}
    exec(compile(block, str(DOC), "exec"), namespace)  # the page's own assertions run here
    learner = namespace["MeanReward"]
    assert policy_kinds()["mean_reward"] is learner
    # and what it learned survives a profile, through the pickle-free store
    from hrc.policies.store import load_state, save_state

    policy = learner(epsilon=0.0)
    policy.learn(policy.act({"mood": "calm"}, ["left", "right"]), 1.0)
    save_state(tmp_path / "door.npz", policy)
    again = learner(epsilon=0.0)
    load_state(tmp_path / "door.npz", again)
    assert again.state() == policy.state()


def test_register_refuses_a_taken_kind_and_a_non_policy(fresh_kinds):
    from hrc.errors import PolicyError
    from hrc.policies.baselines import Fixed

    class Impostor(Fixed):
        kind = "uniform"

    with pytest.raises(PolicyError, match="'uniform' is taken"):
        registry.register(Impostor)
    with pytest.raises(PolicyError, match="not a Policy subclass"):
        registry.register(dict)  # type: ignore[arg-type]
