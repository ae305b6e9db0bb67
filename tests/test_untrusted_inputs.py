"""Untrusted input ends in hrc's own located error (exit 2), never a traceback; unsafe values are
refused (issue 10, deliverables 5 and 6). The fuzzing of the same inputs is tests/test_fuzz_inputs.py."""

from __future__ import annotations

import json
import math

import pytest
from cli_run import hrc

from hrc.errors import Diagnostic, Location, TreeError, did_you_mean, shown
from hrc.orchestrator.runner import dumps_json
from hrc.orchestrator.treefile import load_tree, load_tree_text
from hrc.policies.policy import Param


def located(text: str, **kw) -> TreeError:
    with pytest.raises(TreeError) as info:
        load_tree_text(text, "t.yaml", **kw)
    return info.value


@pytest.mark.parametrize("char", ["\x07", "\x00", "\x1b", "\x7f"])
def test_a_control_character_in_a_tree_is_a_located_error(char):
    err = located(f"version: 1\nroot: a{char}\n")
    d = err.diagnostics[0]
    assert (d.location.line, d.location.col) == (2, 8)
    assert "control character" in d.message and repr(char) in d.message


def test_a_control_character_in_an_include_or_a_participant_file_exits_2(tmp_path, capsys):
    (tmp_path / "sub.yaml").write_bytes(b"version: 1\nsubtrees: {}\x00\n")
    (tmp_path / "t.yaml").write_text("version: 1\ninclude: sub.yaml\nroot: always_success\n")
    code, _, err = hrc(capsys, "validate", str(tmp_path / "t.yaml"))
    assert code == 2 and "sub.yaml:2:13: error: control character '\\x00'" in err
    (tmp_path / "p.yaml").write_bytes(b"model: erao\nname: x\x07\n")
    code, _, err = hrc(capsys, "run", "--participant", str(tmp_path / "p.yaml"))
    assert code == 2 and "p.yaml:2:8: error: control character" in err and "Traceback" not in err


@pytest.mark.parametrize("value", ["a\x07", "9" * 5000])
def test_a_bad_set_value_exits_2(capsys, value):
    code, _, err = hrc(capsys, "run", "--set", f"part={value}")
    assert code == 2 and err.startswith("hrc: error: --set part:"), err
    assert "(at column " in err and "Traceback" not in err and "\x07" not in err


def test_an_integer_of_5000_digits_is_refused_where_it_is():
    err = located("version: 1\nroot:\n  wait: {seconds: " + "9" * 5000 + "}\n")
    assert err.diagnostics[0].location.line == 3 and "number too large" in err.diagnostics[0].message
    err = located("version: 1\nblackboard: {n: 0x" + "f" * 5000 + "}\nroot: always_success\n")
    assert "number too large" in str(err)


def test_a_list_as_a_subtree_port_type_and_a_number_as_a_policy_key_are_located():
    err = located("version: 1\nsubtrees:\n  s:\n    ports: {p: {type: [a]}}\n    root: always_success\n")
    assert "unknown port type ['a']" in str(err) and err.diagnostics[0].location.line == 4
    err = located("version: 1\npolicies:\n  p: {kind: erao, 1: x}\nroot: always_success\n")
    assert "unknown parameter '1' of policy kind 'erao'" in str(err)


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1e309", "1" + "0" * 400])
def test_non_finite_numbers_are_refused_in_ports_and_policy_parameters(value):
    err = located(f"version: 1\nroot:\n  timeout:\n    seconds: {value}\n    child: always_success\n")
    assert "finite number" in str(err) and err.diagnostics[0].location.line == 4
    err = located(f"version: 1\npolicies:\n  p: {{kind: erao, alpha: {value}}}\nroot: always_success\n")
    assert "finite number" in str(err) and err.diagnostics[0].location.line == 3
    assert Param("a", float, 0.1).check(float("nan")) is not None
    assert Param("a", float, 0.1).check(0.5) is None


def test_an_exponent_without_a_dot_is_a_number():
    tree = load_tree_text("version: 1\nblackboard: {x: 1e-3}\nroot: always_success\n")
    assert tree.blackboard["x"] == 0.001


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--seed", "-1"], "expected a seed from 0"),
        (["--report", ""], "--report needs a file name"),
        (["--log", ""], "--log needs a file name"),
        (["--period", "1e-300"], "expected a period from 0.001 to 1 seconds"),
        (["--period", "5"], "expected a period from 0.001 to 1 seconds"),
        (["--time-limit", "1e300"], "at most 1e+09 seconds"),
        (["--episodes", "100000000"], "at most 1000000 episodes"),
    ],
)
def test_cli_numbers_are_bounded(capsys, args, message):
    code, _, err = hrc(capsys, "run", *args)
    assert code == 2 and message in err and "Traceback" not in err


def test_reports_and_logs_are_strict_json_with_a_flag_for_non_finite_numbers():
    text = dumps_json({"reward": float("nan"), "values": [1.0, float("inf")], "ok": 2.5})
    data = json.loads(text, parse_constant=lambda c: pytest.fail(f"{c} is not JSON"))
    assert data == {"reward": None, "reward_nonfinite": True, "values": [1.0, None], "ok": 2.5}
    assert dumps_json({"a": 1.5}) == json.dumps({"a": 1.5})  # the common case is unchanged
    assert not math.isnan(json.loads(dumps_json(float("-inf"))) or 0.0)


def test_includes_stay_in_the_trees_folder_unless_allowed(tmp_path, capsys):
    (tmp_path / "env").write_text("AWS_SECRET_ACCESS_KEY: hunter2\n")
    (tmp_path / "sub").mkdir()
    tree = tmp_path / "sub" / "t.yaml"
    tree.write_text("version: 1\ninclude: ../env\nroot: always_success\n")
    code, _, err = hrc(capsys, "validate", str(tree))
    assert code == 2 and "t.yaml:2:10: error: include '../env' is outside the tree's folder" in err
    assert "AWS_SECRET" not in err and "hunter2" not in err
    code, _, err = hrc(capsys, "validate", "--allow-include-outside", str(tree))
    assert code == 2 and "unknown section 'AWS_SECRET_ACCESS_KEY'" in err  # read, since allowed
    (tmp_path / "sub" / "lib.yaml").write_text("version: 1\nsubtrees: {}\n")
    tree.write_text("version: 1\ninclude: lib.yaml\nroot: always_success\n")
    load_tree(tree)  # beside the tree: fine


def test_names_in_errors_are_escaped_and_truncated():
    err = located('version: 1\nroot: "evil\\e[2J' + "x" * 100 + '"\n')
    message = err.diagnostics[0].message
    assert "\x1b" not in str(err) and "\\x1b[2J" in message and "…" in message
    assert len(message) < 120
    assert did_you_mean(1, ["a"]) is None and did_you_mean("x" * 10_000, ["x"]) is None  # type: ignore[arg-type]
    assert shown("a" * 61) == "a" * 59 + "…"
    assert "\x07" not in str(Diagnostic(Location("f", 1, 1), "bell \x07", "hint \x1b"))


def test_file_names_from_the_command_line_reach_the_terminal_escaped(tmp_path, capsys):
    from cli_run import hrc

    bad = tmp_path / "tree\x1b[31m\x07.yaml"
    bad.write_text("version: 1\nname: t\nroot: {nonsense: {}}\n")
    for args in (("validate", str(bad)), ("validate", str(tmp_path / "gone\x1b[2J.yaml"))):
        code, out, err = hrc(capsys, *args)
        assert code == 2 and err and "\x1b" not in out + err and "\x07" not in out + err, err
        assert "\\x1b" in err  # shown, escaped, where the name was


def test_printable_escapes_every_line_and_keeps_the_breaks():
    import doctest

    from hrc import errors

    assert doctest.testmod(errors).failed == 0
    assert errors.printable("a\nb\tc\x1b") == "a\nb\\tc\\x1b"


def test_a_policy_state_of_the_wrong_layout_is_said_in_words_not_as_a_python_error(tmp_path):
    import numpy as np
    import pytest

    from hrc.policies.erao import EraoLayer
    from hrc.policies.store import PolicyStateError, load_state, save_state

    class Odd(EraoLayer):  # writes 'options' as a number: loading it once raised TypeError's words
        def state(self):
            return {**super().state(), "options": 5, "q": np.zeros((7, 1))}

    path = tmp_path / "adjustment.npz"
    save_state(path, Odd(layer="high"))
    with pytest.raises(PolicyStateError) as info:
        load_state(path, EraoLayer(layer="high"))
    message = str(info.value)
    assert message.startswith(f"{path}: not a state of kind 'erao' this hrc can read")
    assert "remove the file" in message
    assert "TypeError" not in message and "object is not iterable" not in message
