"""Every case of docs/running.md's failure tables has a test: the exit codes, "What each failure
gets", "What bad or unsafe input gets" and "Signals and a failing log".

``COVERED`` maps the start of each row's first cell to the test (or tests) that show the row; a
row that gains no entry, an entry that matches no row any more, and a test that does not exist
fail here. The rows that had no test have theirs below. A row that cannot happen headless (a
writer killed with kill -9, a run killed while it saves) names the test that simulates it, as
its comment says.
"""

from __future__ import annotations

import ast
import json
import os
import stat
import sys
from functools import cache
from pathlib import Path

import pytest
from cli_run import hrc

from hrc.errors import FileError, UsageError
from hrc.orchestrator import load_tree_text, run

REPO = Path(__file__).resolve().parents[1]
DOC = REPO / "docs" / "running.md"

#: The header line of each table, by the name used below.
TABLES = {
    "exit codes": "| exit code | meaning |",
    "what each failure gets": "| failure | message (stderr) | exit | what is kept |",
    "bad or unsafe input": "| input | what you get | exit | kept |",
    "signals and a failing log": "| what happened | message | exit code | what is kept |",
}

#: Each table (``[name]``, as in ``TABLES``), then each row: the start of its first cell alone on a
#: line, and below it, indented, the test(s) that cover it (a line ``# ...``: a comment). A row takes the
#: longest start that it begins with (``1`` is not the entry of ``130``).
COVERED_TEXT = """
[exit codes]
0
    tests/test_runner.py::test_the_demo_tree_runs_to_success
1
    tests/test_cli.py::test_run_exit_code_1_when_an_episode_fails
    tests/test_runner.py::test_an_error_in_a_node_names_the_node_and_halts_the_others
    tests/test_learning_nodes.py::test_another_exception_from_a_learner_is_its_bug_every_episode_runs_and_the_exit_is_1
2
    tests/test_cli.py::test_run_invalid_tree_exit_2_with_diagnostics
    tests/test_cli.py::test_bad_input_exits_2_without_traceback
    tests/test_signals.py::test_hrc_run_with_a_log_on_a_full_disk_says_so_writes_the_report_and_exits_2
    tests/test_learning_nodes.py::test_hrc_run_exits_2_on_a_policy_error_names_the_node_and_writes_the_report
130
    tests/test_cli.py::test_ctrl_c_halts_the_tree_writes_the_report_and_exits_130
# parametrized over SIGINT, SIGTERM and SIGHUP
143
    tests/test_signals.py::test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report
129
    tests/test_signals.py::test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report

[what each failure gets]
`--report`/`--out` is a device
    tests/test_files.py::test_a_device_a_directory_or_a_symlink_as_report_is_refused_before_the_run
    tests/test_files.py::test_a_symlink_or_fifo_at_the_target_or_planted_for_the_temporary_file_is_never_followed
    tests/test_failure_table.py::test_an_out_that_is_a_directory_or_a_symlink_is_refused
`--report /dev/null`
    tests/test_files.py::test_dev_null_discards_without_replacing_the_device
`show`/`schema --out -`
    tests/test_files.py::test_dash_is_standard_output_for_show
`--log` to a pipe
    tests/test_failure_table.py::test_a_log_to_a_fifo_with_a_reader_is_written_to_it_in_place
    # --log /dev/stdout, a pipe to the test
    tests/test_cli.py::test_ctrl_c_halts_the_tree_writes_the_report_and_exits_130
`--log` to a directory
    tests/test_files.py::test_a_log_stream_is_written_in_place_like_a_shell_redirection
`--report ''`
    tests/test_files.py::test_a_device_a_directory_or_a_symlink_as_report_is_refused_before_the_run
    tests/test_failure_table.py::test_an_empty_report_name_is_refused_by_the_cli_and_from_python
disk full or folder read-only
    tests/test_files.py::test_a_full_disk_keeps_the_old_file_removes_the_temporary_one_and_exits_2
# kill -9 simulated: the litter of a process that has exited, and a live writer's kept
a writer killed mid-write
    tests/test_files.py::test_the_litter_of_a_killed_writer_is_removed_by_the_next_write
`--profile-dir` used by another run
    tests/test_profile_folder.py::test_a_second_run_on_a_locked_folder_fails_at_once_naming_the_folder_and_the_pid
`--profile-dir` is a file
    tests/test_profile_folder.py::test_a_profile_folder_that_cannot_be_written_is_refused_before_episode_1
    tests/test_failure_table.py::test_a_profile_folder_that_is_not_writable_is_refused_before_episode_1
# a save stopped at each of its steps, as kill -9 would leave it
a run killed while saving
    tests/test_profile_folder.py::test_kill_9_at_any_point_of_a_save_leaves_one_episode_s_set_and_the_next_run_cleans_up
a profile's `<name>.npz` is a symlink
    tests/test_profile_folder.py::test_a_symlink_where_a_policy_file_goes_is_refused_and_left_alone
a tree, include, participant or robot file that is a device
    tests/test_bounded_reads.py::test_a_device_a_fifo_proc_or_a_folder_as_tree_file_is_refused_at_once
a YAML file over 1 MB
    tests/test_source.py::test_huge_file_is_refused_before_parsing
a policy state that is truncated
    tests/test_bounded_reads.py::test_a_truncated_file_is_a_policy_state_error
    tests/test_bounded_reads.py::test_a_state_file_over_the_byte_cap_or_a_device_is_refused
    tests/test_learning_nodes.py::test_a_bad_profile_stops_the_run_before_it_starts
a policy state entry with an object
    tests/test_bounded_reads.py::test_object_arrays_and_odd_names_are_refused_unread
    tests/test_bounded_reads.py::test_a_header_claiming_a_huge_array_is_refused_before_anything_is_allocated
    tests/test_bounded_reads.py::test_a_deflate_bomb_is_refused_by_its_headers_and_a_lying_header_reads_no_further
a policy state's JSON
    tests/test_bounded_reads.py::test_bad_json_inside_a_state_is_a_policy_state_error
a policy raises `PolicyError` while the tree runs
    tests/test_learning_nodes.py::test_a_policy_error_in_learn_fails_the_episode_at_the_reward_node_and_stops_the_run_with_2
    tests/test_learning_nodes.py::test_hrc_run_exits_2_on_a_policy_error_names_the_node_and_writes_the_report
    tests/test_learning_nodes.py::test_demonstrate_and_pretrain_fail_at_their_node_naming_the_policy
    tests/test_learning_nodes.py::test_recover_fails_at_its_node_when_its_policy_refuses_the_reward
    tests/test_policy_api.py::test_a_learner_that_refuses_its_data_exits_2_as_the_page_shows
a policy raises any other exception
    tests/test_learning_nodes.py::test_another_exception_from_a_learner_is_its_bug_every_episode_runs_and_the_exit_is_1
    tests/test_learning_nodes.py::test_demonstrate_and_pretrain_fail_at_their_node_naming_the_policy

[bad or unsafe input]
a control character or NUL in a tree
    tests/test_untrusted_inputs.py::test_a_control_character_in_a_tree_is_a_located_error
    tests/test_untrusted_inputs.py::test_a_control_character_in_an_include_or_a_participant_file_exits_2
the same in a `--set` value
    tests/test_untrusted_inputs.py::test_a_bad_set_value_exits_2
an integer of more than ~4300 digits
    tests/test_untrusted_inputs.py::test_an_integer_of_5000_digits_is_refused_where_it_is
    tests/test_untrusted_inputs.py::test_a_bad_set_value_exits_2
`.nan`, `.inf`, `1e309`
    tests/test_untrusted_inputs.py::test_non_finite_numbers_are_refused_in_ports_and_policy_parameters
a subtree port whose `type` is not a name
    tests/test_untrusted_inputs.py::test_a_list_as_a_subtree_port_type_and_a_number_as_a_policy_key_are_located
an `include` that resolves outside
    tests/test_untrusted_inputs.py::test_includes_stay_in_the_trees_folder_unless_allowed
a name with escape codes
    tests/test_untrusted_inputs.py::test_names_in_errors_are_escaped_and_truncated
`--seed` < 0
    tests/test_untrusted_inputs.py::test_cli_numbers_are_bounded
a BT.CPP XML file with an integer of thousands of digits
    tests/test_xml_hostile.py::test_an_integer_of_thousands_of_digits_is_refused_at_its_attribute
    tests/test_xml_hostile.py::test_an_integer_of_thousands_of_digits_in_the_starting_blackboard_is_refused
    tests/test_xml_hostile.py::test_json_nested_too_deep_is_refused
    tests/test_xml_hostile.py::test_an_empty_start_sequence_is_refused_at_its_line
an XML file of very many attributes
    tests/test_xml_hostile.py::test_an_element_of_twenty_thousand_attributes_is_told_in_a_screen
    tests/test_xml_hostile.py::test_a_huge_tree_without_subtrees_is_not_said_to_expand_through_them
an XML file in another encoding
    tests/test_xml_hostile.py::test_a_file_in_the_encoding_its_declaration_names_is_read
a tree with skills (or other nodes that need a robot world) and no scene
    tests/test_needs.py::test_hrc_run_refuses_it_with_exit_2_and_validate_warns
    tests/test_needs.py::test_an_xml_tree_is_told_what_to_add_in_xml_terms
a participant's `name:` that is not a plain file name
    tests/test_experiment_setup.py::test_a_name_that_is_not_a_plain_file_name_is_refused_at_its_line
control characters in a log's tree name
    tests/test_monitor.py::test_a_logs_tree_name_and_file_name_reach_the_terminal_escaped
    tests/test_untrusted_inputs.py::test_file_names_from_the_command_line_reach_the_terminal_escaped
a line of a log for `hrc replay` nested
    tests/test_monitor.py::test_a_line_nested_past_the_interpreters_stack_is_named_at_its_place
a stray file named like the writer's temporary files
    tests/test_files.py::test_a_stray_name_like_a_temp_file_breaks_no_write_and_is_left_alone
an eIRL teacher's `choice_time_s`
    tests/test_teachers.py::test_a_bad_value_names_the_file_line_and_value
a policy state whose entries have other names
    tests/test_untrusted_inputs.py::test_a_policy_state_of_the_wrong_layout_is_said_in_words_not_as_a_python_error
a policy state that is a symlink
    tests/test_profile_folder.py::test_a_symlinked_policy_state_is_refused_as_a_symlink_not_read_as_a_bad_zip
`hrc experiment --out DIR` where an earlier run's `figures.json` is
    tests/test_failure_table.py::test_an_earlier_experiments_figures_are_said_to_be_replaced_and_kept_until_then
a NaN or infinite number in what a run reports
    tests/test_untrusted_inputs.py::test_reports_and_logs_are_strict_json_with_a_flag_for_non_finite_numbers

[signals and a failing log]
SIGINT / Ctrl-C during `hrc run`
    tests/test_signals.py::test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report
    tests/test_cli.py::test_ctrl_c_halts_the_tree_writes_the_report_and_exits_130
SIGTERM during `hrc run`
    tests/test_signals.py::test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report
SIGHUP during `hrc run`
    tests/test_signals.py::test_each_signal_in_a_tick_halts_the_tree_closes_the_episode_and_writes_the_report
any of the three during the profile save or the report write
    tests/test_signals.py::test_a_signal_during_the_profile_save_lets_the_save_finish_then_stops_with_the_report
    tests/test_signals.py::test_a_signal_while_the_report_is_written_lets_it_finish
any of the three during `hrc experiment` or `hrc sweep`
    tests/test_signals.py::test_a_signal_in_an_experiment_closes_the_episode_and_stops_the_experiment
    tests/test_signals.py::test_a_stopped_experiment_keeps_its_finished_units_and_resume_runs_the_rest
a unit of `hrc experiment` or `hrc sweep` raises
    tests/test_experiment_units.py::test_a_unit_that_raises_is_named_with_its_participant_and_seed_and_the_others_finish
`--resume DIR` on a folder with no run
    tests/test_experiment_units.py::test_resume_takes_the_runs_own_settings
a unit's file in `DIR/units/` made from other inputs
    tests/test_experiment_units.py::test_a_unit_run_on_other_inputs_is_not_taken_for_this_one
a fresh `--out DIR` where an earlier run left its units
    tests/test_experiment_units.py::test_a_fresh_run_never_overwrites_an_earlier_runs_units
`--ray HOST:PORT` where no Ray cluster answers
    tests/test_experiment_ray.py::test_a_cluster_that_is_not_there_is_said_at_once_and_nothing_is_written
    tests/test_failure_table.py::test_ray_not_installed_is_said_with_the_extra_to_install_before_anything_is_written
any of the three to an experiment's main pid alone
    tests/test_signals.py::test_an_experiment_signalled_on_its_main_pid_stops_its_workers
any of the three while `hrc` starts
    tests/test_signals.py::test_a_signal_before_the_command_has_started_stops_it_with_its_code
    tests/test_signals.py::test_the_launcher_catches_a_signal_while_the_cli_is_imported
a second signal while the first one's stop goes on
    tests/test_signals.py::test_a_second_signal_after_the_run_has_stopped_keeps_the_first_ones_code
a policy save at an episode's end cannot be written
    tests/test_profile_folder.py::test_a_full_disk_at_the_end_of_episode_1_exits_2_keeps_the_profile_and_frees_the_folder
    tests/test_profile_folder.py::test_a_full_disk_during_a_save_keeps_the_previous_set_and_leaves_no_litter
the profile, the report and the log all on a full disk
    tests/test_profile_folder.py::test_profile_report_and_log_all_on_a_full_disk_are_each_reported
the event log cannot be written
    tests/test_signals.py::test_hrc_run_with_a_log_on_a_full_disk_says_so_writes_the_report_and_exits_2
    tests/test_signals.py::test_a_failing_log_write_never_aborts_the_task_the_run_stops_after_the_episode
    tests/test_signals.py::test_a_log_whose_close_fails_is_a_log_error_too

"""


def covered() -> dict[str, dict[str, list[str]]]:
    """``COVERED_TEXT`` as {table: {the start of a row: [tests]}}."""
    tables: dict[str, dict[str, list[str]]] = {}
    entries: dict[str, list[str]] = {}
    tests: list[str] = []
    for line in COVERED_TEXT.splitlines():
        text = line.rstrip()
        if not text or text.lstrip().startswith("#"):
            continue
        if text.startswith("[") and text.endswith("]"):
            entries = tables.setdefault(text[1:-1], {})
        elif text.startswith(" "):
            tests.append(text.strip())
        else:
            assert text not in entries, f"{text!r} is listed twice"
            tests = entries[text] = []
    return tables


COVERED = covered()


def table_rows(text: str, header: str) -> list[str]:
    """The first cell of each row of the table under ``header`` (its separator line skipped)."""
    lines = text.splitlines()
    assert lines.count(header) == 1, f"docs/running.md has no single table {header!r}"
    rows = []
    for line in lines[lines.index(header) + 2 :]:
        if not line.startswith("|"):
            break
        rows.append(line[1:].split(" | ", 1)[0].strip())
    return rows


def entry_of(cell: str, entries: dict[str, list[str]]) -> str | None:
    """The longest start in ``entries`` that ``cell`` begins with."""
    starts = [start for start in entries if cell.startswith(start)]
    return max(starts, key=len) if starts else None


@cache
def names_in(path: str) -> frozenset[str]:
    """The test functions of a test file, at its top level or in its classes (read, not imported:
    some of them run experiments, which this test must not do)."""
    tree = ast.parse((REPO / path).read_text(), path)
    found = set()
    for node in tree.body:
        inside = node.body if isinstance(node, ast.ClassDef) else [node]
        for item in inside:
            if isinstance(item, ast.FunctionDef) and item.name.startswith("test_"):
                found.add(item.name)
    return frozenset(found)


def test_every_row_of_the_failure_tables_names_its_test():
    text = DOC.read_text()
    assert set(COVERED) == set(TABLES)
    missing, unused = [], []
    for table, header in TABLES.items():
        entries = COVERED[table]
        used = set()
        for cell in table_rows(text, header):
            entry = entry_of(cell, entries)
            if entry is None:
                missing.append(f"{table}: {cell[:80]}")
            used.add(entry)
        unused += [f"{table}: {start}" for start in entries if start not in used]
    assert not missing, "rows of docs/running.md with no test in COVERED:\n" + "\n".join(missing)
    assert not unused, "entries of COVERED that match no row of docs/running.md:\n" + "\n".join(unused)


def test_every_test_named_exists():
    wrong = []
    for entries in COVERED.values():
        for start, tests in entries.items():
            if not tests:
                wrong.append(f"(none, for the row {start!r})")
            for test in tests:
                path, _, name = test.partition("::")
                if not (REPO / path).is_file() or name not in names_in(path):
                    wrong.append(test)
    assert not wrong, "tests named in COVERED that do not exist:\n" + "\n".join(wrong)


def test_the_exit_code_table_lists_the_codes_hrc_exits_with():
    from hrc.orchestrator.stopping import SIGNALS

    codes = table_rows(DOC.read_text(), TABLES["exit codes"])
    assert codes == ["0", "1", "2", *(str(code) for _reason, code in SIGNALS.values())]


# -- the rows that had no test ----------------------------------------------------------------------

TREE = "version: 1\nroot: always_success\n"


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    path = tmp_path / "t.yaml"
    path.write_text(TREE)
    return path


def test_a_log_to_a_fifo_with_a_reader_is_written_to_it_in_place(tmp_path, tree, capsys):
    fifo = tmp_path / "events"
    os.mkfifo(fifo)
    reader = os.open(fifo, os.O_RDONLY | os.O_NONBLOCK)  # someone reads: the run writes to it
    try:
        code, _, err = hrc(capsys, "run", str(tree), "--quiet", "--log", str(fifo))
        data = os.read(reader, 1 << 16)  # a tree of one node logs far less than a pipe holds
    finally:
        os.close(reader)
    assert code == 0, err
    events = [json.loads(line) for line in data.decode().splitlines()]
    assert events[0]["event"] == "episode_start" and events[-1]["event"] == "episode_end"
    assert stat.S_ISFIFO(os.lstat(fifo).st_mode)  # nothing was put in its place


def test_an_empty_report_name_is_refused_by_the_cli_and_from_python(tree, capsys):
    code, out, err = hrc(capsys, "run", str(tree), "--report", "")
    assert code == 2 and "hrc: error: --report needs a file name, got ''" in err and "episode" not in out
    result = run(load_tree_text(TREE))
    with pytest.raises(FileError, match=r"^cannot write the report: the file name is empty$"):
        result.write_report("")


def test_an_out_that_is_a_directory_or_a_symlink_is_refused(tmp_path, capsys):
    elsewhere = tmp_path / "elsewhere.json"
    elsewhere.write_text("keep me")
    (tmp_path / "link.json").symlink_to(elsewhere)
    for target, kind in ((tmp_path, "directory"), (tmp_path / "link.json", "symlink")):
        code, _, err = hrc(capsys, "schema", "--out", str(target))
        assert code == 2 and f"cannot write {target}: it is a {kind}" in err, err
    assert (tmp_path / "link.json").is_symlink() and elsewhere.read_text() == "keep me"


LEARNING = """\
version: 1
policies:
  p: {kind: fixed, option: a}
root:
  choose: {policy: p, children: [always_success: {name: a}, always_success: {name: b}]}
"""


def test_a_profile_folder_that_is_not_writable_is_refused_before_episode_1(tmp_path, capsys, monkeypatch):
    tree = tmp_path / "t.yaml"
    tree.write_text(LEARNING)
    folder = tmp_path / "profile"
    folder.mkdir()
    real_access = os.access

    def access(path, mode, *args, **kwargs):  # root writes anywhere: say what a user would be told
        if Path(path) == folder and mode & os.W_OK:
            return False
        return real_access(path, mode, *args, **kwargs)

    monkeypatch.setattr(os, "access", access)
    code, out, err = hrc(capsys, "run", str(tree), "--profile-dir", str(folder))
    assert code == 2 and f"profile folder {folder}: is not writable" in err and "episode" not in out, err
    assert list(folder.iterdir()) == []


def test_an_earlier_experiments_figures_are_said_to_be_replaced_and_kept_until_then(
    tmp_path, capsys, monkeypatch
):
    from hrc.orchestrator.cli import experiment as command

    out = tmp_path / "out"
    out.mkdir()
    (out / "figures.json").write_text('{"earlier": true}\n')
    seen: list[bool] = []

    def stop_at_once(*args, **kwargs):  # the run itself is the experiments' tests' to run
        seen.append(json.loads((out / "figures.json").read_text()) == {"earlier": True})
        raise UsageError("stopped by the test")

    monkeypatch.setattr(command, "run_experiment", stop_at_once)
    code, _, err = hrc(capsys, "experiment", "erao", "--quick", "--out", str(out))
    assert code == 2 and "stopped by the test" in err
    assert f"hrc: warning: {out / 'figures.json'} of an earlier run is replaced when this one ends" in err
    assert seen == [True] and json.loads((out / "figures.json").read_text()) == {"earlier": True}


def test_ray_not_installed_is_said_with_the_extra_to_install_before_anything_is_written(
    tmp_path, capsys, monkeypatch
):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    out = tmp_path / "out"
    code, _, err = hrc(capsys, "experiment", "erao", "--quick", "--out", str(out), "--ray", "127.0.0.1:6399")
    assert code == 2 and "--ray needs Ray: pip install 'hrc-orchestrator[ray]'" in err, err
    assert not out.exists()
