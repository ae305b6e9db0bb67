"""Subtrees at run time: port remapping, private keys per instance, included libraries."""

from __future__ import annotations

from conftest import DATA, run_yaml

from hrc.orchestrator import load_tree, run


def test_instances_have_private_keys_and_remapped_ports():
    result = run_yaml(
        """\
        version: 1
        blackboard: {total: none}
        subtrees:
          count:
            ports:
              label: {default: anonymous}
              result: {direction: out}
            root:
              sequence:
                - set: {key: scratch, value: "{label}"}
                - set: {key: result, value: "{scratch}"}
        root:
          sequence:
            - count: {label: first, result: a}
            - count: {result: b}
            - count: {label: "{total}", result: c}
        """
    )
    episode = result.episodes[0]
    assert result.ok
    assert (episode.blackboard["a"], episode.blackboard["b"], episode.blackboard["c"]) == (
        "first",
        "anonymous",
        "none",
    )
    # each instance's own keys live under its path and never leak into the parent's namespace
    assert "scratch" not in episode.blackboard
    assert episode.blackboard["/sequence/count/scratch"] == "first"
    assert episode.blackboard["/sequence/count#2/scratch"] == "anonymous"


def test_a_remapped_port_is_live_while_the_subtree_runs():
    result = run_yaml(
        """\
        version: 1
        blackboard: {ready: false}
        subtrees:
          wait_ready:
            ports: {flag: {}}
            root: {wait_for: {key: flag, value: true, op: "=="}}
        root:
          parallel:
            - wait_ready: {flag: "{ready}"}
            - sequence: [{wait: 0.1}, {set: {key: ready, value: true}}]
        """
    )
    assert result.ok and result.episodes[0].sim_time_s == 0.12


def test_included_library_subtrees_run():
    result = run(load_tree(DATA / "include" / "main.yaml"))
    assert result.ok and result.episodes[0].blackboard["last"] == "tray"
    assert result.episodes[0].outcomes["fetch"]["SUCCESS"] == 2


def test_diamond_includes_load_each_file_once(tmp_path):
    (tmp_path / "d.yaml").write_text("version: 1\nsubtrees:\n  leaf:\n    root: always_success\n")
    (tmp_path / "b.yaml").write_text("version: 1\ninclude: d.yaml\n")
    (tmp_path / "c.yaml").write_text("version: 1\ninclude: d.yaml\n")
    (tmp_path / "a.yaml").write_text("version: 1\ninclude: [b.yaml, c.yaml]\nroot: leaf\n")
    tree = load_tree(tmp_path / "a.yaml")
    assert list(tree.subtrees) == ["leaf"] and run(tree).ok
