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
- BT.CPP's built-ins with an hrc twin (Sequence, Fallback, Parallel, Sleep, Timeout, WhileDoElse,
  LoopString, ...) become that node; any other element (or ``<Action ID="...">``) is the hrc node
  type of that name;
- a port's text is read as the port's type: ``{key}`` stays a blackboard reference, ``json:...``
  is JSON, a number port gets a number; a key-naming port gets the key;
- hrc's own marks come back out: the ``hrc_start`` Sequence and its ``hrc_blackboard`` Script
  is the ``blackboard:`` section (a text a LoopNode pops, ``'a;b'``, is the list of its items), an
  ``hrc_wrap`` Sequence is its one child, a RetryUntilSuccessful of an ``hrc_repeat_until``
  Fallback is a ``repeat_until``, ``<hrc>`` holds the rest of the tree file as YAML.

The XML with its locations is :mod:`.located`'s, the values (port texts, Script literals, queue
texts) :mod:`.values`'.

What has no meaning in hrc is refused, located: BT.CPP's pre- and post-conditions (``_skipIf``,
``_onSuccess``, ...), ``_autoremap``, built-ins with no hrc twin (``Switch2``, ``Script`` other
than the starting blackboard's, ...), ``<include>``, a file that is not BT.CPP 4. DTDs and entities
are refused too: nothing in the file is expanded or fetched.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from hrc.errors import Diagnostic, FileError, Location, TreeError, did_you_mean
from hrc.files import read_bytes
from hrc.source import MAX_FILE_BYTES, YMap, load_yaml_file, load_yaml_text

from ..ports import Key, Port, parse_ref
from ..registry import Registry
from .located import Element, located_map, located_seq, parse_xml, shifted, walk
from .values import INT, parse_queue, port_value, script_assignments, typed_default, whole
from .writer import (
    BTCPP_BUILTINS,
    BTCPP_RESERVED,
    ID_WRAPPER,
    LOOP_ELEMENTS,
    REPEAT_UNTIL,
    SETTINGS,
    START_SEQUENCE,
    START_WRITER,
)

__all__ = ["load_btcpp_file", "load_btcpp_text", "sidecar_path"]

_HRC_OF = {v: k for k, v in BTCPP_BUILTINS.items()}
_LOOP_OF = {v: k for k, v in LOOP_ELEMENTS.items()}  # LoopString -> str, ...
_MODEL_TAGS = ("Action", "Condition", "Control", "Decorator")
_CPP_TYPE_NAMES = {"std::string": "string", "int": "integer", "double": "number", "bool": "boolean"}


# -- the document ---------------------------------------------------------------------------------
class _Importer:
    def __init__(self, root: Element, file: str, registry: Registry, sidecar: YMap | None = None):
        self.sidecar = sidecar  # the sections of TREE.hrc.yaml beside the file, if there is one
        self.root = root
        self.file = file
        self.registry = registry
        self.diagnostics: list[Diagnostic] = []
        self.trees = {t.attrs.get("ID", ""): t for t in root.children if t.tag == "BehaviorTree"}
        self.models: dict[str, Element] = {}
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
        if self.sidecar is not None:
            if settings is not None:
                self.error(
                    settings.loc,
                    f"both <{SETTINGS}> and {self.sidecar.loc.file} give this tree's sections",
                    f"keep one: remove <{SETTINGS}> from the XML, or the sidecar file",
                )
            else:
                extra = self.sections(self.sidecar, f"the sidecar {self.sidecar.loc.file}")
        version: Any = settings.attrs.get("version", "1") if settings is not None else "1"
        if INT.fullmatch(version):
            try:
                version = whole(version, settings.where("version") if settings is not None else top)
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
        items.append(("version", version, top))
        main = self.main_tree()
        if main is not None:
            items.append(("name", main.attrs.get("ID", ""), main.where("ID")))
        blackboard: list[tuple[str, Any, Location]] = []
        root_element = self.start(main, blackboard) if main is not None else None
        if main is not None:
            blackboard = self.queues(main, blackboard)
        if extra is not None:
            for key in extra:
                if key == "blackboard" and isinstance(extra[key], YMap):
                    for k, v in extra[key].items():
                        blackboard.append((k, v, extra[key].key_locs[k]))
                else:
                    items.append((key, extra[key], extra.key_locs[key]))
        if blackboard:
            items.append(("blackboard", located_map(top, blackboard), top))
        subtrees = [(tid, self.subtree(t), t.loc) for tid, t in self.trees.items() if t is not main]
        if subtrees:
            items.append(("subtrees", located_map(top, subtrees), top))
        if root_element is not None:
            items.append(("root", self.node(root_element), root_element.loc))
        elif main is not None:
            self.error(main.loc, f"<BehaviorTree ID={main.attrs.get('ID', '')!r}> is empty")
        if self.diagnostics:
            raise TreeError(self.diagnostics)
        return located_map(top, items)

    def settings(self, element: Element) -> YMap | None:
        if element.children:
            self.error(element.children[0].loc, f"<{SETTINGS}> holds YAML text, not elements")
        text = element.text
        if not text.strip():
            return None
        loc = element.text_loc or element.loc
        doc = shifted(load_yaml_text(text, self.file), loc.line, loc.col)
        if not isinstance(doc, YMap):
            self.error(loc, f"<{SETTINGS}> holds a YAML mapping of tree-file sections (scene, ...)")
            return None
        return self.sections(doc, f"<{SETTINGS}>")

    def sections(self, doc: YMap, source: str) -> YMap:
        """``doc`` (of ``<hrc>`` or of the sidecar file), with the keys the XML's trees give refused."""
        for key in ("version", "name", "root", "subtrees"):
            if key in doc:
                self.error(doc.key_locs[key], f"'{key}' comes from the XML's trees, not from {source}")
        return doc

    def main_tree(self) -> Element | None:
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
        used = {e.attrs.get("ID") for t in self.trees.values() for e in walk(t) if e.tag == "SubTree"}
        roots = [t for tid, t in self.trees.items() if tid not in used]
        if len(roots) == 1:
            return roots[0]
        self.error(
            self.root.loc,
            "the file has several trees and no main_tree_to_execute",
            'say which one runs: <root BTCPP_format="4" main_tree_to_execute="ID">',
        )
        return None

    def start(self, tree: Element, blackboard: list[tuple[str, Any, Location]]) -> Element | None:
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
                blackboard.extend(script_assignments(writer.attrs.get("code", ""), writer.where("code")))
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
        return inner

    def queues(
        self, main: Element, blackboard: list[tuple[str, Any, Location]]
    ) -> list[tuple[str, Any, Location]]:
        """The starting blackboard with each text that a LoopNode of the main tree pops read as
        the list of items that LoopNode reads it as (``'a;b'``: ``[a, b]``)."""
        kinds: dict[str, type] = {}
        for element in walk(main):
            key = parse_ref(element.attrs.get("queue", "")) if element.tag in _LOOP_OF else None
            if key:
                kinds.setdefault(key, _LOOP_OF[element.tag])
        out: list[tuple[str, Any, Location]] = []
        for key, value, loc in blackboard:
            if key in kinds and isinstance(value, str):
                try:
                    value = parse_queue(value, kinds[key], loc)
                except TreeError as exc:
                    self.diagnostics.extend(exc.diagnostics)
            out.append((key, value, loc))
        return out

    def subtree(self, tree: Element) -> YMap:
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
            items.append(("ports", located_map(tree.loc, ports), tree.loc))
        root = tree.children[0] if len(tree.children) == 1 else None
        if root is not None:
            items.append(("root", self.node(root), root.loc))
        elif tree.children:
            self.error(tree.children[1].loc, "a <BehaviorTree> has one root element")
        return located_map(tree.loc, items)

    def subtree_port(self, port: Element) -> YMap:
        items: list[tuple[str, Any, Location]] = []
        if port.tag == "output_port":
            items.append(("direction", "out", port.loc))
        cpp_type = port.attrs.get("type")
        if cpp_type in _CPP_TYPE_NAMES:
            items.append(("type", _CPP_TYPE_NAMES[cpp_type], port.where("type")))
        if "default" in port.attrs:
            where = port.where("default")
            items.append(("default", typed_default(port.attrs["default"], cpp_type, where), where))
        if port.attrs.get("description"):
            items.append(("doc", port.attrs["description"], port.where("description")))
        return located_map(port.loc, items)

    def inferred_ports(self, tree: Element, tid: str) -> list[tuple[str, Any, Location]]:
        """A subtree without a model: its ports are what its instances pass; a port its nodes write
        through an output port is an output."""
        written = set()
        for element in walk(tree):
            node_type = self.registry.get(_type_of(element))
            for name, text in element.attrs.items():
                port = node_type.port(name) if node_type is not None else None
                if port is not None and port.direction == "out" and parse_ref(text):
                    written.add(parse_ref(text))
        names: dict[str, Location] = {}
        for t in self.trees.values():
            for e in walk(t):
                if e.tag == "SubTree" and e.attrs.get("ID") == tid:
                    for name in e.attrs:
                        if name not in ("ID", "name"):
                            names.setdefault(name, e.where(name))
        return [
            (name, located_map(loc, [("direction", "out", loc)] if name in written else []), loc)
            for name, loc in names.items()
        ]

    def node(self, element: Element) -> Any:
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
        parts = _repeat_until_parts(element)
        params: list[tuple[str, Any, Location]] | None = None
        if parts is not None:  # the writer's pattern of a repeat_until: its condition and body
            type_name = "repeat_until"
            params = self.builtin(element, type_name, attrs)
        elif element.tag in _LOOP_OF:
            type_name = "loop"
            params = self.loop(element, attrs)
        elif element.tag in _HRC_OF:
            params = self.builtin(element, type_name, attrs)
            type_name = _HRC_OF[element.tag]
        elif element.tag in BTCPP_RESERVED and element.tag not in _MODEL_TAGS and element.tag != "SubTree":
            self.error(
                element.loc,
                f"BehaviorTree.CPP's <{element.tag}> has no hrc equivalent",
                "hrc reads these BT.CPP built-ins: " + ", ".join(sorted([*_HRC_OF, *_LOOP_OF])),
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
        children = [(self.node(c), c.loc) for c in (parts if parts is not None else element.children)]
        node_type = self.registry.get(type_name)
        if children:
            one_child = node_type is not None and (
                node_type.kind == "decorator" or node_type.max_children == 1
            )
            if one_child and len(children) == 1:
                items.append(("child", children[0][0], children[0][1]))
            else:
                items.append(("children", located_seq(element.loc, children), element.loc))
        if not items:
            return type_name
        return located_map(element.loc, [(type_name, located_map(element.loc, items), element.loc)])

    def loop(self, element: Element, attrs: dict[str, str]) -> list[tuple[str, Any, Location]]:
        """The ports of a LoopString / LoopInt / ...: a literal ``queue`` is its items, split at each
        ``;`` and read as the loop's type; the other attributes are read as hrc's ``loop`` ports."""
        node_type = self.registry.get("loop")
        out: list[tuple[str, Any, Location]] = []
        for pname, text in attrs.items():
            loc = element.where(pname)
            port = node_type.port(pname) if node_type is not None else None
            try:
                if pname == "queue" and parse_ref(text) is None:
                    value = parse_queue(text, _LOOP_OF[element.tag], loc)
                else:
                    value = port_value(text, port, loc)
            except TreeError as exc:
                self.diagnostics.extend(exc.diagnostics)
                continue
            out.append((pname, value, loc))
        return out

    @staticmethod
    def model_port(model: Element, name: str) -> Port | None:
        for port in model.children:
            if port.attrs.get("name") == name:
                direction = "out" if port.tag == "output_port" else "in"
                kinds = {"std::string": str, "int": int, "double": float, "bool": bool}
                kind = Key if direction == "out" else kinds.get(port.attrs.get("type", ""), object)
                return Port(name, kind, direction=direction)
        return None

    def builtin(
        self, element: Element, type_name: str, attrs: dict[str, str]
    ) -> list[tuple[str, Any, Location]]:
        """The hrc ports of a BT.CPP built-in's attributes (``msec`` to seconds, ...)."""
        tag = element.tag
        out: list[tuple[str, Any, Location]] = []

        def number(attr: str) -> int | None:
            text = attrs.pop(attr, None)
            if text is None:
                self.error(element.loc, f"<{tag}> needs {attr}")
                return None
            if not INT.fullmatch(text):
                self.error(
                    element.where(attr),
                    f"{attr}={text!r} of <{tag}>: hrc reads a whole number here",
                    "a value from the blackboard has no hrc equivalent on this node",
                )
                return None
            try:
                return whole(text, element.where(attr))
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
        elif type_name == "repeat_until" and attrs.get("num_attempts", "").strip() == "-1":
            attrs.pop("num_attempts")  # BT.CPP's "no limit": hrc's repeat_until without attempts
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


def _repeat_until_parts(element: Element) -> tuple[Element, Element] | None:
    """The condition and the body of ``RetryUntilSuccessful(Fallback(condition, ForceFailure(body)))``
    with its Fallback named ``hrc_repeat_until``, as the writer writes a repeat_until; else None."""
    if element.tag != "RetryUntilSuccessful" or len(element.children) != 1:
        return None
    fallback = element.children[0]
    if fallback.tag != "Fallback" or fallback.attrs != {"name": REPEAT_UNTIL} or len(fallback.children) != 2:
        return None
    condition, forced = fallback.children
    if forced.tag != "ForceFailure" or forced.attrs or len(forced.children) != 1:
        return None
    return condition, forced.children[0]


def _type_of(element: Element) -> str:
    if element.tag in _MODEL_TAGS or element.tag == "SubTree":
        return element.attrs.get("ID", element.tag)
    return element.tag


def load_btcpp_text(
    text: str | bytes, file: str, registry: Registry | None = None, sidecar: YMap | None = None
) -> YMap:
    """The tree-file document of BT.CPP XML ``text``, located in ``file``; raises TreeError.
    ``sidecar``: the sections of the file's sidecar (see :func:`sidecar_path`), if it has one."""
    data = text.encode("utf-8") if isinstance(text, str) else text
    if len(data) > MAX_FILE_BYTES:
        raise TreeError([Diagnostic(Location(file, 1, 1), f"file is larger than {MAX_FILE_BYTES} bytes")])
    root = parse_xml(data, file)
    for tree in root.children:
        if tree.tag == "BehaviorTree":
            for node in tree.children:
                _drop_default_names(node)
    return _Importer(root, file, registry or Registry.default(), sidecar).document()


def _drop_default_names(element: Element) -> None:
    """Forget a ``name`` that is the node's registration name (``<gaze name="gaze">``,
    ``<ForceFailure name="ForceFailure">``): BT.CPP gives it to a node without one, and its writer
    (``WriteTreeToXML``) writes it out, so it says nothing the file did not. Of the node and its
    descendants."""
    if element.attrs.get("name") == element.attrs.get("ID", element.tag):
        del element.attrs["name"]
    for child in element.children:
        _drop_default_names(child)


def sidecar_path(path: str | Path) -> Path:
    """The sidecar of a tree's XML file: ``TREE.hrc.yaml`` beside ``TREE.xml``. It holds what
    ``<hrc>`` would (the scene, the participant, the blackboard's keys, the sections) as YAML, for
    a file that an editor saves without hrc's element (Groot2, BT.CPP's own writer)::

        sidecar_path("trees/demo.xml")   # Path('trees/demo.hrc.yaml')
    """
    path = Path(path)
    return path.with_name(path.stem + ".hrc.yaml")


def load_btcpp_file(path: str | Path, display: str | None = None, registry: Registry | None = None) -> YMap:
    """Read the BT.CPP XML file at ``path`` (at most ``MAX_FILE_BYTES``) as a tree-file document."""
    name = display or str(path)
    try:
        data = read_bytes(Path(path), MAX_FILE_BYTES, "XML file")
    except FileError as exc:
        raise TreeError([Diagnostic(Location(name, 1, 1), f"cannot read file: {exc}")]) from None
    sidecar, sidecar_doc = sidecar_path(path), None
    if sidecar.exists():
        shown_as = str(sidecar_path(name)) if display else str(sidecar)
        sidecar_doc = load_yaml_file(sidecar, shown_as)
        if not isinstance(sidecar_doc, YMap):
            message = "a tree's sidecar holds a YAML mapping of tree-file sections (scene: NAME, ...)"
            raise TreeError([Diagnostic(Location(shown_as, 1, 1), message)])
    return load_btcpp_text(data, name, registry, sidecar_doc)
