"""Safe YAML loading: locations, syntax errors, and hostile files refused quickly."""

from __future__ import annotations

import pytest

from hrc.orchestrator import TreeError, load_tree
from hrc.source import MAX_FILE_BYTES, YMap, load_yaml_text


def test_values_remember_their_lines():
    doc = load_yaml_text("version: 1\nroot:\n  sequence:\n    - wait: {seconds: 1}\n", "f.yaml")
    assert isinstance(doc, YMap)
    assert doc.key_locs["root"].line == 2
    seq = doc["root"]["sequence"]
    assert seq.item_locs[0].line == 4 and seq.item_locs[0].col == 7


def test_syntax_error_names_file_line_and_column():
    with pytest.raises(TreeError) as info:
        load_yaml_text("version: 1\nroot:\n  sequence: [a, b\n", "broken.yaml")
    (diag,) = info.value.diagnostics
    assert diag.location.file == "broken.yaml"
    assert diag.location.line == 4  # the flow sequence is still open at the end of the file
    assert "YAML syntax error" in diag.message


def test_tab_indentation_is_a_clear_syntax_error():
    with pytest.raises(TreeError) as info:
        load_yaml_text("root:\n\tsequence: []\n", "tabs.yaml")
    assert str(info.value).startswith("tabs.yaml:2:1: error: YAML syntax error")


def test_python_object_tags_are_refused_and_never_constructed(tmp_path):
    marker = tmp_path / "pwned"
    text = f"version: 1\nroot: !!python/object/apply:os.system ['touch {marker}']\n"
    with pytest.raises(TreeError) as info:
        load_yaml_text(text, "evil.yaml")
    assert "tag:yaml.org,2002:python/object/apply:os.system" in str(info.value)
    assert "not allowed" in str(info.value)
    assert not marker.exists()


def test_custom_tags_are_refused():
    with pytest.raises(TreeError, match="YAML tag '!include' is not allowed"):
        load_yaml_text("root: !include other.yaml\n", "t.yaml")


def test_duplicate_keys_are_errors_not_silently_dropped():
    with pytest.raises(TreeError) as info:
        load_yaml_text("name: a\nversion: 1\nname: b\n", "dup.yaml")
    assert str(info.value.diagnostics[0]).startswith(
        "dup.yaml:3:1: error: duplicate key 'name' (first at line 1)"
    )


def test_billion_laughs_is_refused_fast_and_small():
    levels = ['a: &a ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, 9):
        prev, cur = chr(ord("a") + i - 1), chr(ord("a") + i)
        levels.append(f"{cur}: &{cur} [" + ",".join([f"*{prev}"] * 9) + "]")
    text = "\n".join(levels) + "\n"
    assert len(text) < 1200
    with pytest.raises(TreeError) as info:
        load_yaml_text(text, "lol.yaml")
    assert "expands to more than" in str(info.value) or "too many alias uses" in str(info.value)


def test_many_aliases_are_refused():
    text = "a: &a x\nb: [" + ", ".join(["*a"] * 300) + "]\n"
    with pytest.raises(TreeError, match="too many alias uses"):
        load_yaml_text(text, "aliases.yaml")


def test_deep_nesting_is_refused():
    with pytest.raises(TreeError, match="nesting deeper than"):
        load_yaml_text("a: " + "[" * 500 + "]" * 500 + "\n", "deep.yaml")


def test_huge_file_is_refused_before_parsing(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_text("# " + "x" * (MAX_FILE_BYTES + 10) + "\n")
    with pytest.raises(TreeError, match=r"file is \d+ bytes, larger than"):  # from its size alone
        load_tree(path)


def test_missing_file_is_a_diagnostic(tmp_path):
    with pytest.raises(TreeError, match="cannot read file"):
        load_tree(tmp_path / "nope.yaml")


def test_binary_file_is_a_diagnostic(tmp_path):
    path = tmp_path / "bin.yaml"
    path.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(TreeError, match="not UTF-8"):
        load_tree(path)


def test_unquoted_dates_stay_text():
    assert load_yaml_text("d: 2026-12-12\n", "t.yaml")["d"] == "2026-12-12"
