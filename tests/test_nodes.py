"""The semantics of the built-in composites, decorators and leaves, as a tree author sees them."""

from __future__ import annotations

import textwrap

from probe import registry_with_probe

from hrc.orchestrator import MemoryWorld, RunResult, load_tree_text, run

REG = registry_with_probe()


def go(root: str, blackboard: str = "{}", **kwargs) -> tuple[RunResult, MemoryWorld]:
    text = f"version: 1\nname: t\nblackboard: {blackboard}\nroot:\n" + textwrap.indent(
        textwrap.dedent(root), "  "
    )
    world = MemoryWorld(0.1)
    kwargs.setdefault("time_limit_s", 10.0)
    result = run(load_tree_text(text, registry=REG), world=world, registry=REG, **kwargs)
    return result, world


def probe_log(world: MemoryWorld) -> list[tuple[float, str, str]]:
    return world.state.get("probe", [])


def outcome(result: RunResult, type_name: str) -> dict:
    return result.episodes[0].outcomes[type_name]


def test_sequence_with_memory_does_not_retick_finished_children():
    result, world = go(
        """\
        sequence:
          - probe: {name: first}
          - probe: {name: second, ticks: 3}
        """
    )
    assert result.ok
    assert [e for e in probe_log(world) if e[2] == "initialise"] == [
        (0.0, "/sequence/first", "initialise"),
        (0.0, "/sequence/second", "initialise"),
    ]
    assert result.episodes[0].sim_time_s == 0.2  # second runs for 3 ticks: 0.0, 0.1, 0.2


def test_reactive_sequence_rechecks_its_condition_and_halts_the_running_child():
    result, world = go(
        """\
        parallel:
          children:
            - reactive_sequence:
                - check: {key: go, value: true}
                - probe: {name: work, ticks: 100}
            - sequence:
                - wait: {seconds: 0.3}
                - set: {key: go, value: false}
                - running
        """,
        blackboard="{go: true}",
    )
    # go turns false at 0.3 in the second branch; the first branch sees it on the next tick
    assert not result.ok
    assert result.episodes[0].sim_time_s == 0.4
    assert probe_log(world)[-1] == (0.4, "/parallel/reactive_sequence/work", "terminate INVALID")
    assert outcome(result, "reactive_sequence")["FAILURE"] == 1
    assert outcome(result, "check")["reasons"] == {"condition": 1}


def test_reactive_selector_lets_a_higher_priority_child_preempt():
    result, world = go(
        """\
        parallel:
          children:
            - reactive_selector:
                - check: {key: done, value: true}
                - probe: {name: slow, ticks: 100}
            - sequence:
                - wait: {seconds: 0.2}
                - set: {key: done, value: true}
        """,
        blackboard="{done: false}",
    )
    assert result.ok and result.episodes[0].sim_time_s == 0.3
    assert probe_log(world)[-1] == (0.3, "/parallel/reactive_selector/slow", "terminate INVALID")
    assert outcome(result, "probe") == {"SUCCESS": 0, "FAILURE": 0, "halted": 1, "reasons": {}}


def test_selector_falls_back_in_order():
    result, _ = go("selector: [always_failure, always_success, running]")
    assert result.ok
    assert "running" not in result.episodes[0].outcomes


def test_parallel_success_thresholds_and_halting():
    result, world = go(
        """\
        parallel:
          success: 2
          children:
            - probe: {name: a, ticks: 2}
            - probe: {name: b, ticks: 4}
            - probe: {name: c, ticks: 50}
        """
    )
    assert result.ok and result.episodes[0].sim_time_s == 0.3
    assert probe_log(world)[-1] == (0.3, "/parallel/c", "terminate INVALID")


def test_parallel_fails_once_the_threshold_is_out_of_reach():
    result, _ = go(
        """\
        parallel:
          success: one
          children: [always_failure, {probe: {fail_first: 1, ticks: 3}}]
        """
    )
    assert not result.ok and result.episodes[0].sim_time_s == 0.2
    assert outcome(result, "parallel")["reasons"] == {"children_failed": 1}


def test_parallel_all_fails_on_the_first_failure_and_halts_the_rest():
    result, _ = go("parallel: [running, {always_failure: {reason: nope}}]")
    assert not result.ok and outcome(result, "running")["halted"] == 1
    assert outcome(result, "always_failure")["reasons"] == {"nope": 1}


def test_inverter_and_force():
    assert go("inverter: {child: always_failure}")[0].ok
    assert not go("inverter: {child: always_success}")[0].ok
    assert go("force_success: {child: always_failure}")[0].ok
    assert not go("force_failure: {child: always_success}")[0].ok


def test_retry_counts_attempts():
    result, _ = go("retry: {attempts: 3, child: {probe: {fail_first: 2}}}")
    assert result.ok and outcome(result, "probe")["FAILURE"] == 2 and outcome(result, "probe")["SUCCESS"] == 1
    result, _ = go("retry: {attempts: 2, child: {probe: {fail_first: 2}}}")
    assert not result.ok and outcome(result, "probe")["FAILURE"] == 2


def test_repeat_runs_the_child_n_times():
    result, _ = go("repeat: {times: 4, child: probe}")
    assert result.ok and outcome(result, "probe")["SUCCESS"] == 4
    result, _ = go("repeat: {times: 4, child: {probe: {fail_first: 2}}}")
    assert not result.ok and outcome(result, "probe")["FAILURE"] == 1


def test_timeout_fails_on_simulated_time_and_halts_the_child():
    result, world = go("timeout: {seconds: 0.5, child: {probe: {ticks: 100}}}")
    episode = result.episodes[0]
    assert not result.ok and episode.sim_time_s == 0.5 and episode.ticks == 6
    assert outcome(result, "timeout")["reasons"] == {"timeout": 1}
    assert probe_log(world)[-1] == (0.5, "/timeout/probe", "terminate INVALID")
    assert go("timeout: {seconds: 0.5, child: {probe: {ticks: 3}}}")[0].ok


def test_guard_runs_the_child_only_while_the_condition_holds():
    result, world = go(
        """\
        parallel:
          children:
            - guard:
                key: person_near
                value: false
                child: {probe: {name: move, ticks: 100}}
            - sequence:
                - wait: {seconds: 0.2}
                - set: {key: person_near, value: true}
                - running
        """,
        blackboard="{person_near: false}",
    )
    assert not result.ok and result.episodes[0].sim_time_s == 0.3
    assert outcome(result, "guard")["reasons"] == {"guard": 1}
    assert probe_log(world)[-1][2] == "terminate INVALID"


def test_for_each_binds_each_item_and_its_index():
    result, _ = go(
        """\
        sequence:
          - for_each:
              items: "{parts}"
              as: part
              index: i
              child:
                sequence:
                  - set: {key: seen_last, value: "{part}"}
                  - probe
        """,
        blackboard="{parts: [base, tray, ring]}",
    )
    episode = result.episodes[0]
    assert result.ok and episode.blackboard["seen_last"] == "ring" and episode.blackboard["i"] == 2
    assert episode.outcomes["probe"]["SUCCESS"] == 3


def test_for_each_over_an_empty_list_succeeds_without_running_the_child():
    result, _ = go("for_each: {items: [], as: x, child: always_failure}")
    assert result.ok and "always_failure" not in result.episodes[0].outcomes


def test_for_each_fails_on_the_failing_item():
    result, _ = go("for_each: {items: [1, 2, 3], as: x, child: {check: {key: x, op: '<', value: 2}}}")
    assert not result.ok
    assert result.episodes[0].blackboard["x"] == 2
    assert result.episodes[0].outcomes["for_each"]["reasons"] == {"item_failed": 1}


def test_wait_for_a_value_then_a_condition():
    result, _ = go(
        """\
        parallel:
          - sequence:
              - wait_for: {key: ready}
              - wait_for: {key: count, op: ">=", value: 3}
          - sequence:
              - wait: {seconds: 0.2}
              - set: {key: ready, value: yes}
              - wait: {seconds: 0.2}
              - set: {key: count, value: 3}
        """,
        blackboard="{ready: null, count: 0}",
    )
    # the writer branch is ticked after the waiting one, so each change is seen a tick later
    assert result.ok and result.episodes[0].sim_time_s == 0.5


def test_set_copies_another_key_and_check_compares_keys():
    result, _ = go(
        """\
        sequence:
          - set: {key: b, value: "{a}"}
          - check: {key: b, value: "{a}"}
          - check: {key: a, op: in, value: [1, 2, 3]}
          - check: {key: a, op: not in, value: [4]}
        """,
        blackboard="{a: 2}",
    )
    assert result.ok


def test_wait_counts_simulated_seconds():
    result, _ = go("wait: 1.0")
    assert result.ok and result.episodes[0].sim_time_s == 1.0 and result.episodes[0].ticks == 11
