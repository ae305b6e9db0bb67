"""Loops and lists (issue 28): repeat_until, while_do_else, keep_running_until_failure, loop, and the
list nodes remove, pop, contains, length — their semantics tick by tick, their validation, their
BehaviorTree.CPP export and import, and the shipped tree that hands parts over until the person has
all of them."""

from __future__ import annotations

import io
import json
import textwrap
from collections.abc import Sequence
from pathlib import Path

import pytest
from probe import registry_with_probe
from test_btcpp_interop import checker, warnings

from hrc.errors import TreeError
from hrc.orchestrator import MemoryWorld, RunResult, load_tree, load_tree_text, run
from hrc.orchestrator.export import to_btcpp, to_yaml
from hrc.orchestrator.hri.participant import PARTICIPANT, Participant
from hrc.orchestrator.runner import Runner
from hrc.orchestrator.world import open_world

REG = registry_with_probe()
TREES = Path(__file__).resolve().parent.parent / "trees"


def tree_text(root: str, blackboard: str = "{}") -> str:
    return f"version: 1\nname: t\nblackboard: {blackboard}\nroot:\n" + textwrap.indent(
        textwrap.dedent(root), "  "
    )


def go(root: str, blackboard: str = "{}") -> tuple[RunResult, MemoryWorld]:
    """Run ``root`` for one episode, a tick every 0.1 simulated seconds."""
    world = MemoryWorld(0.1)
    tree = load_tree_text(tree_text(root, blackboard), registry=REG)
    return run(tree, world=world, registry=REG, time_limit_s=10.0), world


def probe_log(world: MemoryWorld) -> list[tuple[float, str, str]]:
    return world.state.get("probe", [])


def ticks(result: RunResult) -> int:
    return result.episodes[0].ticks


def board(result: RunResult) -> dict:
    return result.episodes[0].blackboard


def outcome(result: RunResult, type_name: str) -> dict:
    return result.episodes[0].outcomes[type_name]


# -- repeat_until ---------------------------------------------------------------------------------
def test_repeat_until_runs_the_body_until_the_condition_holds_one_round_a_tick():
    result, _ = go(
        """\
        repeat_until:
          - check: {key: q, op: "==", value: []}
          - pop: {key: q, value: last}
        """,
        "{q: [a, b, c]}",
    )
    assert result.ok and board(result)["q"] == [] and board(result)["last"] == "c"
    # three rounds of (condition fails, pop), one a tick; the fourth tick finds the condition true
    assert ticks(result) == 4
    assert outcome(result, "check")["FAILURE"] == 3 and outcome(result, "check")["SUCCESS"] == 1


def test_repeat_until_checks_the_condition_first():
    result, world = go("repeat_until: [{check: {key: done, value: true}}, probe]", "{done: true}")
    assert result.ok and ticks(result) == 1
    assert probe_log(world) == []  # the body never ran


def test_a_failing_body_does_not_end_the_loop_the_condition_does():
    result, _ = go(
        """\
        repeat_until:
          - check: {key: done, value: true}
          - sequence:
              - probe: {fail_first: 2}
              - set: {key: done, value: true}
        """,
        "{done: false}",
    )
    assert result.ok and board(result)["done"] is True
    assert outcome(result, "probe") == {
        "SUCCESS": 1,
        "FAILURE": 2,
        "halted": 0,
        "reasons": {"probe_failed": 2},
    }


def test_a_running_body_runs_to_its_end_before_the_condition_is_checked_again():
    result, world = go(
        "repeat_until: {attempts: 2, children: [{check: {key: done, value: true}}, {probe: {ticks: 3}}]}",
        "{done: false}",
    )
    assert not result.ok
    assert outcome(result, "check")["FAILURE"] == 2  # once a round, not once a tick
    assert [t for t, _, what in probe_log(world) if what == "initialise"] == [0.0, 0.3]
    assert ticks(result) == 6


def test_repeat_until_fails_after_attempts_rounds_with_reason_condition():
    result, _ = go(
        "repeat_until: {attempts: 3, children: [{check: {key: done, value: true}}, always_success]}",
        "{done: false}",
    )
    episode = result.episodes[0]
    assert not result.ok
    assert (episode.failed_node, episode.failure_reason) == ("/repeat_until/check", "condition")
    assert outcome(result, "always_success")["SUCCESS"] == 3
    # as BT.CPP's RetryUntilSuccessful: after the last allowed body, no further check
    assert outcome(result, "check")["FAILURE"] == 3


def test_a_repeat_until_run_again_starts_with_all_its_attempts():
    result, _ = go(
        """\
        repeat: {times: 2, child: {inverter: {child: {repeat_until: {attempts: 2, children: [
          {check: {key: done, value: true}}, {append: {key: runs, value: 1}}]}}}}}
        """,
        "{done: false, runs: []}",
    )
    assert result.ok and board(result)["runs"] == [1, 1, 1, 1]  # 2 rounds each of the 2 times


# -- while_do_else --------------------------------------------------------------------------------
def test_while_do_else_halts_the_running_branch_when_the_condition_flips():
    result, world = go(
        """\
        parallel:
          success: one
          children:
            - while_do_else:
                - check: {key: go, value: true}
                - probe: {name: work, ticks: 100}
                - probe: {name: rest, ticks: 2}
            - sequence: [{wait: 0.3}, {set: {key: go, value: false}}, running]
        """,
        "{go: true}",
    )
    assert result.ok
    assert probe_log(world) == [
        (0.0, "/parallel/while_do_else/work", "initialise"),
        (0.4, "/parallel/while_do_else/work", "terminate INVALID"),  # halted when go turned false
        (0.4, "/parallel/while_do_else/rest", "initialise"),
        (0.5, "/parallel/while_do_else/rest", "terminate SUCCESS"),
    ]
    assert outcome(result, "while_do_else")["SUCCESS"] == 1  # it ends with the branch it ran


def test_while_do_else_rechecks_its_condition_every_tick_and_switches_back():
    result, world = go(
        """\
        parallel:
          success: one
          children:
            - while_do_else:
                - check: {key: go, value: true}
                - probe: {name: work, ticks: 2}
                - probe: {name: rest, ticks: 100}
            - sequence: [{wait: 0.2}, {set: {key: go, value: true}}, running]
        """,
        "{go: false}",
    )
    assert result.ok
    assert [(t, path.rsplit("/", 1)[1], what) for t, path, what in probe_log(world)] == [
        (0.0, "rest", "initialise"),
        (0.3, "rest", "terminate INVALID"),
        (0.3, "work", "initialise"),
        (0.4, "work", "terminate SUCCESS"),
    ]


def test_while_do_else_of_two_children_fails_when_the_condition_fails():
    result, _ = go("while_do_else: [{check: {key: go, value: true}}, always_success]", "{go: false}")
    assert not result.ok and result.episodes[0].failure_reason == "condition"


def test_while_do_else_waits_while_its_condition_runs():
    result, world = go(
        """\
        parallel:
          success: one
          children:
            - while_do_else: [{wait_for: {key: go}}, probe, {probe: {name: other}}]
            - sequence: [{wait: 0.2}, {set: {key: go, value: 1}}, running]
        """,
        "{go: null}",
    )
    assert result.ok
    assert [(t, what) for t, _, what in probe_log(world)] == [(0.3, "initialise"), (0.3, "terminate SUCCESS")]


# -- keep_running_until_failure -------------------------------------------------------------------
def test_keep_running_until_failure_runs_the_child_again_until_it_fails():
    result, world = go("keep_running_until_failure: {child: {pop: {key: q, value: x}}}", "{q: [a, b]}")
    episode = result.episodes[0]
    assert not result.ok and episode.failure_reason == "empty"
    assert ticks(result) == 3 and board(result)["x"] == "b"
    result, world = go("keep_running_until_failure: {child: {probe: {ticks: 2}}}")
    assert result.episodes[0].stop_reason == "time_limit"
    starts = [t for t, _, what in probe_log(world) if what == "initialise"]
    assert starts[:3] == [0.0, 0.2, 0.4]  # every success starts a new run


# -- loop -----------------------------------------------------------------------------------------
def test_loop_pops_the_front_of_the_list_one_item_a_tick():
    result, _ = go(
        """\
        loop:
          queue: "{q}"
          value: part
          child: {append: {key: seen, value: "{part}"}}
        """,
        "{q: [a, b, c], seen: []}",
    )
    assert result.ok and board(result)["seen"] == ["a", "b", "c"]
    assert board(result)["q"] == []  # popped in place
    assert ticks(result) == 4  # three items, then the empty queue's if_empty


def test_loop_runs_items_the_child_puts_back_on_its_queue():
    result, _ = go(
        """\
        loop:
          queue: "{q}"
          value: part
          child:
            sequence:
              - append: {key: seen, value: "{part}"}
              - selector:     # a refused b goes back to the end of the queue, once
                  - check: {key: part, op: "!=", value: b}
                  - contains: {key: seen_twice, value: b}
                  - sequence:
                      - append: {key: q, value: "{part}"}
                      - append: {key: seen_twice, value: "{part}"}
        """,
        "{q: [a, b, c], seen: [], seen_twice: []}",
    )
    assert result.ok and board(result)["seen"] == ["a", "b", "c", "b"]


def test_an_empty_queue_gives_if_empty():
    result, _ = go("loop: {queue: [], child: probe}")
    assert result.ok and ticks(result) == 1
    result, world = go("loop: {queue: '{q}', if_empty: FAILURE, child: probe}", "{q: []}")
    assert not result.ok and result.episodes[0].failure_reason == "empty"
    assert probe_log(world) == []
    result, _ = go("loop: {queue: [x], if_empty: FAILURE, child: always_success}")
    assert not result.ok and ticks(result) == 2  # the item, then the empty queue


def test_a_failing_child_ends_the_loop_with_failure_and_leaves_the_rest():
    result, _ = go(
        "loop: {queue: '{q}', value: x, child: {check: {key: x, op: '!=', value: b}}}", "{q: [a, b, c]}"
    )
    episode = result.episodes[0]
    assert not result.ok and (episode.failed_node, episode.failure_reason) == ("/loop/check", "condition")
    assert board(result)["q"] == ["c"] and outcome(result, "loop")["reasons"] == {"item_failed": 1}


def test_a_literal_queue_is_copied_each_time_the_loop_starts():
    result, _ = go(
        """\
        repeat:
          times: 2
          child: {loop: {queue: [1, 2], value: n, child: {append: {key: ns, value: "{n}"}}}}
        """,
        "{ns: []}",
    )
    assert result.ok and board(result)["ns"] == [1, 2, 1, 2]


def test_a_popped_list_is_a_new_list():
    result, _ = go(
        """\
        sequence:
          - set: {key: copy, value: "{q}"}
          - loop: {queue: "{q}", child: always_success}
        """,
        "{q: [a, b]}",
    )
    assert board(result)["q"] == [] and board(result)["copy"] == ["a", "b"]


# -- the list nodes -------------------------------------------------------------------------------
def test_remove_takes_out_the_first_occurrence():
    result, _ = go("remove: {key: q, value: b}", "{q: [a, b, c, b]}")
    assert result.ok and board(result)["q"] == ["a", "c", "b"]


def test_remove_of_a_missing_item_fails_with_not_found_and_leaves_the_list():
    result, _ = go("remove: {key: q, value: z}", "{q: [a]}")
    episode = result.episodes[0]
    assert not result.ok and episode.failure_reason == "not_found" and board(result)["q"] == ["a"]
    result, _ = go("force_success: {child: {remove: {key: q, value: z}}}", "{q: [a]}")
    assert result.ok  # where a missing item is fine


def test_pop_takes_the_front_item_and_fails_on_an_empty_list():
    result, _ = go("sequence: [{pop: {key: q, value: x}}, {pop: {key: q}}, {pop: {key: q}}]", "{q: [a, b]}")
    assert not result.ok and result.episodes[0].failure_reason == "empty"
    assert board(result)["x"] == "a" and board(result)["q"] == []


def test_contains_is_a_condition():
    result, _ = go(
        "sequence: [{contains: {key: q, value: b}}, {contains: {key: q, value: '{z}'}}]", "{q: [a, b], z: c}"
    )
    assert not result.ok and result.episodes[0].failed_node == "/sequence/contains#2"
    assert outcome(result, "contains") == {
        "SUCCESS": 1,
        "FAILURE": 1,
        "halted": 0,
        "reasons": {"condition": 1},
    }


def test_length_writes_an_integer_and_a_key_with_no_value_is_an_empty_list():
    result, _ = go(
        "sequence: [{length: {key: q, count: n}}, {length: {key: none, count: m}}]", "{q: [a, b], none: null}"
    )
    assert result.ok and board(result)["n"] == 2 and board(result)["m"] == 0
    assert type(board(result)["n"]) is int


@pytest.mark.parametrize(
    "node",
    [
        "remove: {key: q, value: a}",
        "pop: {key: q}",
        "contains: {key: q, value: a}",
        "length: {key: q, count: n}",
    ],
)
def test_a_key_that_holds_no_list_fails_the_list_node(node):
    result, _ = go(node, "{q: 3}")
    assert not result.ok and result.episodes[0].failure_reason == "not_a_list"
    assert board(result)["q"] == 3


def test_a_loop_over_a_key_that_holds_no_list_stops_the_episode_naming_it():
    result, _ = go("loop: {queue: '{q}', child: always_success}", "{q: 3}")
    episode = result.episodes[0]
    assert (
        episode.stop_reason == "error"
        and "/loop: 'queue' must be a list, but key 'q' holds 3" in episode.error
    )


# -- validation -----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("root", "where", "words"),
    [
        ("repeat_until: [always_success]", "5:3", "'repeat_until' takes 2 children, got 1"),
        ("repeat_until: [running, running, running]", "5:3", "takes at most 2 children, got 3"),
        ("repeat_until: {attempts: 0, children: [running, running]}", "5:28", "expected a value >= 1"),
        ("repeat_until: {attempts: '{n}', children: [running, running]}", "5:28", "takes a literal value"),
        ("while_do_else: [always_success]", "5:3", "'while_do_else' takes 2 or 3 children, got 1"),
        ("while_do_else: [running, running, running, running]", "5:3", "takes at most 3 children, got 4"),
        ("keep_running_until_failure: [running, running]", "5:3", "takes one 'child:'"),
        ("loop: {queue: [a], if_empty: SKIPPED, child: running}", "5:32", "'SUCCESS', 'FAILURE'"),
        ("loop: {queue: a, child: running}", "5:17", "expected list"),
        ("loop: {queue: [a], child: running, valu: x}", "5:38", "did you mean 'value'?"),
        ("remove: {key: q}", "5:3", "'remove' is missing port 'value'"),
        ("length: {key: q}", "5:3", "'length' is missing port 'count'"),
        ("contains: {key: nothing, value: 1}", "5:19", "key 'nothing' is read here but nothing"),
    ],
)
def test_validation_errors_are_located(root, where, words):
    with pytest.raises(TreeError) as err:
        load_tree_text(f"version: 1\nname: t\nblackboard: {{q: []}}\nroot:\n  {root}\n")
    assert f"<string>:{where}:" in str(err.value) and words in str(err.value), str(err.value)


# -- BehaviorTree.CPP ---------------------------------------------------------------------------
LOOPS = """\
version: 1
name: loops
blackboard: {q: [a, b, c], nums: [1, 2], mixed: [1, a], quote: ["it's"], seen: [], ready: true}
subtrees:
  drain:
    ports: {items: {}}
    root: {loop: {queue: "{items}", value: it, child: always_success}}
root:
  sequence:
    - loop: {name: over_q, queue: "{q}", value: item, child: {append: {key: seen, value: "{item}"}}}
    - loop: {queue: "{nums}", value: n, if_empty: SUCCESS, child: always_success}
    - loop: {queue: [0.5, 1.0], value: f, child: always_success}
    - loop: {queue: [true, false], child: always_success}
    - loop: {queue: [], value: e, child: always_success}
    - loop: {queue: ["a;b", c], value: s, child: always_success}
    - loop: {queue: "{mixed}", value: m, child: always_success}
    - loop: {queue: "{quote}", value: m, child: always_success}
    - set: {key: later, value: [x, y]}
    - loop: {queue: "{later}", value: m, child: always_success}
    - drain: {items: "{q}"}
    - repeat_until:
        name: until_found
        attempts: 3
        children: [{contains: {key: seen, value: a}}, {remove: {key: seen, value: a}}]
    - repeat_until: [{length: {key: seen, count: n_seen}}, {pop: {key: seen}}]
    - while_do_else: [{check: {key: ready, value: true}}, always_success, always_failure]
    - keep_running_until_failure: {child: always_failure}
"""


def test_each_loop_is_the_btcpp_loopnode_of_its_items_type():
    xml = to_btcpp(load_tree_text(LOOPS))
    for line in [
        '<LoopString name="over_q" queue="{q}" value="{item}">',
        '<LoopInt queue="{nums}" value="{n}" if_empty="SUCCESS">',
        '<LoopDouble queue="0.5;1.0" value="{f}">',
        '<LoopBool queue="true;false">',
        '<LoopString queue="" value="{e}">',  # no item: BT.CPP splits an empty text into none
        '<LoopString queue="{later}" value="{m}">',  # a list written at run time: texts, BT.CPP's default
        '<LoopString queue="{items}" value="{it}">',  # in a subtree, the key is the subtree's own
        # what no LoopNode pops as hrc does stays hrc's own loop, declared in the model
        '<loop queue="json:[&quot;a;b&quot;,&quot;c&quot;]" value="{s}">',
        '<loop queue="{mixed}" value="{m}">',
        '<loop queue="{quote}" value="{m}">',  # a Script cannot write its quote as a queue text
        '<Decorator ID="loop">',
    ]:
        assert line in xml, line
    # the starting lists a LoopNode pops are LoopNode's text: items separated by ';'
    assert "q := 'a;b;c'; nums := '1;2'; mixed := 'json:[1,&quot;a&quot;]'" in xml


def test_repeat_until_is_a_retried_fallback_of_its_condition_and_its_failed_body():
    xml = to_btcpp(load_tree_text(LOOPS))
    assert textwrap.dedent(
        """\
        <RetryUntilSuccessful name="until_found" num_attempts="3">
          <Fallback name="hrc_repeat_until">
            <contains key="{seen}" value="a" />
            <ForceFailure>
              <remove key="{seen}" value="a" />
            </ForceFailure>
          </Fallback>
        </RetryUntilSuccessful>
        <RetryUntilSuccessful num_attempts="-1">"""
    ) in textwrap.dedent("\n".join(line[8:] for line in xml.splitlines()))
    assert "<WhileDoElse>" in xml and "<KeepRunningUntilFailure>" in xml
    assert '<Condition ID="contains">' in xml and '<Action ID="length">' in xml


def test_loops_read_back_as_the_same_tree(tmp_path):
    xml = to_btcpp(load_tree_text(LOOPS))
    path = tmp_path / "loops.xml"
    path.write_text(xml)
    back = load_tree(path)
    assert to_btcpp(back) == xml
    assert back.blackboard == load_tree_text(LOOPS).blackboard  # 'a;b;c' is the list again
    yaml_file = tmp_path / "loops.yaml"
    yaml_file.write_text(to_yaml(back))
    assert to_btcpp(load_tree(yaml_file)) == xml
    assert "repeat_until:" in yaml_file.read_text() and "hrc_repeat_until" not in yaml_file.read_text()


def test_a_retry_of_a_fallback_not_marked_by_the_writer_stays_what_it_is(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text(
        '<root BTCPP_format="4"><BehaviorTree ID="t"><RetryUntilSuccessful num_attempts="2">'
        "<Fallback><AlwaysFailure/><ForceFailure><AlwaysSuccess/></ForceFailure></Fallback>"
        "</RetryUntilSuccessful></BehaviorTree></root>"
    )
    root = load_tree(path).root
    assert root is not None and [s.type for s in root.walk()] == [
        *("retry", "selector", "always_failure", "force_failure", "always_success"),
    ]


def test_loops_as_groot2_writes_them_are_read(tmp_path):
    path = tmp_path / "t.xml"
    path.write_text(
        """\
        <root BTCPP_format="4">
          <BehaviorTree ID="t">
            <Sequence>
              <LoopInt queue="3;4;" value="{n}"><AlwaysSuccess/></LoopInt>
              <LoopDouble queue="{xs}" if_empty="FAILURE"><AlwaysSuccess/></LoopDouble>
              <WhileDoElse><AlwaysSuccess/><AlwaysSuccess/></WhileDoElse>
              <KeepRunningUntilFailure><AlwaysFailure/></KeepRunningUntilFailure>
            </Sequence>
          </BehaviorTree>
        </root>
        """.replace("        ", "")
    )
    tree = load_tree(path, blackboard_keys=["xs"])
    loop_int, loop_double, while_do_else, keep = tree.root.children  # type: ignore[union-attr]
    assert (loop_int.type, loop_int.params) == ("loop", {"queue": [3, 4], "value": "n"})
    assert (loop_double.type, loop_double.params) == ("loop", {"queue": "{xs}", "if_empty": "FAILURE"})
    assert (while_do_else.type, len(while_do_else.children)) == ("while_do_else", 2)
    assert (keep.type, [c.type for c in keep.children]) == ("keep_running_until_failure", ["always_failure"])


@pytest.mark.parametrize(
    ("element", "where", "words"),
    [
        ('<LoopInt queue="1;x"><AlwaysSuccess/></LoopInt>', "2:19", "queue item 'x' is not a whole number"),
        ('<LoopBool queue="maybe"><AlwaysSuccess/></LoopBool>', "2:20", "is not a boolean"),
        ('<LoopString queue="a" valeu="{x}"><AlwaysSuccess/></LoopString>', "2:32", "did you mean 'value'?"),
        ('<LoopString queue="a" if_empty="SKIPPED"><AlwaysSuccess/></LoopString>', "2:35", "'FAILURE'"),
    ],
)
def test_a_loopnode_hrc_cannot_read_is_refused_at_its_attribute(tmp_path, element, where, words):
    path = tmp_path / "t.xml"
    path.write_text(f'<root BTCPP_format="4"><BehaviorTree ID="t">\n  {element}\n</BehaviorTree></root>')
    with pytest.raises(TreeError) as err:
        load_tree(path)
    assert f"t.xml:{where}:" in str(err.value) and words in str(err.value), str(err.value)


def test_btcpp_builds_and_ticks_the_loops_export(tmp_path):
    path = tmp_path / "loops.xml"
    path.write_text(to_btcpp(load_tree_text(LOOPS)))
    out = checker(path, "--tick")
    assert "OK: createTree" in out, out
    assert "FINAL: root status FAILURE" in out  # keep_running_until_failure of a failure, by design
    assert warnings(out) == [], out  # no value read as a key, no starting value left out


def btcpp_counts(tmp_path: Path, xml: str, replacements: dict[str, str]) -> str:
    """Tick the export with some hrc nodes replaced by BT.CPP Scripts that count, so that what
    BT.CPP does with the loop is seen in the final status."""
    for old, new in replacements.items():
        assert old in xml, old
        xml = xml.replace(old, new)
    path = tmp_path / "counted.xml"
    path.write_text(xml)
    return checker(path, "--tick")


@pytest.mark.parametrize(
    ("expected", "final"), [("n == 3 &amp;&amp; last == 'c'", "SUCCESS"), ("n == 2", "FAILURE")]
)
def test_btcpp_pops_the_starting_list_as_hrc_does(tmp_path, expected, final):
    result, _ = go(
        "loop: {queue: '{q}', value: x, child: {append: {key: seen, value: '{x}'}}}", "{q: [a, b, c]}"
    )
    assert board(result)["seen"] == ["a", "b", "c"]  # what hrc does
    text = tree_text(
        "sequence: [{loop: {queue: '{q}', value: x, child: running}}, always_failure]", "{q: [a, b, c], n: 0}"
    )
    counting = {
        "<running />": '<Script code="n += 1; last := x" />',
        "<AlwaysFailure />": f'<ScriptCondition code="{expected}" />',
    }
    out = btcpp_counts(tmp_path, to_btcpp(load_tree_text(text)), counting)
    assert f"FINAL: root status {final}" in out, out


@pytest.mark.parametrize(("attempts", "runs", "ok"), [(5, 3, True), (2, 2, False)])
def test_btcpp_runs_the_repeat_until_pattern_as_hrc_does(tmp_path, attempts, runs, ok):
    loop = (
        f"repeat_until: {{attempts: {attempts}, children: [{{check: {{key: n, op: '>=', value: 3}}}}, BODY]}}"
    )
    body = "{sequence: [{append: {key: runs, value: 1}}, {length: {key: runs, count: n}}]}"
    result, _ = go(loop.replace("BODY", body), "{n: 0, runs: []}")
    assert result.ok == ok and len(board(result)["runs"]) == runs  # what hrc does
    text = tree_text(
        f"sequence: [{{force_success: {{child: {{{loop.replace('BODY', 'running')}}}}}}}, always_failure]",
        "{n: 0}",
    )
    counting = {
        '<check key="{n}" op="&gt;=" value="3" />': '<ScriptCondition code="n &gt;= 3" />',
        "<running />": '<Script code="n += 1" />',
        "<AlwaysFailure />": f'<ScriptCondition code="n == {runs}" />',  # as many bodies as hrc ran
    }
    out = btcpp_counts(tmp_path, to_btcpp(load_tree_text(text)), counting)
    assert "FINAL: root status SUCCESS" in out, out


# -- the shipped tree: hand parts over until the person has all of them ---------------------------
class Picky(Participant):
    """A person who asks for the parts in their own order (none that is not in it) and takes only
    the one they asked for."""

    name = "picky"

    def __init__(self, order: Sequence[str]):
        self.order = list(order)

    def request(self, parts: Sequence[str]) -> str | None:
        return next((p for p in self.order if p in parts), None)

    def accept(self, part: str, requested: str | None) -> bool:
        return part == requested

    def hand_accepts(self):
        return self.accept


def hand_over(person: Participant) -> tuple[RunResult, list[dict]]:
    tree = load_tree(TREES / "hand_over_until_done.yaml")
    log = io.StringIO()
    world = open_world(tree.scene, physics="kinematic")
    result = Runner(tree, world=world, log=log, provide={PARTICIPANT: person}).run(1, seed=0)
    return result, [json.loads(line) for line in log.getvalue().splitlines()]


def test_the_robot_hands_parts_over_until_the_person_has_all_of_them_refusals_included():
    result, events = hand_over(Picky(["roof_left", "base", "front_panel"]))
    episode = result.episodes[0]
    assert result.ok, episode.failure_message
    # the robot offers base, then front_panel: both refused, both offered again later
    assert episode.blackboard["refused"] == ["base", "front_panel"]
    assert episode.blackboard["parts_left"] == []
    assert episode.outcomes["handover"]["SUCCESS"] == 3
    assert episode.outcomes["handover"]["reasons"] == {"rejected": 2}
    taken = [e["part"] for e in events if e.get("event") == "participant" and e.get("action") == "request"]
    assert taken == ["roof_left", "roof_left", "roof_left", "base", "front_panel"]


def test_a_part_the_person_never_asks_for_fails_the_episode_after_the_last_round():
    result, events = hand_over(Picky(["base", "roof_left"]))
    episode = result.episodes[0]
    assert not result.ok and episode.stop_reason == "finished"
    assert episode.blackboard["parts_left"] == ["front_panel"]  # not reported as handed over
    assert episode.blackboard["refused"] == ["front_panel"]
    # the ninth round's request explains the failure: they ask for nothing more
    assert episode.failure_reason == "no_request"
    assert episode.failed_node == "/hand_over_until_done/until_all_taken/offer_next/request_part"
    assert episode.outcomes["repeat_until"] == {
        "SUCCESS": 0,
        "FAILURE": 1,
        "halted": 0,
        "reasons": {"condition": 1},
    }
    assert sum(1 for e in events if e.get("event") == "participant") == 3
