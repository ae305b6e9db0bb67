"""BehaviorTree.CPP XML read with where everything is, and the located documents made of it.

The reader (:mod:`.reader`) parses a file into :class:`Element` s, each with the line and column of
its start tag and of every attribute, and builds from them the same located document
(``hrc.source.YMap`` / ``YSeq``) that a YAML tree file gives, so that an error names the XML's
line and column::

    root = parse_xml(b'<root BTCPP_format="4">\n  <BehaviorTree ID="t"/>\n</root>', "t.xml")
    root.children[0].loc            # t.xml:2:3, the start tag
    root.where("BTCPP_format")      # t.xml:1:21, the attribute's value

DTDs and entities are refused: nothing in a file is expanded or fetched.
"""

from __future__ import annotations

import re
import xml.parsers.expat
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from hrc.errors import Diagnostic, Location, TreeError
from hrc.source import MAX_DEPTH, YMap, YSeq

__all__ = ["Element", "located_map", "located_seq", "parse_xml", "shifted", "walk"]

#: One attribute of a start tag, ``name = "value"``, matched where the last one ended (its value
#: skipped whole, so that a value holding ``x="`` is not taken for an attribute).
_ATTRIBUTE = re.compile(rb"""\s+([^\s=/>]+)\s*=\s*("[^"]*"|'[^']*')""")


@dataclass
class Element:
    tag: str
    attrs: dict[str, str]
    loc: Location
    attr_locs: dict[str, Location]
    children: list[Element] = field(default_factory=list)
    text: str = ""
    text_loc: Location | None = None

    def where(self, attr: str) -> Location:
        return self.attr_locs.get(attr, self.loc)


def parse_xml(data: bytes, file: str) -> Element:
    """The element tree of ``data``, each element and attribute located; DTDs are refused."""
    line_starts = [0] + [i + 1 for i, b in enumerate(data) if b == 0x0A]

    def loc_of(offset: int) -> Location:
        line = _bisect(line_starts, offset)
        return Location(file, line, offset - line_starts[line - 1] + 1)

    stack: list[Element] = []
    top: list[Element] = []
    parser = xml.parsers.expat.ParserCreate()  # the encoding its declaration names (UTF-8 without one)

    def refuse(*_: Any) -> int:
        message = "a DTD or entity declaration is not read (nothing is expanded)"
        raise _Refused(parser.CurrentByteIndex, message)

    def start(tag: str, attrs: dict[str, str]) -> None:
        offset = parser.CurrentByteIndex
        attr_locs: dict[str, Location] = {}
        pos = offset + 1 + len(tag.encode())  # one pass over the start tag, attribute by attribute
        while len(attr_locs) < len(attrs) and (found := _ATTRIBUTE.match(data, pos)) is not None:
            attr_locs.setdefault(found.group(1).decode("utf-8", "replace"), loc_of(found.start(2) + 1))
            pos = found.end()
        element = Element(tag, dict(attrs), loc_of(offset), attr_locs)
        if len(stack) >= MAX_DEPTH:  # as for YAML: no tree is that deep, and reading it would recurse
            raise _Refused(offset, f"elements nested deeper than {MAX_DEPTH}")
        (stack[-1].children if stack else top).append(element)
        stack.append(element)

    def end(_tag: str) -> None:
        stack.pop()

    def text(chunk: str) -> None:
        if stack:
            if stack[-1].text_loc is None:
                stack[-1].text_loc = loc_of(parser.CurrentByteIndex)
            stack[-1].text += chunk

    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = text
    parser.StartDoctypeDeclHandler = refuse
    parser.EntityDeclHandler = refuse
    parser.ExternalEntityRefHandler = refuse
    try:
        parser.Parse(data, True)
    except _Refused as exc:
        hint = "remove the <!DOCTYPE ...>" if "DTD" in exc.message else None
        raise TreeError([Diagnostic(loc_of(exc.offset), exc.message, hint)]) from None
    except xml.parsers.expat.ExpatError as exc:
        where = Location(file, exc.lineno, exc.offset + 1)
        message = xml.parsers.expat.ErrorString(exc.code)
        raise TreeError([Diagnostic(where, f"not well-formed XML: {message}")]) from None
    return top[0]


class _Refused(Exception):
    def __init__(self, offset: int, message: str):
        self.offset, self.message = offset, message


def _bisect(starts: list[int], offset: int) -> int:
    lo, hi = 0, len(starts)
    while lo + 1 < hi:
        mid = (lo + hi) // 2
        if starts[mid] <= offset:
            lo = mid
        else:
            hi = mid
    return lo + 1


# -- located YAML-like documents ------------------------------------------------------------------
def located_map(loc: Location, items: list[tuple[str, Any, Location]]) -> YMap:
    out = YMap.empty(loc)
    for key, value, where in items:
        out[key] = value
        out.key_locs[key] = where
        out.value_locs[key] = where
    return out


def located_seq(loc: Location, items: list[tuple[Any, Location]]) -> YSeq:
    out = YSeq(v for v, _ in items)
    out.loc, out.item_locs = loc, [where for _, where in items]
    return out


def shifted(value: Any, line: int, col: int) -> Any:
    """A YAML document read from an element's text, its locations moved to where the text is."""

    def move(loc: Location) -> Location:
        return Location(loc.file, loc.line + line - 1, loc.col + (col - 1 if loc.line == 1 else 0))

    if isinstance(value, YMap):
        out = YMap.empty(move(value.loc))
        for k, v in value.items():
            out[k] = shifted(v, line, col)
            if k in value.key_locs:
                out.key_locs[k] = move(value.key_locs[k])
            if k in value.value_locs:
                out.value_locs[k] = move(value.value_locs[k])
        return out
    if isinstance(value, YSeq):
        seq = YSeq(shifted(v, line, col) for v in value)
        seq.loc, seq.item_locs = move(value.loc), [move(loc) for loc in value.item_locs]
        return seq
    return value


def walk(element: Element) -> Iterator[Element]:
    """``element`` and every element inside it, depth first."""
    yield element
    for child in element.children:
        yield from walk(child)
