"""Property-based fuzzing of every untrusted text input: tree files (YAML and BT.CPP XML, with
thousands of digits and deep JSON among the pieces), participant profiles (and any ``name:``,
which must load as a plain file name or be refused), event logs for ``hrc replay``, ``--set``.

Each example mutates a shipped tree (``trees/*.yaml``), a shipped participant profile
(``orchestrator/hri/profiles/*.yaml``) or a ``--set`` value, as text (characters inserted,
replaced or deleted, control characters and huge numbers among them) or as YAML (one value
anywhere in the document replaced by another: NaN, infinities, 5000-digit integers, lists where a
name goes, non-string keys). Loading must then either succeed or raise the project's own error,
located at FILE:LINE:COL: never a traceback of another kind.

The default run is bounded and seeded (``derandomize=True``): the same examples every time, a few
seconds. The long run is marked ``fuzz`` and left out of the default selection; run it with::

    pytest -m fuzz -p no:cacheprovider tests/test_fuzz_inputs.py
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from hrc.errors import HrcError, InputError, LocatedError
from hrc.orchestrator.cli import _parse_set
from hrc.orchestrator.hri.participant import NAME_PATTERN, open_participant, profiles_dir
from hrc.orchestrator.monitor.replay import read_log
from hrc.orchestrator.treefile import builtin_trees_dir, load_tree, load_tree_text

TREES = {p.name: p.read_text(encoding="utf-8") for p in sorted(builtin_trees_dir().glob("*.yaml"))}
XML_TREES = {
    p.name: p.read_text(encoding="utf-8")
    for p in sorted((Path(__file__).resolve().parent / "data" / "btcpp").glob("*.xml"))
}
PROFILES = {p.name: p.read_text(encoding="utf-8") for p in sorted(profiles_dir().glob("*.yaml"))}

QUICK = settings(
    max_examples=150,
    derandomize=True,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
LONG = settings(
    max_examples=20_000,
    deadline=None,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)

# -- what a mutation puts in ---------------------------------------------------------------------

NASTY_TEXT = [
    "\x00", "\x07", "\x1b[31m", "\x7f", "\ufeff", "\ud7ff", "\t", "\r", "\n", "  ", ":", ": ", "- ",
    "{", "}", "[", "]", ",", "#", "&a ", "*a", "!!python/object:os.system ", "!foo ", "<<: ", '"', "'",
    "|", ">", "%YAML 1.1\n", "---\n", "...", "?", ".nan", ".inf", "-.inf", "1e309", "-1e309", "0x" + "f" * 40,
    "9" * 5000, "0o777", "1_000", "2024-01-01", "null", "~", "true", "{x}", "{ x }", "{}", "[]", "é",
]  # fmt: skip

HUGE = "HUGEINTEGER"  # written out as 5000 digits once dumped (hypothesis cannot print such an int)

scalars = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(min_value=-(10**30), max_value=10**30),
    st.sampled_from([10**400, -(10**400), HUGE]),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.sampled_from(["", "x" * 200, "\x1b[2J", "{part}", "{ bad }", "a.b", "sequence", "nan", "1e309"]),
)
values = st.recursive(
    scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=4),
        st.dictionaries(st.one_of(st.text(max_size=8), st.integers(), st.booleans()), inner, max_size=4),
    ),
    max_leaves=8,
)


@st.composite
def text_mutation(draw: st.DrawFn, text: str) -> str:
    """``text`` with a few characters inserted, replaced or deleted."""
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(text)))
        piece = draw(st.one_of(st.sampled_from(NASTY_TEXT), st.text(max_size=6)))
        cut = draw(st.integers(0, 8))
        text = text[:at] + piece + text[at + cut :]
    return text


def _paths(doc: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    out = [path]
    if isinstance(doc, dict):
        for key, value in doc.items():
            out += _paths(value, (*path, key))
    elif isinstance(doc, list):
        for i, value in enumerate(doc):
            out += _paths(value, (*path, i))
    return out


def _replace(doc: Any, path: tuple[Any, ...], new: Any) -> Any:
    if not path:
        return new
    head, rest = path[0], path[1:]
    copy: Any = dict(doc) if isinstance(doc, dict) else list(doc)
    copy[head] = _replace(doc[head], rest, new)
    return copy


@st.composite
def yaml_mutation(draw: st.DrawFn, text: str) -> str:
    """``text`` parsed, one value anywhere in it replaced (or a key added), dumped again."""
    doc = yaml.safe_load(text)
    for _ in range(draw(st.integers(1, 3))):
        paths = _paths(doc)
        path = draw(st.sampled_from(paths))
        target = doc
        for step in path:
            target = target[step]
        if isinstance(target, dict) and draw(st.booleans()):
            key = draw(st.one_of(st.text(max_size=8), st.integers(), st.sampled_from(["name", "type", "1"])))
            doc = _replace(doc, path, {**target, key: draw(values)})
        else:
            doc = _replace(doc, path, draw(values))
    try:
        return yaml.safe_dump(doc, sort_keys=False, allow_unicode=True).replace(HUGE, "9" * 5000)
    except yaml.YAMLError:
        return text


def mutated(sources: dict[str, str]) -> st.SearchStrategy[tuple[str, str]]:
    return st.sampled_from(sorted(sources)).flatmap(
        lambda name: st.tuples(
            st.just(name), st.one_of(text_mutation(sources[name]), yaml_mutation(sources[name]))
        )
    )


# -- what loading must do ------------------------------------------------------------------------


def assert_located(exc: BaseException, file: str) -> None:
    assert isinstance(exc, LocatedError), f"{type(exc).__name__} without a location: {exc}"
    assert exc.diagnostics
    for d in exc.diagnostics:
        assert d.location.file and d.location.line >= 1 and d.location.col >= 1, d
        assert str(d).isprintable() or all(line.isprintable() for line in str(d).split("\n")), d


XML_TEXT = [
    "<", ">", "</", "/>", "&", "&amp;", "&#0;", "<!DOCTYPE x>", '"', "'", "=", "json:", "json:{", "{", "}",
    "<Sequence>", "</Sequence>", "<SubTree ID='x'/>", "_skipIf='1' ", " msec='x' ", "<hrc>", "\x00",
    # numbers and nesting (issue 24): thousands of digits where a whole number goes, deep JSON
    f" msec='{'9' * 5000}' ", f" num_attempts='{'9' * 5000}' ", f"<hrc version='{'9' * 5000}'>",
    "json:" + "[" * 300, "json:" + "[" * 70 + "]" * 70, "<Sequence name='hrc_start'></Sequence>",
    f" success_count='-{'1' * 4400}' ", " a='1' b='2' c='3' " * 50,
]  # fmt: skip


@st.composite
def xml_mutation(draw: st.DrawFn, text: str) -> str:
    """``text`` with a few pieces of XML (or of nothing) inserted, replaced or deleted."""
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(text)))
        piece = draw(st.one_of(st.sampled_from(XML_TEXT), st.sampled_from(NASTY_TEXT), st.text(max_size=6)))
        cut = draw(st.integers(0, 12))
        text = text[:at] + piece + text[at + cut :]
    return text


def mutated_xml() -> st.SearchStrategy[tuple[str, str]]:
    names = st.sampled_from(sorted(XML_TREES))
    return names.flatmap(lambda n: st.tuples(st.just(n), xml_mutation(XML_TREES[n])))


_XML_DIR = tempfile.TemporaryDirectory(prefix="hrc-fuzz-xml-")


def check_xml_tree(name: str, text: str) -> None:
    path = Path(_XML_DIR.name) / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        load_tree(path)
    except HrcError as exc:
        assert_located(exc, name)


def check_tree(name: str, text: str) -> None:
    try:
        load_tree_text(text, name, base_dir=builtin_trees_dir())
    except HrcError as exc:
        assert_located(exc, name)


_PROFILE_DIR = tempfile.TemporaryDirectory(prefix="hrc-fuzz-")


def check_profile(name: str, text: str) -> None:
    path = Path(_PROFILE_DIR.name) / name
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        person = open_participant(str(path))
        # a name names folders under an experiment's --out and is printed: a plain file name only
        assert NAME_PATTERN.fullmatch(person.name), person.name
    except LocatedError as exc:
        assert_located(exc, name)
    except InputError as exc:  # e.g. an unknown model: said in one line, with the file's name
        assert str(path) in str(exc), exc


def check_set(key: str, text: str) -> None:
    try:
        _parse_set([f"{key}={text}"])
    except InputError as exc:
        assert str(exc).startswith(f"--set {key}"), exc
        assert str(exc).isprintable(), exc


NAMES = st.one_of(
    st.text(max_size=70),
    st.sampled_from(["../../../tmp/evil", "/tmp/evil", "..", ".", "a/b", "\x1b[31m", "x" * 65, "", "~", "é"]),
)


@st.composite
def named_profile(draw: st.DrawFn) -> tuple[str, str]:
    """A shipped profile whose ``name:`` is anything a user could write."""
    name = draw(st.sampled_from(sorted(PROFILES)))
    doc = yaml.safe_load(PROFILES[name])
    doc["name"] = draw(st.one_of(NAMES, values))
    try:
        return name, yaml.safe_dump(doc, allow_unicode=True).replace(HUGE, "9" * 5000)
    except yaml.YAMLError:
        return name, PROFILES[name]


def _event_log() -> str:
    from hrc.orchestrator import run

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "events.jsonl"
        run(load_tree("assembly_demo"), episodes=1, log=path)
        return path.read_text(encoding="utf-8")


LOG_TEXT = ['{"', '"}', "[" * 2000, "]", "NaN", "1e999", "9" * 5000, '"event":', '"t":', "\\u0000", "\\ud800"]


@st.composite
def log_mutation(draw: st.DrawFn, text: str) -> str:
    """An event log with a few pieces inserted, replaced or deleted, deep nesting among them."""
    for _ in range(draw(st.integers(1, 4))):
        at = draw(st.integers(0, len(text)))
        piece = draw(st.one_of(st.sampled_from(LOG_TEXT), st.sampled_from(NASTY_TEXT), st.text(max_size=6)))
        text = text[:at] + piece + text[at + draw(st.integers(0, 12)) :]
    return text


_LOG_DIR = tempfile.TemporaryDirectory(prefix="hrc-fuzz-log-")


def check_log(text: str) -> None:
    path = Path(_LOG_DIR.name) / "events.jsonl"
    path.write_text(text, encoding="utf-8", errors="surrogatepass")
    try:
        read_log(path)
    except LocatedError as exc:
        assert_located(exc, "events.jsonl")


set_values = st.one_of(
    st.text(max_size=20),
    st.sampled_from(NASTY_TEXT),
    values.map(lambda v: yaml.safe_dump(v, default_flow_style=True).strip().replace(HUGE, "9" * 5000)),
)


# -- the runs ------------------------------------------------------------------------------------


@QUICK
@given(mutated(TREES))
def test_mutated_trees_load_or_say_where(case: tuple[str, str]) -> None:
    check_tree(*case)


@settings(QUICK, max_examples=100)
@given(
    st.sampled_from(sorted(XML_TREES)).flatmap(lambda n: st.tuples(st.just(n), xml_mutation(XML_TREES[n])))
)
def test_mutated_xml_trees_load_or_say_where(case: tuple[str, str]) -> None:
    check_xml_tree(*case)


@settings(QUICK, max_examples=60)
@given(mutated(PROFILES))
def test_mutated_profiles_load_or_say_where(case: tuple[str, str]) -> None:
    check_profile(*case)


@settings(QUICK, max_examples=100)
@given(set_values)
def test_set_values_parse_or_are_refused(text: str) -> None:
    check_set("part", text)


@settings(QUICK, max_examples=60)
@given(named_profile())
def test_any_participant_name_loads_as_a_plain_name_or_says_where(case: tuple[str, str]) -> None:
    check_profile(*case)


EVENT_LOG = _event_log()


@settings(QUICK, max_examples=60)
@given(log_mutation(EVENT_LOG))
def test_mutated_event_logs_read_or_say_where(text: str) -> None:
    check_log(text)


@pytest.mark.fuzz
@LONG
@given(mutated(TREES))
def test_fuzz_trees_long(case: tuple[str, str]) -> None:
    check_tree(*case)


@pytest.mark.fuzz
@settings(LONG, max_examples=5_000)
@given(mutated_xml())
def test_fuzz_xml_trees_long(case: tuple[str, str]) -> None:
    check_xml_tree(*case)


@pytest.mark.fuzz
@settings(LONG, max_examples=5_000)
@given(mutated(PROFILES))
def test_fuzz_profiles_long(case: tuple[str, str]) -> None:
    check_profile(*case)


@pytest.mark.fuzz
@settings(LONG, max_examples=5_000)
@given(set_values)
def test_fuzz_set_long(text: str) -> None:
    check_set("part", text)


@pytest.mark.fuzz
@settings(LONG, max_examples=5_000)
@given(named_profile())
def test_fuzz_participant_names_long(case: tuple[str, str]) -> None:
    check_profile(*case)


@pytest.mark.fuzz
@settings(LONG, max_examples=5_000)
@given(log_mutation(EVENT_LOG))
def test_fuzz_event_logs_long(text: str) -> None:
    check_log(text)
