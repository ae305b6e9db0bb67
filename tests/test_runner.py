"""The runner: simulated time, determinism, halting on limits, interrupts and errors, the report."""

from __future__ import annotations

import io
import json

import pytest
from probe import registry_with_probe

from hrc.orchestrator import MemoryWorld, TreeError, load_tree, load_tree_text, run

REG = registry_with_probe()


def load(root: str, blackboard: str = "{}"):
    return load_tree_text(f"version: 1\nname: t\nblackboard: {blackboard}\nroot:\n  {root}\n", registry=REG)


def without_wall_clock(report: dict) -> dict:
    report = json.loads(json.dumps(report))
    for episode in report["episodes"]:
        episode.pop("wall_time_s")
    report["summary"].pop("wall_time_s")
    report["summary"].pop("rtf")
    return report


def test_the_demo_tree_runs_to_success():
    result = run(load_tree("assembly_demo"), episodes=2, seed=3)
    assert result.ok and result.exit_code == 0
    episode = result.episodes[0]
    assert episode.blackboard["last_part"] == "ring"
    assert episode.outcomes["fetch_part"]["SUCCESS"] == 3


def test_same_seed_same_events_and_report():
    def once(seed: int) -> tuple[dict, str]:
        log = io.StringIO()
        result = run(load("probe: {ticks: 3, draw: x}"), episodes=3, seed=seed, log=log, registry=REG)
        return without_wall_clock(result.report()), log.getvalue()

    first, again, other = once(11), once(11), once(12)
    assert first == again
    assert first[1] != "" and first[1] == again[1]
    assert first != other  # the episode seeds, and so the random draws, differ
    assert len({e["seed"] for e in first[0]["episodes"]}) == 3


def test_random_draws_come_from_the_episode_seed():
    results = [run(load("probe: {draw: x}"), seed=5, episodes=2, registry=REG) for _ in range(2)]
    draws = [[e.blackboard["x"] for e in r.episodes] for r in results]
    assert draws[0] == draws[1] and draws[0][0] != draws[0][1]
    # episode 1 of a 2-episode run is episode 1 of a 5-episode run: seeds do not depend on the count
    five = run(load("probe: {draw: x}"), seed=5, episodes=5, registry=REG)
    assert five.episodes[1].blackboard["x"] == draws[0][1]


def test_time_limit_halts_the_tree_and_terminate_runs():
    world = MemoryWorld(0.05)
    result = run(load("probe: {ticks: 1000}"), world=world, time_limit_s=1.0, registry=REG)
    episode = result.episodes[0]
    assert (episode.status, episode.stop_reason, episode.sim_time_s) == ("FAILURE", "time_limit", 1.0)
    assert episode.ticks == 21
    assert world.state["probe"][-1] == (1.0, "/probe", "terminate INVALID")
    assert episode.outcomes["probe"]["halted"] == 1
    assert result.exit_code == 1


def test_ctrl_c_halts_the_tree_and_stops_the_run():
    world = MemoryWorld(0.1)
    tree = load_tree_text(
        "version: 1\nroot:\n  parallel:\n    - probe: {ticks: 100, name: hold}\n"
        "    - probe: {ticks: 100, interrupt_at: 0.5, name: trigger}\n",
        registry=REG,
    )
    result = run(tree, world=world, episodes=3, registry=REG)
    assert result.interrupted and result.exit_code == 130 and len(result.episodes) == 1
    assert result.episodes[0].stop_reason == "interrupted"
    terminated = {path for _, path, what in world.state["probe"] if what == "terminate INVALID"}
    assert terminated == {"/parallel/hold", "/parallel/trigger"}


def test_an_error_in_a_node_names_the_node_and_halts_the_others():
    world = MemoryWorld(0.1)
    tree = load_tree_text(
        "version: 1\nroot:\n  parallel:\n    - probe: {ticks: 100, name: bystander}\n"
        "    - probe: {ticks: 100, raise_at: 0.3, name: broken}\n",
        registry=REG,
    )
    result = run(tree, world=world, episodes=2, registry=REG)
    episode = result.episodes[0]
    assert episode.stop_reason == "error" and episode.status == "FAILURE"
    assert episode.error == "ValueError: probe was told to raise (in node /parallel/broken)"
    assert (0.3, "/parallel/bystander", "terminate INVALID") in world.state["probe"]
    assert len(result.episodes) == 2 and result.exit_code == 1


def test_reading_a_key_with_no_value_is_a_clear_run_time_error():
    tree = load_tree_text("version: 1\nblackboard: {t: null}\nroot:\n  wait: {seconds: '{t}'}\n")
    episode = run(tree).episodes[0]
    assert (
        episode.error == "PortError: /wait: port 'seconds' reads key 't', which has no value (in node /wait)"
    )


def test_a_key_of_the_wrong_type_is_a_clear_run_time_error():
    tree = load_tree_text("version: 1\nblackboard: {t: soon}\nroot:\n  wait: {seconds: '{t}'}\n")
    assert "port 'seconds' expects number but key 't' holds string 'soon'" in run(tree).episodes[0].error


def test_each_episode_starts_from_the_files_blackboard():
    tree = load_tree_text(
        "version: 1\nblackboard: {n: 0}\nroot:\n  sequence:\n    - check: {key: n, value: 0}\n"
        "    - set: {key: n, value: 1}\n"
    )
    result = run(tree, episodes=3)
    assert result.ok and all(e.blackboard["n"] == 1 for e in result.episodes)


def test_blackboard_overrides():
    tree = load_tree_text("version: 1\nblackboard: {n: 0}\nroot:\n  check: {key: n, value: 5}\n")
    assert not run(tree).ok
    assert run(tree, blackboard={"n": 5}).ok


def test_report_has_the_documented_keys():
    result = run(load("always_failure: {reason: part_missing}"), episodes=2, registry=REG)
    report = result.report()
    assert report["format"] == "hrc-report/1"
    episode = report["episodes"][0]
    assert set(episode) >= {"status", "sim_time_s", "wall_time_s", "ticks", "outcomes", "stop_reason", "seed"}
    assert episode["outcomes"] == {
        "always_failure": {"SUCCESS": 0, "FAILURE": 1, "halted": 0, "reasons": {"part_missing": 1}}
    }
    summary = report["summary"]
    assert (summary["episodes"], summary["succeeded"], summary["failed"]) == (2, 0, 2)
    assert summary["outcomes"]["always_failure"]["reasons"] == {"part_missing": 2}
    json.dumps(report)  # plain JSON


def test_event_log_lines():
    log = io.StringIO()
    run(load("timeout: {seconds: 0.04, child: running}"), log=log, registry=REG)
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    assert events[0]["event"] == "episode_start" and events[-1]["event"] == "episode_end"
    statuses = [(e["t"], e["tick"], e["path"], e["from"], e["to"]) for e in events if e["event"] == "status"]
    assert statuses == [
        (0.0, 1, "/timeout/running", "INVALID", "RUNNING"),
        (0.0, 1, "/timeout", "INVALID", "RUNNING"),
        (0.04, 3, "/timeout/running", "RUNNING", "HALTED"),
        (0.04, 3, "/timeout", "RUNNING", "FAILURE"),
    ]
    failure = next(e for e in events if e.get("to") == "FAILURE")
    assert failure["reason"] == "timeout" and failure["feedback"] == "timed out after 0.04 s"
    assert events[-1]["status"] == "FAILURE"


def test_log_to_a_file(tmp_path):
    path = tmp_path / "events.jsonl"
    run(load("always_success"), log=path)
    lines = path.read_text().splitlines()
    assert [json.loads(x)["event"] for x in lines] == ["episode_start", "status", "episode_end"]


def test_the_log_carries_the_blackboard_at_each_episodes_start_and_end():
    log = io.StringIO()
    run(load("set: {key: n, value: 2}", blackboard="{n: 1}"), log=log, registry=REG)
    events = [json.loads(line) for line in log.getvalue().splitlines()]
    assert events[0]["blackboard"] == {"n": 1} and events[-1]["blackboard"] == {"n": 2}


def test_a_listener_gets_every_event_the_log_writes_without_a_log_too():
    from hrc.orchestrator import Runner

    tree = load("timeout: {seconds: 0.04, child: running}")
    log = io.StringIO()
    run(tree, log=log, registry=REG)
    heard: list[dict] = []
    ticks: list[tuple[int, float]] = []
    Runner(
        tree, registry=REG, on_event=heard.append, on_tick=lambda c: ticks.append((c.episode, c.now()))
    ).run()
    assert heard == [json.loads(line) for line in log.getvalue().splitlines()]
    assert ticks == [(0, 0.0), (0, 0.02), (0, 0.04)]  # once after every tick, in the episode's context


def test_a_listener_that_raises_is_detached_and_the_run_goes_on(caplog):
    from hrc.orchestrator import Runner

    calls = []

    def broken(event: dict) -> None:
        calls.append(event["event"])
        raise RuntimeError("boom")

    result = Runner(load("wait: {seconds: 0.1}"), registry=REG, on_event=broken).run()
    assert result.ok and calls == ["episode_start"]
    assert "the event listener failed and was detached: RuntimeError: boom" in caplog.text


def test_a_bad_argument_is_refused_up_front():
    import pytest

    with pytest.raises(ValueError, match="episodes must be >= 1"):
        run(load("always_success"), episodes=0)
    with pytest.raises(ValueError, match="time_limit_s must be > 0"):
        run(load("always_success"), time_limit_s=0)


CARRIED = """version: 1
name: t
blackboard:
  seen: []
  count: []
carry: [seen]
root:
  sequence:
    - append: {key: seen, value: x}
    - append: {key: count, value: x}
"""


def test_carried_keys_start_where_the_last_episode_left_them():
    result = run(load_tree_text(CARRIED), episodes=3, seed=0)
    assert [e.blackboard["seen"] for e in result.episodes] == [["x"], ["x", "x"], ["x", "x", "x"]]
    assert [e.blackboard["count"] for e in result.episodes] == [["x"]] * 3  # not carried: reset
    again = run(load_tree_text(CARRIED), episodes=3, seed=0)  # a new run starts afresh
    assert again.episodes[0].blackboard["seen"] == ["x"]


def test_carry_names_only_keys_of_the_blackboard_section():
    text = CARRIED.replace("carry: [seen]", "carry: [sen, count, count]")
    with pytest.raises(TreeError) as info:
        load_tree_text(text, file="c.yaml")
    found = [str(d) for d in info.value.diagnostics]
    assert found[0].startswith("c.yaml:6:9: error: carry names 'sen', which is not a key")
    assert "did you mean 'seen'?" in found[0]
    assert found[1].startswith("c.yaml:6:21: error: carry names 'count' twice")
    with pytest.raises(TreeError, match="'carry' must be a list"):
        load_tree_text(CARRIED.replace("carry: [seen]", "carry: seen"))


def test_a_failed_episodes_report_names_the_node_its_reason_and_message():
    from conftest import run_yaml

    result = run_yaml(
        """
        version: 1
        name: t
        root:
          sequence:
            - always_success
            - always_failure: {name: broken, reason: part_missing}
        """
    )
    entry = result.report()["episodes"][0]
    assert entry["status"] == "FAILURE"
    expected = {"node": "/sequence/broken", "reason": "part_missing", "message": "part_missing"}
    assert entry["failure"] == expected
    assert "failure" not in run_yaml("version: 1\nname: t\nroot: always_success\n").report()["episodes"][0]
