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


def _section(text: str, heading: str) -> str:
    start = text.index(heading)
    end = text.find("\n#", start + len(heading))
    return text[start : end if end != -1 else len(text)]


def test_a_learner_that_refuses_its_data_exits_2_as_the_page_shows(fresh_kinds, tmp_path, capsys):
    from hrc.errors import PolicyError
    from hrc.orchestrator.cli import main
    from hrc.policies.baselines import Fixed

    class NoNegatives(Fixed):
        kind = "no_negatives"

        def learn(self, decision, reward, next_observation=None):
            if reward < 0:
                raise PolicyError(f"reward must be >= 0, got {reward}")
            return {}

    registry.register(NoNegatives)
    text = DOC.read_text()
    assert "a bad input: `hrc` exits with code 2" in text  # the table's PolicyError row
    section = _section(text, "### When a learner raises")
    blocks = re.findall(r"^```(\w*)\n(.*?)^```$", section, flags=re.S | re.M)  # (language, text)
    (tree,) = [body for language, body in blocks if language == "yaml"]
    (shown,) = [body for language, body in blocks if not language]
    (tmp_path / "t.yaml").write_text(tree)
    code = main(["run", str(tmp_path / "t.yaml"), "--episodes", "3"])
    out, err = capsys.readouterr()
    assert code == 2

    def wall(lines: str) -> list[str]:  # the wall-clock milliseconds differ from run to run
        return [re.sub(r"[\d.]+ ms wall", "… ms wall", line) for line in lines.splitlines()]

    assert wall(out + err) == wall(shown)
