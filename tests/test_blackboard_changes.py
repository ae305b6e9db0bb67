"""The ``blackboard_set`` events: what a tick changed on the blackboard, for a replay to show the
blackboard as it was at any event."""

from __future__ import annotations

import io
import json

import numpy as np

from hrc.orchestrator import Runner, load_tree_text
from hrc.orchestrator.blackboard_changes import BlackboardChanges


def test_only_what_changed_is_said_and_a_change_in_place_is_seen():
    data = {"part": "A", "n": 1, "done": []}
    changes = BlackboardChanges(data)
    assert changes.look(data) is None
    data["done"].append("A")  # the same list, grown in place
    data["n"] = 1.0  # equal, but another type: the log would show 1.0
    assert changes.look(data) == {"set": {"done": ["A"], "n": 1.0}, "unset": []}
    del data["part"]
    data["pose"] = np.array([0.5, 0.25])
    assert changes.look(data) == {"set": {"pose": data["pose"]}, "unset": ["part"]}
    assert changes.look(data) is None  # an array compared by its text: unchanged
    data["pose"] = np.array([0.5, 0.75])
    assert list(changes.look(data)["set"]) == ["pose"]


def test_a_replay_folds_the_events_back_into_each_ticks_blackboard():
    tree = load_tree_text(
        """\
version: 1
name: writes
blackboard: {n: 0}
root:
  sequence:
    children:
      - set: {key: n, value: 1}
      - set: {key: word, value: hi}
      - wait: {seconds: 0.04}
      - set: {key: n, value: 3}
"""
    )
    log = io.StringIO()
    result = Runner(tree, log=log).run()
    board: dict = {}
    for line in log.getvalue().splitlines():
        event = json.loads(line)
        if event["event"] == "episode_start":
            board = dict(event["blackboard"])
        elif event["event"] == "blackboard_set":
            board.update(event["set"])
            for key in event["unset"]:
                del board[key]
        elif event["event"] == "episode_end":
            assert board == event["blackboard"] == result.episodes[0].blackboard == {"n": 3, "word": "hi"}
    sets = [json.loads(line) for line in log.getvalue().splitlines() if '"blackboard_set"' in line]
    assert [(e["tick"], e["set"]) for e in sets] == [(1, {"n": 1, "word": "hi"}), (3, {"n": 3})]


def test_a_run_without_a_log_or_a_listener_looks_at_nothing(monkeypatch):
    def refused(data: dict) -> None:
        raise AssertionError("a run that records nothing made a BlackboardChanges")

    monkeypatch.setattr("hrc.orchestrator.runner.BlackboardChanges", refused)
    tree = load_tree_text("version: 1\nname: quiet\nroot:\n  set: {key: n, value: 1}\n")
    assert Runner(tree).run().episodes[0].blackboard == {"n": 1}
