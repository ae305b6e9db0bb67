"""Safe YAML loading that remembers where every value came from.

Tree files are read with PyYAML's *safe* composer only: no Python-object tags, no custom tags,
nothing is ever evaluated. The composed node graph is turned into plain Python values —
:class:`YMap` (a dict) and :class:`YSeq` (a list) carry the :class:`~hrc.errors.Location`
of themselves, of their keys and of their items — so that later stages can point at the exact
line of a bad value.

Hostile or accidental blow-ups are refused quickly and in bounded memory: files larger than
``MAX_FILE_BYTES``, nesting deeper than ``MAX_DEPTH``, more than ``MAX_ALIASES`` alias uses, or a
document that expands (through aliases) to more than ``MAX_NODES`` values. PyYAML's own
``safe_load`` would happily return a 1 kB "billion laughs" file whose expansion needs gigabytes.

>>> doc = load_yaml_text("root:\\n  sequence: []\\n", "demo.yaml")
>>> doc.key_locs["root"].line
1
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from hrc.errors import Diagnostic, FileError, Location, TreeError
from hrc.files import read_bytes

MAX_FILE_BYTES = 1_000_000
MAX_DEPTH = 64
MAX_ALIASES = 256
MAX_NODES = 200_000
#: Integers past this (about 4300 decimal digits) cannot even be printed by Python; refused.
MAX_INT_BITS = 14_000

_SCALAR_TAGS = {
    "tag:yaml.org,2002:str",
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_TIMESTAMP = "tag:yaml.org,2002:timestamp"
_SEQ = "tag:yaml.org,2002:seq"
_MAP = "tag:yaml.org,2002:map"


class YMap(dict):
    """A YAML mapping with the location of itself (``loc``), its keys and its values."""

    loc: Location
    key_locs: dict[Any, Location]
    value_locs: dict[Any, Location]

    def where(self, key: Any) -> Location:
        """The location of ``key``'s value, falling back to the key, then the mapping."""
        return self.value_locs.get(key) or self.key_locs.get(key) or self.loc

    @classmethod
    def empty(cls, loc: Location) -> YMap:
        """An empty mapping at ``loc`` (what a missing or malformed section reads as)."""
        out = cls()
        out.loc, out.key_locs, out.value_locs = loc, {}, {}
        return out


class YSeq(list):
    """A YAML sequence with the location of itself (``loc``) and of each item."""

    loc: Location
    item_locs: list[Location]

    def where(self, index: int) -> Location:
        """The location of item ``index``."""
        return self.item_locs[index] if 0 <= index < len(self.item_locs) else self.loc


def plain(value: Any) -> Any:
    """``value`` with its mappings and sequences as plain ``dict`` and ``list`` (no locations).

    >>> plain(load_yaml_text("a: [1, {b: 2}]", "f.yaml"))
    {'a': [1, {'b': 2}]}
    """
    if isinstance(value, dict):
        return {k: plain(v) for k, v in value.items()}
    if isinstance(value, list):
        return [plain(v) for v in value]
    return value


def location_of(value: Any, default: Location) -> Location:
    """The location of a mapping or sequence value, or ``default`` for a scalar."""
    return getattr(value, "loc", default)


class _Refused(Exception):
    def __init__(self, mark: Any, message: str, hint: str | None = None):
        self.mark, self.message, self.hint = mark, message, hint


class _BoundedLoader(yaml.SafeLoader):
    """SafeLoader's composer with a bound on alias uses and nesting depth; ``1e-3`` is a number
    (as in YAML 1.2), not the text YAML 1.1 reads, so that ``1e309`` is an infinity that numeric
    ports refuse rather than a string."""

    def __init__(self, stream: str):
        super().__init__(stream)
        self.alias_uses = 0
        self.depth = 0

    def compose_node(self, parent: Any, index: Any) -> Any:
        if self.check_event(yaml.AliasEvent):
            self.alias_uses += 1
            if self.alias_uses > MAX_ALIASES:
                raise _Refused(
                    self.peek_event().start_mark,
                    f"too many alias uses (more than {MAX_ALIASES})",
                    "tree files rarely need aliases; use a subtree to repeat structure",
                )
        self.depth += 1
        try:
            if self.depth > MAX_DEPTH:
                raise _Refused(self.peek_event().start_mark, f"nesting deeper than {MAX_DEPTH} levels")
            return super().compose_node(parent, index)
        finally:
            self.depth -= 1


_BoundedLoader.add_implicit_resolver(
    "tag:yaml.org,2002:float", re.compile(r"^[-+]?[0-9][0-9_]*[eE][-+]?[0-9]+$"), list("-+0123456789")
)


def _loc(file: str, mark: Any) -> Location:
    return Location(file, mark.line + 1, mark.column + 1)


class _Converter:
    def __init__(self, loader: _BoundedLoader, file: str):
        self.loader = loader
        self.file = file
        self.count = 0
        self.diagnostics: list[Diagnostic] = []

    def convert(self, node: yaml.Node) -> Any:
        self.count += 1
        if self.count > MAX_NODES:
            raise _Refused(
                node.start_mark,
                f"the document expands to more than {MAX_NODES} values",
                "this is usually an alias/anchor bomb; write the structure out or use a subtree",
            )
        loc = _loc(self.file, node.start_mark)
        if isinstance(node, yaml.ScalarNode):
            if node.tag in _SCALAR_TAGS:
                try:
                    value = self.loader.construct_object(node)
                    if isinstance(value, int) and value.bit_length() > MAX_INT_BITS:
                        raise ValueError("too large")  # 0x... is read, but cannot be printed
                    return value
                except ValueError:  # Python refuses to convert integers of more than 4300 digits
                    self.diagnostics.append(
                        Diagnostic(
                            loc,
                            f"number too large ({len(node.value)} characters)",
                            "write a number of at most a few dozen digits",
                        )
                    )
                    return None
            if node.tag == _TIMESTAMP:  # an unquoted date stays the text the user wrote
                return node.value
            self.diagnostics.append(
                Diagnostic(
                    loc, f"YAML tag '{node.tag}' is not allowed", "tree files use plain YAML values only"
                )
            )
            return None
        if isinstance(node, yaml.SequenceNode):
            if node.tag != _SEQ:
                self.diagnostics.append(Diagnostic(loc, f"YAML tag '{node.tag}' is not allowed"))
            seq = YSeq()
            seq.loc = loc
            seq.item_locs = []
            for item in node.value:
                seq.append(self.convert(item))
                seq.item_locs.append(_loc(self.file, item.start_mark))
            return seq
        assert isinstance(node, yaml.MappingNode)
        if node.tag != _MAP:
            self.diagnostics.append(Diagnostic(loc, f"YAML tag '{node.tag}' is not allowed"))
        result = YMap()
        result.loc = loc
        result.key_locs = {}
        result.value_locs = {}
        for key_node, value_node in node.value:
            key_loc = _loc(self.file, key_node.start_mark)
            if key_node.tag == "tag:yaml.org,2002:merge":
                self.diagnostics.append(
                    Diagnostic(key_loc, "merge keys ('<<') are not supported", "write the keys out")
                )
                continue
            if not isinstance(key_node, yaml.ScalarNode):
                self.diagnostics.append(Diagnostic(key_loc, "a mapping key must be a plain value"))
                continue
            key = self.convert(key_node)
            if key in result:
                first = result.key_locs[key]
                self.diagnostics.append(
                    Diagnostic(
                        key_loc,
                        f"duplicate key '{key}' (first at line {first.line})",
                        "YAML would silently keep only the last one; remove or rename one",
                    )
                )
                continue
            result[key] = self.convert(value_node)
            result.key_locs[key] = key_loc
            result.value_locs[key] = _loc(self.file, value_node.start_mark)
        return result


def load_yaml_text(text: str, file: str) -> Any:
    """Parse one YAML document from ``text``; ``file`` names it in diagnostics.

    Raises :class:`~hrc.errors.TreeError` on a syntax error or a refused document.
    An empty document is ``None``.
    """
    if len(text.encode("utf-8", errors="replace")) > MAX_FILE_BYTES:
        raise TreeError(
            [Diagnostic(Location(file, 1, 1), f"file is larger than {MAX_FILE_BYTES} bytes; refused")]
        )
    try:
        loader = _BoundedLoader(text)  # its reader refuses control characters at once
    except yaml.reader.ReaderError as exc:
        raise TreeError([_unprintable(text, file, exc)]) from None
    try:
        node = loader.get_single_node()
        if node is None:
            return None
        converter = _Converter(loader, file)
        value = converter.convert(node)
    except _Refused as refused:
        raise TreeError([Diagnostic(_loc(file, refused.mark), refused.message, refused.hint)]) from None
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        loc = _loc(file, mark) if mark is not None else Location(file, 1, 1)
        message = "YAML syntax error: " + (exc.problem or str(exc))
        if exc.context:
            message += f" ({exc.context})"
        hint = "check the indentation and that every ':' in a value is quoted"
        raise TreeError([Diagnostic(loc, message, hint)]) from None
    except yaml.YAMLError as exc:
        raise TreeError([Diagnostic(Location(file, 1, 1), f"YAML error: {exc}")]) from None
    except RecursionError:
        raise TreeError([Diagnostic(Location(file, 1, 1), "YAML nesting too deep; refused")]) from None
    finally:
        loader.dispose()
    if converter.diagnostics:
        raise TreeError(converter.diagnostics)
    return value


def _unprintable(text: str, file: str, exc: yaml.reader.ReaderError) -> Diagnostic:
    """The located diagnostic of a character YAML does not allow (a control character, NUL)."""
    position = exc.position if isinstance(exc.position, int) and 0 <= exc.position <= len(text) else 0
    line = text.count("\n", 0, position) + 1
    col = position - (text.rfind("\n", 0, position) + 1) + 1
    char = exc.character
    shown = repr(chr(char)) if isinstance(char, int) else repr(char)
    return Diagnostic(
        Location(file, line, col),
        f"control character {shown} is not allowed in YAML",
        "remove it; in a double-quoted string write an escape such as \\t instead",
    )


def load_yaml_file(path: str | Path, display: str | None = None) -> Any:
    """Read and parse the YAML file at ``path`` (see :func:`load_yaml_text`).

    At most ``MAX_FILE_BYTES`` are read, whatever ``stat`` says; a device, a FIFO or a file of
    ``/proc`` is refused before anything is read (:func:`hrc.files.read_bytes`)."""
    path = Path(path)
    name = display or str(path)
    try:
        data = read_bytes(path, MAX_FILE_BYTES, "YAML file")
    except FileError as exc:
        why = str(exc).removeprefix(f"{path}: ").removeprefix(f"cannot read {path}: ")
        message = why if why.startswith("file is") else f"cannot read file: {why}"
        raise TreeError([Diagnostic(Location(name, 1, 1), message)]) from None
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise TreeError(
            [Diagnostic(Location(name, 1, 1), f"file is not UTF-8 text ({exc.reason})")]
        ) from None
    return load_yaml_text(text, name)
