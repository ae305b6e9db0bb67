"""Writing a validated tree as BehaviorTree.CPP v4 XML, the format Groot2 and BT.CPP read.

The XML keeps subtrees as ``<SubTree>`` references to one ``<BehaviorTree>`` per subtree, as
BehaviorTree.CPP does; hrc's own node types get a ``<TreeNodesModel>`` entry each, and the tree
file's sections travel in the private ``<hrc>`` element::

    from pathlib import Path

    from hrc.orchestrator import load_tree
    from hrc.orchestrator.btcpp.writer import to_btcpp

    Path("demo.xml").write_text(to_btcpp(load_tree("trees/assembly_demo.yaml")))   # open in Groot2

:func:`hrc.orchestrator.btcpp.reader.read_btcpp` reads the file back as the same tree.
"""

from __future__ import annotations

import json
import math
import re
import xml.etree.ElementTree as ET
from typing import Any

import yaml

from hrc.errors import Diagnostic, Location, TreeError

from ..ports import REQUIRED, Key, KeyMap, Port, parse_key, parse_ref
from ..registry import NodeType, Registry
from ..spec import NodeSpec, SubtreeDef, SubtreePort, TreeSpec
from .rules import JSON_PREFIX, reads_as_key
from .values import queue_item_type, queue_text

_RESOLVER = yaml.resolver.Resolver()
_YAML_STR = "tag:yaml.org,2002:str"


#: hrc types written as the BT.CPP v4 built-in of the same semantics (the others need a model).
BTCPP_BUILTINS = {
    "sequence": "Sequence",
    "reactive_sequence": "ReactiveSequence",
    "selector": "Fallback",
    "reactive_selector": "ReactiveFallback",
    "parallel": "Parallel",
    "inverter": "Inverter",
    "retry": "RetryUntilSuccessful",
    "repeat": "Repeat",
    "timeout": "Timeout",
    "force_success": "ForceSuccess",
    "force_failure": "ForceFailure",
    "always_success": "AlwaysSuccess",
    "always_failure": "AlwaysFailure",
    "wait": "Sleep",
    "while_do_else": "WhileDoElse",
    "keep_running_until_failure": "KeepRunningUntilFailure",
}
#: ``loop`` is BT.CPP's LoopNode of its items' type (a queue of no known type: ``LoopString``).
LOOP_ELEMENTS: dict[type, str] = {str: "LoopString", int: "LoopInt", float: "LoopDouble", bool: "LoopBool"}
#: hrc types whose models are BT.CPP Conditions (the other leaves are Actions).
CONDITIONS = frozenset({"check", "contains"})

# Names BT.CPP gives a meaning of its own: a plug-in type called so is written in the explicit
# form `<Action ID="...">` so that it is not read as BT.CPP's node. The node IDs are every one
# that BT.CPP 4.10.0's BehaviorTreeFactory registers (src/bt_factory.cpp).
BTCPP_RESERVED = {
    *BTCPP_BUILTINS.values(),
    "root",
    "BehaviorTree",
    "TreeNodesModel",
    "SubTree",
    "Action",
    "Condition",
    "Control",
    "Decorator",
    "SequenceWithMemory",
    "ParallelAll",
    "IfThenElse",
    "WhileDoElse",
    "Switch2",
    "Switch3",
    "Switch4",
    "Switch5",
    "Switch6",
    "KeepRunningUntilFailure",
    "RunOnce",
    "Delay",
    "Precondition",
    "Script",
    "ScriptCondition",
    "SetBlackboard",
    "UnsetBlackboard",
    "WasEntryUpdated",
    "SkipUnlessUpdated",
    "WaitValueUpdate",
    "LoopInt",
    "LoopDouble",
    "LoopString",
    "LoopBool",
    "AsyncSequence",
    "AsyncFallback",
    "SequenceStar",
    "TryCatch",
}
_XML_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_\-]*")

#: C++ type names shown in Groot2 for hrc port types; the others take any type.
CPP_TYPES = {str: "std::string", int: "int", float: "double", bool: "bool"}
ANY_CPP_TYPE = "BT::AnyTypeAllowed"

#: The marks of what hrc adds to a BT.CPP file so that the file reads back as the same tree. The
#: main tree's root is ``<Sequence name="hrc_start">`` of the Script that writes the starting
#: blackboard (``<Script name="hrc_blackboard">``) and then the tree's own root; a node that
#: BT.CPP's check of a ReactiveSequence cannot see through (``<Action ID="...">``) is wrapped in a one-child
#: ``<Sequence name="hrc_wrap">``, which passes its child's status through; ``<hrc>`` holds the
#: tree file's other parts (scene, sections, description, keys declared without a value) as YAML.
#: ``repeat_until`` is ``RetryUntilSuccessful(Fallback(condition, ForceFailure(body)))``, its
#: Fallback named ``hrc_repeat_until`` so that the import knows it for one node.
START_SEQUENCE = "hrc_start"
START_WRITER = "hrc_blackboard"
ID_WRAPPER = "hrc_wrap"
REPEAT_UNTIL = "hrc_repeat_until"
SETTINGS = "hrc"
_SCRIPT_KEY = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _json(value: Any) -> str:
    return json.dumps(value, separators=(",", ":"), ensure_ascii=False, default=str)


def number_text(text: str) -> bool:
    """Whether BT.CPP 4.9.1+ would store ``text``, given to a subtree port, as a number."""
    if not text or text != text.strip():
        return False
    try:
        float(text)
    except ValueError:
        return False
    return True


def _plain_string(text: str) -> bool:
    """Whether YAML reads ``text``, unquoted, as that string (not a number, bool or null)."""
    return _RESOLVER.resolve(yaml.ScalarNode, text, (True, False)) == _YAML_STR


def literal_text(value: Any, port_type: Any = object) -> str:
    """A literal port value as BT.CPP keeps it: never taken for a ``{key}``.

    Numbers and booleans are written as themselves, strings as they are, lists and mappings as
    BT.CPP's JSON form (``json:[1,2]``). A string that a port of any type would read back as
    something else (``"7"``, ``"true"``, ``"json:..."``) is written as JSON too (``json:"7"``).

    >>> literal_text({"emotion": "{emotion}"}), literal_text(0.5), literal_text("7"), literal_text("7", str)
    ('json:{"emotion":"{emotion}"}', '0.5', 'json:"7"', '7')
    """
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return repr(value)
    if isinstance(value, str):
        if parse_ref(value) is not None or port_type in (str, Key):
            return value
        if not _plain_string(value) or value.startswith(JSON_PREFIX) or reads_as_key(value):
            return JSON_PREFIX + _json(value)
        return value
    return JSON_PREFIX + _json(value)


def _key_attr(value: Any) -> str:
    """The value of a key-naming port, braced as BT.CPP writes a blackboard entry."""
    key = parse_key(value) if isinstance(value, str) else None
    return "{" + key + "}" if key else literal_text(value)


def _millis(seconds: Any) -> str | None:
    """Seconds as whole milliseconds, or None for a value that is not a literal number."""
    if isinstance(seconds, bool) or not isinstance(seconds, int | float):
        return None
    return str(round(seconds * 1000))


_COUNTS = {"retry": ("attempts", "num_attempts"), "repeat": ("times", "num_cycles")}


def _builtin_attrs(spec: NodeSpec, node_type: NodeType) -> tuple[str, dict[str, str]] | None:
    """The BT.CPP built-in element and its attributes for ``spec``, or None to write it as itself."""
    params = spec.params
    if spec.type == "parallel":
        n = len(spec.children)
        port = node_type.port("success")
        success = params.get("success", port.default if port is not None else "all")
        needed = n if success == "all" else min(1, n) if success == "one" else success
        if isinstance(needed, bool) or not isinstance(needed, int):
            return None
        # hrc fails as soon as more than n - needed children have failed
        return "Parallel", {"success_count": str(needed), "failure_count": str(n - needed + 1)}
    if spec.type in _COUNTS:
        port_name, attribute = _COUNTS[spec.type]
        count = params.get(port_name)
        if isinstance(count, bool) or not isinstance(count, int):
            return None
        return BTCPP_BUILTINS[spec.type], {attribute: str(count)}
    if spec.type in ("timeout", "wait"):
        msec = _millis(params.get("seconds"))
        # a wait of "{key}" seconds stays a `wait`: Sleep's msec would read the key as milliseconds
        return None if msec is None else (BTCPP_BUILTINS[spec.type], {"msec": msec})
    if not params:  # always_failure with a reason stays itself: BT.CPP has no failure reasons
        return BTCPP_BUILTINS[spec.type], {}
    return None


def _refused(loc: Location, message: str, hint: str) -> TreeError:
    return TreeError([Diagnostic(loc, message, hint)])


class _BtcppWriter:
    def __init__(self, tree: TreeSpec, registry: Registry):
        self.tree = tree
        self.registry = registry
        self.models: dict[str, NodeType] = {}  # the types written as themselves
        self.in_main = True  # writing the main tree (else a subtree, whose keys are its own)
        self.queues = _popped_starting_lists(tree)

    def node(self, spec: NodeSpec, parent: ET.Element, parent_tag: str = "") -> None:
        node_type = self.registry.get(spec.type)
        subtree = self.tree.subtrees.get(spec.type) if node_type is None else None
        attrs: dict[str, str] = {}
        loop = self.loop_element(spec) if node_type is not None and spec.type == "loop" else None
        if node_type is not None and spec.type == "repeat_until" and len(spec.children) == 2:
            self.repeat_until(spec, parent)
            return
        if loop is not None:
            tag, ports = loop
        elif subtree is not None:
            tag = "SubTree"
            attrs["ID"] = subtree.name
            ports = self.instance_ports(spec, subtree)
        elif node_type is None:
            tag = self.element_name(spec.type, "Action", attrs)
            ports = {k: literal_text(v) for k, v in spec.params.items()}
        else:
            mapped = _builtin_attrs(spec, node_type) if spec.type in BTCPP_BUILTINS else None
            if mapped is not None:
                tag, ports = mapped
            else:
                self.models.setdefault(node_type.name, node_type)
                tag = self.element_name(spec.type, _model_tag(node_type), attrs)
                ports = {}
                for pname, value in spec.params.items():
                    port = node_type.port(pname)
                    ports[pname] = self.port_text(spec, pname, port, value)
        if spec.name is not None:
            attrs["name"] = spec.name
        attrs.update(ports)
        if parent_tag == "ReactiveSequence" and tag != spec.type and tag != "SubTree" and "ID" in attrs:
            # BT.CPP's check of a ReactiveSequence's children looks their element names up as
            # node IDs: `Action` is none. A one-child Sequence passes the child's status through.
            parent = ET.SubElement(parent, "Sequence", {"name": ID_WRAPPER})
        element = ET.SubElement(parent, tag, attrs)
        for child in spec.children:
            self.node(child, element, tag)

    def repeat_until(self, spec: NodeSpec, parent: ET.Element) -> None:
        """``RetryUntilSuccessful(Fallback(condition, ForceFailure(body)))``: a failed condition
        runs the body, whose end (forced to FAILURE) makes the Retry run the Fallback again."""
        attempts = spec.params.get("attempts")
        attrs = {"name": spec.name} if spec.name is not None else {}
        attrs["num_attempts"] = "-1" if attempts is None else literal_text(attempts)  # -1: no limit
        retry = ET.SubElement(parent, "RetryUntilSuccessful", attrs)
        fallback = ET.SubElement(retry, "Fallback", {"name": REPEAT_UNTIL})
        condition, body = spec.children
        self.node(condition, fallback, "Fallback")
        self.node(body, ET.SubElement(fallback, "ForceFailure"), "ForceFailure")

    def loop_element(self, spec: NodeSpec) -> tuple[str, dict[str, str]] | None:
        """BT.CPP's LoopNode for a ``loop`` whose items it pops as hrc does, with its attributes;
        None to write hrc's own ``loop``: a literal list or a starting value of no one item type."""
        queue = spec.params.get("queue")
        key = parse_ref(queue) if isinstance(queue, str) else None
        text: str | None
        if key:
            kind = self.queues.get(key, str) if self.in_main else str
            text = queue if kind is not None else None
        elif isinstance(queue, list):
            kind = queue_item_type(queue)
            text = queue_text(queue, kind) if kind is not None else None
        else:
            kind, text = None, None
        if kind is None or text is None:
            return None
        ports: dict[str, str] = {}
        for pname, value in spec.params.items():
            ports[pname] = text if pname == "queue" else _key_attr(value) if pname == "value" else str(value)
        return LOOP_ELEMENTS[kind], ports

    @staticmethod
    def port_text(spec: NodeSpec, pname: str, port: Port | None, value: Any) -> str:
        if port is not None and port.names_key:
            return _key_attr(value)
        if port is not None and port.type is KeyMap:  # names to keys: kept literal as JSON
            return JSON_PREFIX + _json(value)
        text = literal_text(value, port.type if port is not None else object)
        if isinstance(value, str) and parse_ref(value) is None and reads_as_key(text):
            raise _refused(
                spec.param_locs.get(pname, spec.loc),
                f"port '{pname}' of '{spec.type}' is the text {value!r}, which BehaviorTree.CPP reads"
                " as a blackboard key",
                "write the key as {key} with no spaces around it, or a text that is not in braces",
            )
        return text

    @staticmethod
    def element_name(type_name: str, model_tag: str, attrs: dict[str, str]) -> str:
        """``<type .../>``, or ``<Action ID="type" .../>`` when the name cannot be an element's."""
        if _XML_NAME.fullmatch(type_name) and type_name not in BTCPP_RESERVED:
            return type_name
        attrs["ID"] = type_name
        return model_tag

    def instance_ports(self, spec: NodeSpec, subtree: SubtreeDef) -> dict[str, str]:
        ports: dict[str, str] = {}
        for pname, port in subtree.ports.items():
            if pname in spec.params:
                value, loc = spec.params[pname], spec.param_locs.get(pname, spec.loc)
            elif port.direction == "in" and port.default is not REQUIRED:
                # BT.CPP has no port defaults for subtrees: an unset port would have no value
                value, loc = port.default, port.loc
            else:
                continue
            if port.direction == "out":
                ports[pname] = _key_attr(value)
            else:
                ports[pname] = self.subtree_literal(value, subtree, port, loc)
        return ports

    def subtree_literal(self, value: Any, subtree: SubtreeDef, port: SubtreePort, loc: Location) -> str:
        """A literal for a subtree port, typed as BT.CPP 4.9.1+ types it: a number-like text is
        stored as an int (no dot) or a double, anything else as a string."""
        if isinstance(value, str) and parse_ref(value) is None and number_text(value):
            raise _refused(
                loc,
                f"the text {value!r} given to port '{port.name}' of subtree '{subtree.name}' would be read"
                " by BehaviorTree.CPP (4.9.1 and later) as a number, not a text",
                "pass it through the blackboard: give it a key under 'blackboard:' and pass '{key}'",
            )
        if isinstance(value, int) and not isinstance(value, bool) and self.wants_float(subtree, port):
            return repr(float(value))  # `1` would be an int, refused by a double port
        return literal_text(value, port.type)

    def wants_float(self, subtree: SubtreeDef, port: SubtreePort) -> bool:
        """Whether the subtree reads ``port`` as a number with a fraction (its type, or a reader's)."""
        if port.type is float:
            return True
        ref = "{" + port.name + "}"
        for spec in subtree.root.walk() if subtree.root is not None else ():
            node_type = self.registry.get(spec.type)
            for pname, value in spec.params.items():
                inner = node_type.port(pname) if node_type is not None else None
                if value == ref and inner is not None and inner.type is float:
                    return True
        return False

    def used_subtrees(self) -> list[SubtreeDef]:
        """The subtrees the main tree instantiates, directly or not (all of them when it has no root)."""
        if self.tree.root is None:
            return list(self.tree.subtrees.values())
        used: set[str] = set()
        pending = [self.tree.root]
        while pending:
            for spec in pending.pop().walk():
                subtree = self.tree.subtrees.get(spec.type)
                if subtree is not None and spec.type not in self.registry and subtree.name not in used:
                    used.add(subtree.name)
                    if subtree.root is not None:
                        pending.append(subtree.root)
        return [s for s in self.tree.subtrees.values() if s.name in used]

    def start(self, parent: ET.Element) -> ET.Element:
        """The Script that writes the starting blackboard, first in the hrc_start Sequence (or
        ``parent`` itself when no key starts with a value)."""
        values = {k: v for k, v in self.tree.blackboard.items() if v is not None}
        if not values:
            return parent
        script: list[str] = []
        for key, value in values.items():
            kind = self.queues.get(key)
            # a list a loop pops is BT.CPP's queue text (`a;b`), which LoopNode splits at each `;`
            text = f"'{queue_text(value, kind)}'" if kind is not None else _script_value(value)
            if not _SCRIPT_KEY.fullmatch(key) or text is None:
                raise _refused(
                    self.tree.blackboard_locs.get(key, Location(self.tree.file, 1, 1)),
                    f"BehaviorTree.CPP's Script cannot write the starting value of key {key!r}"
                    + (" (a key of letters, digits and '_')" if text is not None else f" ({value!r})"),
                    "name the key with letters, digits and '_' only, and give it a finite value",
                )
            script.append(f"{key} := {text}")
        sequence = ET.SubElement(parent, "Sequence", {"name": START_SEQUENCE})
        ET.SubElement(sequence, "Script", {"name": START_WRITER, "code": "; ".join(script)})
        return sequence

    def settings(self, parent: ET.Element) -> None:
        """``<hrc>``: what the tree file says besides its trees, as YAML, when it says anything."""
        text = sections_yaml(self.tree)
        if text:
            ET.SubElement(parent, SETTINGS, {"version": str(self.tree.version)}).text = "\n" + text

    def model(self, parent: ET.Element, subtrees: list[SubtreeDef]) -> None:
        models = ET.SubElement(parent, "TreeNodesModel")
        for name in sorted(self.models):
            node_type = self.models[name]
            element = ET.SubElement(models, _model_tag(node_type), {"ID": name})
            for port in node_type.ports:
                tag = "output_port" if port.direction == "out" else "input_port"
                ET.SubElement(element, tag, _port_model(port)).text = port.doc or None
        for subtree in subtrees:  # BT.CPP's SubTree models: each port's direction, default and doc
            element = ET.SubElement(models, "SubTree", {"ID": subtree.name})
            for sport in subtree.ports.values():
                attrs = {"name": sport.name}
                if sport.type is not object:
                    attrs["type"] = CPP_TYPES.get(sport.type, ANY_CPP_TYPE)
                if sport.direction == "in" and sport.default is not REQUIRED:
                    attrs["default"] = self.subtree_literal(sport.default, subtree, sport, sport.loc)
                if sport.doc:
                    attrs["description"] = sport.doc
                ET.SubElement(element, "output_port" if sport.direction == "out" else "input_port", attrs)
            if subtree.doc:
                ET.SubElement(element, "description").text = subtree.doc


def _script_value(value: Any) -> str | None:
    """``value`` as a literal of BT.CPP's scripting language, or None when it has none."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return literal_text(value) if math.isfinite(value) else None
    if isinstance(value, str) and "'" not in value and not value.startswith(JSON_PREFIX):
        return f"'{value}'"
    # JSON, with the Script's string quote escaped: a text with a quote is JSON too
    return "'" + (JSON_PREFIX + _json(value)).replace("'", "\\u0027") + "'"


def _popped_starting_lists(tree: TreeSpec) -> dict[str, type | None]:
    """The keys with a starting value that a ``loop`` of the main tree pops, each with the type of
    BT.CPP LoopNode that pops the value as hrc does (its items of one type, and a queue text a
    Script can write), or None when none can."""
    out: dict[str, type | None] = {}
    for spec in tree.root.walk() if tree.root is not None else ():
        queue = spec.params.get("queue") if spec.type == "loop" else None
        key = parse_ref(queue) if isinstance(queue, str) else None
        value = tree.blackboard.get(key) if key else None
        if key and value is not None:
            kind = queue_item_type(value) if isinstance(value, list) else None
            text = queue_text(value, kind) if kind is not None else None
            out[key] = kind if text is not None and "'" not in text else None
    return out


def _model_tag(node_type: NodeType) -> str:
    if node_type.name in CONDITIONS:
        return "Condition"
    return {"leaf": "Action", "decorator": "Decorator", "composite": "Control"}[node_type.kind]


def _port_model(port: Port) -> dict[str, str]:
    attrs = {"name": port.name, "type": CPP_TYPES.get(port.type, ANY_CPP_TYPE)}
    if not port.required and port.default is not None:
        if port.names_key:
            attrs["default"] = _key_attr(port.default)
        elif port.type is KeyMap:
            attrs["default"] = JSON_PREFIX + _json(port.default)
        else:
            attrs["default"] = literal_text(port.default, port.type)
    return attrs


def _unique_id(name: str, taken: set[str]) -> str:
    """``name``, else ``name_main``, else ``name_main2``, ... whichever is not taken."""
    candidate, n = (name if name not in taken else f"{name}_main"), 2
    while candidate in taken:
        candidate, n = f"{name}_main{n}", n + 1
    return candidate


def sections_yaml(tree: TreeSpec, block: bool = False) -> str:
    """What the tree file says besides its trees (description, scene, keys declared without a
    value, the sections), as the YAML text of ``<hrc>`` or (``block``: one key a line, for a
    person to edit) of a sidecar ``TREE.hrc.yaml``; empty when it says nothing else."""
    data: dict[str, Any] = {}
    if tree.description:
        data["description"] = tree.description
    if tree.scene is not None:
        data["scene"] = tree.scene
    unset = {k: None for k, v in tree.blackboard.items() if v is None}
    if unset:
        data["blackboard"] = unset
    data.update(tree.section_sources)
    if not data:
        return ""
    flow = False if block else None
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100, default_flow_style=flow)


def to_btcpp(tree: TreeSpec, registry: Registry | None = None, sidecar: bool = False) -> str:
    """BehaviorTree.CPP v4 XML of the tree, as Groot2 opens it and BT.CPP 4.10 reads it.

    Built-ins map to the BT.CPP built-in of the same semantics (``selector`` is ``Fallback``,
    ``parallel: {success: one}`` is ``Parallel success_count="1" failure_count="N"``, times
    in seconds become ``msec``); every other type is written as an element of its own name and
    declared with its ports in ``<TreeNodesModel>``. ``repeat_until`` is the pattern
    ``RetryUntilSuccessful(Fallback(condition, ForceFailure(body)))``, ``loop`` the LoopNode of its
    items' type (``LoopString``, ...) with their text ``a;b``. Key-naming ports are written ``{key}``;
    lists, mappings and key mappings as BT.CPP's ``json:`` values, which it keeps literal.
    A subtree becomes a ``<BehaviorTree>`` of its own and each instance a ``<SubTree ID=..>``
    whose attributes remap its ports; an input port left at its default is written with it, and
    a number is written as the type its readers expect (``1.0`` for a double). Each subtree's ports
    are declared as a ``<SubTree ID=..>`` model (direction, default, doc as ``description``).
    The starting blackboard is written by a leading ``Script``; the rest of the file (scene,
    sections) is kept in ``<hrc>``, which BT.CPP ignores (see :data:`START_SEQUENCE`), so that
    :func:`hrc.orchestrator.btcpp.reader.load_btcpp_text` reads the file back as the same tree.
    With ``sidecar``, ``<hrc>`` is left out: the caller writes :func:`sections_yaml` to the
    sidecar ``TREE.hrc.yaml`` beside the file (``hrc convert --to btcpp --sidecar``), where an
    editor that drops unknown elements does not lose it.

    Raises :class:`~hrc.errors.TreeError`, located at the value, for what BT.CPP cannot hold as
    hrc means it (a number-like text given to a subtree port).
    """
    registry = registry or Registry.default()
    writer = _BtcppWriter(tree, registry)
    subtrees = writer.used_subtrees()
    # a BehaviorTree ID is unique in a file; a tree named like one of its subtrees is renamed
    main_id = _unique_id(tree.name, {s.name for s in subtrees})
    root = ET.Element("root", {"BTCPP_format": "4"})
    if tree.root is not None:
        root.set("main_tree_to_execute", main_id)
        main = ET.SubElement(root, "BehaviorTree", {"ID": main_id})
        writer.node(tree.root, writer.start(main))
    writer.in_main = False
    for subtree in subtrees:
        element = ET.SubElement(root, "BehaviorTree", {"ID": subtree.name})
        if subtree.root is not None:
            writer.node(subtree.root, element)
    writer.model(root, subtrees)
    if not sidecar:  # with a sidecar, the sections go to TREE.hrc.yaml (sections_yaml) instead
        writer.settings(root)
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
