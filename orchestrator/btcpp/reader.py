"""Reading BehaviorTree.CPP v4 XML — as Groot2 saves it, or as ``hrc show --format btcpp`` writes it.

The XML is read into the same located document a YAML tree file gives (``hrc.source.YMap``), so
a file of either kind goes through the same reader and validator, and an error names the XML
file's line and column::

    from hrc.orchestrator import load_tree

    tree = load_tree("pick.xml")           # read, then validated like a YAML tree file

What is read, and how (the mapping is the exporter's, backwards; ``docs/tree-format.md``):

- the ``<BehaviorTree>`` named by ``main_tree_to_execute`` (else the only one, else the one no
  other instantiates) is the root; every other ``<BehaviorTree>`` is a subtree, its ports taken
  from its ``<SubTree ID>`` model in ``<TreeNodesModel>`` (else from what its instances pass);
- BT.CPP's built-ins with an hrc twin (Sequence, Fallback, Parallel, Sleep, Timeout, ...) become
  that node; any other element (or ``<Action ID="...">``) is the hrc node type of that name;
- a port's text is read as the port's type: ``{key}`` stays a blackboard reference, ``json:...``
  is JSON, a number port gets a number; a key-naming port gets the key;
- hrc's own marks come back out: the ``hrc_start`` Sequence and its ``hrc_blackboard`` Script
  is the ``blackboard:`` section, an ``hrc_wrap`` Sequence is its one child, ``<hrc>`` holds the
  rest of the tree file as YAML.

What has no meaning in hrc is refused, located: BT.CPP's pre- and post-conditions (``_skipIf``,
``_onSuccess``, ...), ``_autoremap``, built-ins with no hrc twin (``Switch2``, ``Script`` other
than the starting blackboard's, ...), ``<include>``, a file that is not BT.CPP 4. DTDs and entities
are refused too: nothing in the file is expanded or fetched.
"""

from __future__ import annotations

import json
import re
import xml.parsers.expat
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from hrc.errors import Diagnostic, FileError, Location, TreeError, did_you_mean
from hrc.files import read_bytes
from hrc.source import MAX_DEPTH, MAX_FILE_BYTES, MAX_INT_BITS, YMap, YSeq, load_yaml_text

from ..ports import Key, KeyMap, Port, parse_key, parse_ref
from ..registry import Registry
from .rules import JSON_PREFIX
from .writer import BTCPP_BUILTINS, BTCPP_RESERVED, ID_WRAPPER, SETTINGS, START_SEQUENCE, START_WRITER

__all__ = ["load_btcpp_file", "load_btcpp_text"]

_HRC_OF = {v: k for k, v in BTCPP_BUILTINS.items()}
_MODEL_TAGS = ("Action", "Condition", "Control", "Decorator")
_CPP_TYPE_NAMES = {"std::string": "string", "int": "integer", "double": "number", "bool": "boolean"}
_INT = re.compile(r"[+-]?[0-9]+")
_RESOLVER = yaml.resolver.Resolver()
_SCALAR_TAGS = {
    "tag:yaml.org,2002:int",
    "tag:yaml.org,2002:float",
    "tag:yaml.org,2002:bool",
    "tag:yaml.org,2002:null",
}
_SCRIPT_ITEM = re.compile(
    r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*:=\s*('[^']*'|true|false|[-+0-9.eE]+|[-+]?inf|nan)\s*(?:;|$)"
)


# -- the XML, with where each element and attribute is -------------------------------------------
#: One attribute of a start tag, ``name = "value"``, matched where the last one ended (its value
#: skipped whole, so that a value holding ``x="`` is not taken for an attribute).
_ATTRIBUTE = re.compile(rb"""\s+([^\s=/>]+)\s*=\s*("[^"]*"|'[^']*')""")


@dataclass
class _Element:
    tag: str
    attrs: dict[str, str]
    loc: Location
    attr_locs: dict[str, Location]
    children: list[_Element] = field(default_factory=list)
    text: str = ""
    text_loc: Location | None = None

    def where(self, attr: str) -> Location:
        return self.attr_locs.get(attr, self.loc)


def _parse_xml(data: bytes, file: str) -> _Element:
    """The element tree of ``data``, each element and attribute located; DTDs are refused."""
    line_starts = [0] + [i + 1 for i, b in enumerate(data) if b == 0x0A]

    def loc_of(offset: int) -> Location:
        line = _bisect(line_starts, offset)
        return Location(file, line, offset - line_starts[line - 1] + 1)

    stack: list[_Element] = []
    top: list[_Element] = []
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
        element = _Element(tag, dict(attrs), loc_of(offset), attr_locs)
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
def _map(loc: Location, items: list[tuple[str, Any, Location]]) -> YMap:
    out = YMap.empty(loc)
    for key, value, where in items:
        out[key] = value
        out.key_locs[key] = where
        out.value_locs[key] = where
    return out


def _seq(loc: Location, items: list[tuple[Any, Location]]) -> YSeq:
    out = YSeq(v for v, _ in items)
    out.loc, out.item_locs = loc, [where for _, where in items]
    return out


def _shifted(value: Any, line: int, col: int) -> Any:
    """A YAML document read from an element's text, its locations moved to where the text is."""

    def move(loc: Location) -> Location:
        return Location(loc.file, loc.line + line - 1, loc.col + (col - 1 if loc.line == 1 else 0))

    if isinstance(value, YMap):
        out = YMap.empty(move(value.loc))
        for k, v in value.items():
            out[k] = _shifted(v, line, col)
            if k in value.key_locs:
                out.key_locs[k] = move(value.key_locs[k])
            if k in value.value_locs:
                out.value_locs[k] = move(value.value_locs[k])
        return out
    if isinstance(value, YSeq):
        seq = YSeq(_shifted(v, line, col) for v in value)
        seq.loc, seq.item_locs = move(value.loc), [move(loc) for loc in value.item_locs]
        return seq
    return value


# -- values ---------------------------------------------------------------------------------------
#: The longest number text read (Python converts at most 4300 digits; the YAML reader refuses the same).
MAX_DIGITS = 4000


def _too_large(text: str, loc: Location) -> TreeError:
    return TreeError(
        [
            Diagnostic(
                loc,
                f"number too large ({len(text)} characters)",
                "write a number of at most a few dozen digits",
            )
        ]
    )


def _whole(text: str, loc: Location) -> int:
    """A whole number's text (``_INT``) as an int; one too long to convert is refused at ``loc``.

    >>> _whole("-12", Location("t.xml", 3, 9))
    -12
    """
    if len(text) > MAX_DIGITS:
        raise _too_large(text, loc)
    return int(text)


def _depth(value: Any) -> int:
    """How deeply lists and mappings nest in a JSON value (0 for a scalar), without recursing."""
    deepest, stack = 0, [(value, 0)]
    while stack:
        item, depth = stack.pop()
        if isinstance(item, list | dict):
            deepest = max(deepest, depth + 1)
            stack.extend((child, depth + 1) for child in (item.values() if isinstance(item, dict) else item))
    return deepest


def _json_value(text: str, loc: Location) -> Any:
    try:
        value = json.loads(text[len(JSON_PREFIX) :])
    except ValueError as exc:
        hint = "write JSON, e.g. json:[1, 2]"
        raise TreeError([Diagnostic(loc, f"bad JSON after 'json:' ({exc})", hint)]) from None
    except RecursionError:  # deeper than the interpreter's stack
        too_deep = True
    else:
        too_deep = _depth(value) > MAX_DEPTH  # as the YAML reader refuses
    if too_deep:
        message = f"the JSON after 'json:' nests deeper than {MAX_DEPTH} levels"
        raise TreeError([Diagnostic(loc, message, "no tree needs that: write the structure flatter")])
    return value


def _scalar(text: str, loc: Location) -> Any:
    """``text`` as YAML reads a plain scalar: ``1`` an int, ``0.5`` a float, ``true`` a bool."""
    if _RESOLVER.resolve(yaml.ScalarNode, text, (True, False)) in _SCALAR_TAGS:
        if len(text) > MAX_DIGITS:
            raise _too_large(text, loc)
        value = yaml.safe_load(text)
        if isinstance(value, int) and value.bit_length() > MAX_INT_BITS:  # 0x... with no digit limit
            raise _too_large(text, loc)
        return value
    return text


def port_value(text: str, port: Port | None, loc: Location) -> Any:
    """The value a port's attribute text stands for, read as the port's type."""
    if port is not None and port.names_key:
        key = parse_key(text)
        return key if key else text
    if text.startswith(JSON_PREFIX):
        return _json_value(text, loc)
    if parse_ref(text) is not None:
        return text
    kind = port.type if port is not None else object
    if kind in (str, Key, KeyMap):
        return text
    if kind is bool and text in ("true", "false", "True", "False", "TRUE", "FALSE", "1", "0"):
        return text in ("true", "True", "TRUE", "1")
    if kind in (int, float) and _INT.fullmatch(text):
        return _whole(text, loc)
    if kind is float:
        try:
            return float(text)
        except ValueError:
            return text
    return _scalar(text, loc)


def _typed_default(text: str, cpp_type: str | None, loc: Location) -> Any:
    kinds = {"std::string": str, "int": int, "double": float, "bool": bool}
    port = Port("default", kinds.get(cpp_type or "", object))
    return port_value(text, port, loc)


def _script(element: _Element) -> list[tuple[str, Any, Location]]:
    """The assignments of the starting blackboard's Script: ``key := literal; ...``."""
    code = element.attrs.get("code", "")
    loc = element.where("code")
    items: list[tuple[str, Any, Location]] = []
    pos = 0
    while pos < len(code.rstrip()):
        found = _SCRIPT_ITEM.match(code, pos)
        if found is None:
            raise TreeError(
                [
                    Diagnostic(
                        loc,
                        f"the starting blackboard's Script has {code[pos:][:40]!r}, which is not"
                        " key := literal",
                        "write assignments of literals only: parts := 'json:[\"a\"]'; done := 0",
                    )
                ]
            )
        key, literal = found.group(1), found.group(2)
        if literal.startswith("'"):
            value: Any = literal[1:-1]
            if value.startswith(JSON_PREFIX):
                value = _json_value(value, loc)
        else:
            value = _scalar(literal, loc)
        items.append((key, value, loc))
        pos = found.end()
    return items


# -- the document ---------------------------------------------------------------------------------
class _Importer:
    def __init__(self, root: _Element, file: str, registry: Registry):
        self.root = root
        self.file = file
        self.registry = registry
        self.diagnostics: list[Diagnostic] = []
        self.trees = {t.attrs.get("ID", ""): t for t in root.children if t.tag == "BehaviorTree"}
        self.models: dict[str, _Element] = {}
        for models in (c for c in root.children if c.tag == "TreeNodesModel"):
            for model in models.children:
                if model.tag == "SubTree" and "ID" in model.attrs:
                    self.models[model.attrs["ID"]] = model

    def error(self, loc: Location, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(loc, message, hint))

    def document(self) -> YMap:
        root = self.root
        top = root.loc
        if root.tag != "root":
            message = f"a BehaviorTree.CPP file starts with <root>, not <{root.tag}>"
            raise TreeError([Diagnostic(top, message)])
        fmt = root.attrs.get("BTCPP_format", "4")
        if fmt != "4":
            raise TreeError(
                [
                    Diagnostic(
                        root.where("BTCPP_format"),
                        f"BTCPP_format={fmt!r}: hrc reads BehaviorTree.CPP 4 files",
                        "convert a v3 file with BT.CPP's convert_v3_to_v4.py",
                    )
                ]
            )
        for child in root.children:
            if child.tag not in ("BehaviorTree", "TreeNodesModel", SETTINGS):
                self.error(
                    child.loc,
                    f"<{child.tag}> has no meaning in an hrc tree"
                    + (": hrc includes YAML files of subtrees" if child.tag == "include" else ""),
                    "merge the included trees into this file" if child.tag == "include" else None,
                )
        items: list[tuple[str, Any, Location]] = []
        settings = next((c for c in root.children if c.tag == SETTINGS), None)
        extra = self.settings(settings) if settings is not None else None
        version: Any = settings.attrs.get("version", "1") if settings is not None else "1"
        if _INT.fullmatch(version):
            try:
                version = _whole(version, settings.where("version") if settings is not None else top)
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
        items.append(("version", version, top))
        main = self.main_tree()
        if main is not None:
            items.append(("name", main.attrs.get("ID", ""), main.where("ID")))
        blackboard: list[tuple[str, Any, Location]] = []
        root_element = self.start(main, blackboard) if main is not None else None
        if extra is not None:
            for key in extra:
                if key == "blackboard" and isinstance(extra[key], YMap):
                    for k, v in extra[key].items():
                        blackboard.append((k, v, extra[key].key_locs[k]))
                else:
                    items.append((key, extra[key], extra.key_locs[key]))
        if blackboard:
            items.append(("blackboard", _map(top, blackboard), top))
        subtrees = [(tid, self.subtree(t), t.loc) for tid, t in self.trees.items() if t is not main]
        if subtrees:
            items.append(("subtrees", _map(top, subtrees), top))
        if root_element is not None:
            items.append(("root", self.node(root_element), root_element.loc))
        elif main is not None:
            self.error(main.loc, f"<BehaviorTree ID={main.attrs.get('ID', '')!r}> is empty")
        if self.diagnostics:
            raise TreeError(self.diagnostics)
        return _map(top, items)

    def settings(self, element: _Element) -> YMap | None:
        if element.children:
            self.error(element.children[0].loc, f"<{SETTINGS}> holds YAML text, not elements")
        text = element.text
        if not text.strip():
            return None
        loc = element.text_loc or element.loc
        doc = _shifted(load_yaml_text(text, self.file), loc.line, loc.col)
        if not isinstance(doc, YMap):
            self.error(loc, f"<{SETTINGS}> holds a YAML mapping of tree-file sections (scene, ...)")
            return None
        for key in ("version", "name", "root", "subtrees"):
            if key in doc:
                self.error(doc.key_locs[key], f"'{key}' comes from the XML's trees, not from <{SETTINGS}>")
        return doc

    def main_tree(self) -> _Element | None:
        if not self.trees:
            return None
        wanted = self.root.attrs.get("main_tree_to_execute")
        if wanted is not None:
            if wanted not in self.trees:
                hint = did_you_mean(wanted, self.trees) or "trees in the file: " + ", ".join(self.trees)
                self.error(self.root.where("main_tree_to_execute"), f"no <BehaviorTree ID={wanted!r}>", hint)
                return None
            return self.trees[wanted]
        if len(self.trees) == 1:
            return next(iter(self.trees.values()))
        used = {e.attrs.get("ID") for t in self.trees.values() for e in _walk(t) if e.tag == "SubTree"}
        roots = [t for tid, t in self.trees.items() if tid not in used]
        if len(roots) == 1:
            return roots[0]
        self.error(
            self.root.loc,
            "the file has several trees and no main_tree_to_execute",
            'say which one runs: <root BTCPP_format="4" main_tree_to_execute="ID">',
        )
        return None

    def start(self, tree: _Element, blackboard: list[tuple[str, Any, Location]]) -> _Element | None:
        """The tree's root element, with the starting blackboard's writers taken off into ``blackboard``."""
        if len(tree.children) != 1:
            if len(tree.children) > 1:
                self.error(tree.children[1].loc, "a <BehaviorTree> has one root element")
            return None
        root = tree.children[0]
        if root.tag != "Sequence" or root.attrs.get("name") != START_SEQUENCE:
            return root
        if not root.children:
            message = f"the {START_SEQUENCE} Sequence is empty: it holds the starting blackboard's Script"
            self.error(root.loc, message + " and then the tree's root", "put the tree's root element in it")
            return None
        *writers, inner = root.children
        for writer in writers:
            if writer.attrs.get("name") != START_WRITER or writer.tag != "Script":
                message = f"the {START_SEQUENCE} Sequence holds the starting blackboard's Script only"
                self.error(writer.loc, message)
                continue
            try:
                blackboard.extend(_script(writer))
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
        return inner

    def subtree(self, tree: _Element) -> YMap:
        tid = tree.attrs.get("ID", "")
        items: list[tuple[str, Any, Location]] = []
        model = self.models.get(tid)
        ports: list[tuple[str, Any, Location]] = []
        if model is not None:
            for port in model.children:
                if port.tag == "description":
                    items.append(("doc", port.text.strip(), port.loc))
                    continue
                if port.tag not in ("input_port", "output_port"):
                    message = (
                        f"<{port.tag}> in a SubTree model has no meaning in hrc (input_port, output_port)"
                    )
                    self.error(port.loc, message)
                    continue
                ports.append((port.attrs.get("name", ""), self.subtree_port(port), port.loc))
        else:
            ports = self.inferred_ports(tree, tid)
        if ports:
            items.append(("ports", _map(tree.loc, ports), tree.loc))
        root = tree.children[0] if len(tree.children) == 1 else None
        if root is not None:
            items.append(("root", self.node(root), root.loc))
        elif tree.children:
            self.error(tree.children[1].loc, "a <BehaviorTree> has one root element")
        return _map(tree.loc, items)

    def subtree_port(self, port: _Element) -> YMap:
        items: list[tuple[str, Any, Location]] = []
        if port.tag == "output_port":
            items.append(("direction", "out", port.loc))
        cpp_type = port.attrs.get("type")
        if cpp_type in _CPP_TYPE_NAMES:
            items.append(("type", _CPP_TYPE_NAMES[cpp_type], port.where("type")))
        if "default" in port.attrs:
            where = port.where("default")
            items.append(("default", _typed_default(port.attrs["default"], cpp_type, where), where))
        if port.attrs.get("description"):
            items.append(("doc", port.attrs["description"], port.where("description")))
        return _map(port.loc, items)

    def inferred_ports(self, tree: _Element, tid: str) -> list[tuple[str, Any, Location]]:
        """A subtree without a model: its ports are what its instances pass; a port its nodes write
        through an output port is an output."""
        written = set()
        for element in _walk(tree):
            node_type = self.registry.get(_type_of(element))
            for name, text in element.attrs.items():
                port = node_type.port(name) if node_type is not None else None
                if port is not None and port.direction == "out" and parse_ref(text):
                    written.add(parse_ref(text))
        names: dict[str, Location] = {}
        for t in self.trees.values():
            for e in _walk(t):
                if e.tag == "SubTree" and e.attrs.get("ID") == tid:
                    for name in e.attrs:
                        if name not in ("ID", "name"):
                            names.setdefault(name, e.where(name))
        return [
            (name, _map(loc, [("direction", "out", loc)] if name in written else []), loc)
            for name, loc in names.items()
        ]

    def node(self, element: _Element) -> Any:
        attrs = dict(element.attrs)
        if element.tag == "Sequence" and attrs.get("name") == ID_WRAPPER and len(element.children) == 1:
            return self.node(element.children[0])
        for name in attrs:
            if name.startswith("_"):
                self.error(
                    element.where(name),
                    f"attribute {name} of <{element.tag}> has no meaning in hrc"
                    + (" (a subtree sees only its ports)" if name == "_autoremap" else ""),
                    "write the condition as nodes of the tree (a selector, a check)"
                    if name != "_autoremap"
                    else "pass each port explicitly",
                )
        type_name = _type_of(element)
        if element.tag in _MODEL_TAGS or element.tag == "SubTree":
            attrs.pop("ID", None)
            if "ID" not in element.attrs:
                self.error(element.loc, f"<{element.tag}> without an ID")
        items: list[tuple[str, Any, Location]] = []
        label = attrs.pop("name") if "name" in attrs else None
        if label is not None:
            items.append(("name", label, element.where("name")))
        params = self.builtin(element, type_name, attrs) if element.tag in _HRC_OF else None
        if element.tag in _HRC_OF:
            type_name = _HRC_OF[element.tag]
        elif element.tag in BTCPP_RESERVED and element.tag not in _MODEL_TAGS and element.tag != "SubTree":
            self.error(
                element.loc,
                f"BehaviorTree.CPP's <{element.tag}> has no hrc equivalent",
                "hrc reads these BT.CPP built-ins: " + ", ".join(sorted(_HRC_OF)),
            )
        if params is None:
            node_type = self.registry.get(type_name)
            subtree_ports = self.models.get(type_name)
            params = []
            for pname, text in attrs.items():
                port = node_type.port(pname) if node_type is not None else None
                if node_type is None and subtree_ports is not None:
                    port = self.model_port(subtree_ports, pname)
                params.append((pname, port_value(text, port, element.where(pname)), element.where(pname)))
        items.extend(params)
        children = [(self.node(c), c.loc) for c in element.children]
        node_type = self.registry.get(type_name)
        if children:
            one_child = node_type is not None and (
                node_type.kind == "decorator" or node_type.max_children == 1
            )
            if one_child and len(children) == 1:
                items.append(("child", children[0][0], children[0][1]))
            else:
                items.append(("children", _seq(element.loc, children), element.loc))
        if not items:
            return type_name
        return _map(element.loc, [(type_name, _map(element.loc, items), element.loc)])

    @staticmethod
    def model_port(model: _Element, name: str) -> Port | None:
        for port in model.children:
            if port.attrs.get("name") == name:
                direction = "out" if port.tag == "output_port" else "in"
                kinds = {"std::string": str, "int": int, "double": float, "bool": bool}
                kind = Key if direction == "out" else kinds.get(port.attrs.get("type", ""), object)
                return Port(name, kind, direction=direction)
        return None

    def builtin(
        self, element: _Element, type_name: str, attrs: dict[str, str]
    ) -> list[tuple[str, Any, Location]]:
        """The hrc ports of a BT.CPP built-in's attributes (``msec`` to seconds, ...)."""
        tag = element.tag
        out: list[tuple[str, Any, Location]] = []

        def number(attr: str) -> int | None:
            text = attrs.pop(attr, None)
            if text is None:
                self.error(element.loc, f"<{tag}> needs {attr}")
                return None
            if not _INT.fullmatch(text):
                self.error(
                    element.where(attr),
                    f"{attr}={text!r} of <{tag}>: hrc reads a whole number here",
                    "a value from the blackboard has no hrc equivalent on this node",
                )
                return None
            try:
                return _whole(text, element.where(attr))
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
                return None

        if tag == "Parallel":
            n = len(element.children)
            success, failure = number("success_count"), number("failure_count")
            if success is not None and failure is not None:
                if success < 0:
                    success = n + success + 1  # BT.CPP: -1 means all
                if failure < 0:
                    failure = n + failure + 1
                if failure != n - success + 1:
                    self.error(
                        element.where("failure_count"),
                        f"failure_count={failure} with success_count={success} of {n} children: hrc's"
                        " parallel fails once success can no longer be reached"
                        f" (failure_count={n - success + 1})",
                        f'use failure_count="{n - success + 1}"',
                    )
                success_value: Any = "all" if success == n else "one" if success == 1 else success
                out.append(("success", success_value, element.where("success_count")))
        elif tag in ("RetryUntilSuccessful", "Repeat"):
            attr, port = ("num_attempts", "attempts") if tag != "Repeat" else ("num_cycles", "times")
            count = number(attr)
            if count is not None:
                out.append((port, count, element.where(attr)))
        elif tag in ("Timeout", "Sleep"):
            msec = number("msec")
            if msec is not None:
                out.append(("seconds", msec / 1000, element.where("msec")))
        for extra in attrs:
            if extra != "name" and not extra.startswith("_"):
                self.error(element.where(extra), f"<{tag}> has no attribute {extra!r} in hrc's reading")
        return out


def _type_of(element: _Element) -> str:
    if element.tag in _MODEL_TAGS or element.tag == "SubTree":
        return element.attrs.get("ID", element.tag)
    return element.tag


def _walk(element: _Element):  # -> Iterator[_Element]
    yield element
    for child in element.children:
        yield from _walk(child)


def load_btcpp_text(text: str | bytes, file: str, registry: Registry | None = None) -> YMap:
    """The tree-file document of BT.CPP XML ``text``, located in ``file``; raises TreeError."""
    data = text.encode("utf-8") if isinstance(text, str) else text
    if len(data) > MAX_FILE_BYTES:
        raise TreeError([Diagnostic(Location(file, 1, 1), f"file is larger than {MAX_FILE_BYTES} bytes")])
    root = _parse_xml(data, file)
    return _Importer(root, file, registry or Registry.default()).document()


def load_btcpp_file(path: str | Path, display: str | None = None, registry: Registry | None = None) -> YMap:
    """Read the BT.CPP XML file at ``path`` (at most ``MAX_FILE_BYTES``) as a tree-file document."""
    name = display or str(path)
    try:
        data = read_bytes(Path(path), MAX_FILE_BYTES, "XML file")
    except FileError as exc:
        raise TreeError([Diagnostic(Location(name, 1, 1), f"cannot read file: {exc}")]) from None
    return load_btcpp_text(data, name, registry)
