"""Checking a parsed tree against the node registry before anything runs.

Finds, in one pass over the main tree and every subtree definition: unknown node types (with a
"did you mean"), nodes given children they cannot take or missing the ones they need, unknown,
missing and mistyped ports, malformed ``{key}`` references and keys that are read but never
written, duplicate node names, subtrees that instantiate themselves (directly or not), and trees
whose subtree expansion is too large to build. The registered sections check their own values
(``Section.check``) and node types their nodes against the tree (``NodeType.check_tree``).
Last, the scene names a tree uses are checked against its ``scene:``
(:mod:`hrc.orchestrator.scene_check`).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from hrc.errors import Diagnostic, Location, did_you_mean, shown

from .ports import KeyMap, Port, describe, parse_key, parse_ref, type_matches
from .registry import NodeType, Registry
from .scene_check import check_scene
from .scene_names import SceneLookup, look_up_scene
from .spec import NodeSpec, SubtreeDef, TreeSpec

MAX_EXPANDED_NODES = 50_000

#: Names people coming from other behaviour-tree libraries may type.
SYNONYMS = {
    "fallback": "selector",
    "reactive_fallback": "reactive_selector",
    "priority": "selector",
    "reactivesequence": "reactive_sequence",
    "foreach": "for_each",
    "loop": "for_each",
    "retry_until_successful": "retry",
    "not": "inverter",
    "invert": "inverter",
    "success": "always_success",
    "failure": "always_failure",
    "sleep": "wait",
    "condition": "check",
    "compare": "check",
    "subtree": "(the subtree's own name, e.g. 'fetch_part: {...}')",
}


@dataclass
class _Scope:
    """The main tree or one subtree definition: its own key namespace and node names."""

    label: str
    known: set[str]  # keys that have a value before anything runs
    names: dict[str, Location] = field(default_factory=dict)
    writes: set[str] = field(default_factory=set)
    reads: list[tuple[str, Location]] = field(default_factory=list)
    uses: list[tuple[str, Location]] = field(default_factory=list)  # subtree instantiations


class _Validator:
    def __init__(self, tree: TreeSpec, registry: Registry):
        self.tree = tree
        self.registry = registry
        self.diagnostics: list[Diagnostic] = []
        self.main: _Scope | None = None  # the main tree's scope, once run

    def error(self, loc: Location, message: str, hint: str | None = None) -> None:
        self.diagnostics.append(Diagnostic(loc, message, hint))

    def run(self) -> list[Diagnostic]:
        tree = self.tree
        for name, subtree in tree.subtrees.items():
            if name in self.registry:
                self.error(
                    subtree.loc, f"subtree '{shown(name)}' has the name of a node type", "rename the subtree"
                )
        for section in self.registry.sections():
            if section.key in tree.sections:
                section.check(tree.sections[section.key], tree, self.registry, self)
        scopes: dict[str | None, _Scope] = {}
        for name, subtree in tree.subtrees.items():
            scope = _Scope(f"subtree '{shown(name)}'", set(subtree.ports))
            if subtree.root is not None:
                self.node(subtree.root, scope)
            self.check_keys(scope)
            scopes[name] = scope
        if tree.root is not None:
            scope = _Scope("tree", set(tree.blackboard) | set(tree.extra_keys))
            self.node(tree.root, scope)
            self.check_keys(scope)
            scopes[None] = scope
            self.main = scope
        if not self.check_recursion(scopes):
            self.check_size()
        return self.diagnostics

    # -- nodes -----------------------------------------------------------------------------
    def node(self, spec: NodeSpec, scope: _Scope) -> None:
        if spec.name is not None:
            first = scope.names.get(spec.name)
            if first is not None:
                self.error(
                    spec.loc,
                    f"duplicate node name '{shown(spec.name)}' in the {scope.label}"
                    f" (first at line {first.line})",
                    "node names identify nodes in logs and reports; make them unique",
                )
            else:
                scope.names[spec.name] = spec.loc
        node_type = self.registry.get(spec.type)
        subtree = self.tree.subtrees.get(spec.type)
        if node_type is None and subtree is None:
            candidates = [*self.registry.names(), *self.tree.subtrees]
            hint = did_you_mean(spec.type, candidates, SYNONYMS) or "run 'hrc list' to see the node types"
            self.error(spec.loc, f"unknown node type '{shown(spec.type)}'", hint)
        elif subtree is not None:
            self.instance(spec, subtree, scope)
        else:
            assert node_type is not None
            self.children_shape(spec, node_type)
            self.ports(spec, node_type, scope)
        for child in spec.children:
            self.node(child, scope)

    def children_shape(self, spec: NodeSpec, node_type: NodeType) -> None:
        kind, form, n = node_type.kind, spec.children_form, len(spec.children)
        if spec.broken_children:
            return  # the child that could not be read is reported already
        if kind == "leaf" and form is not None:
            self.error(spec.loc, f"'{shown(spec.type)}' is a leaf and takes no children")
        elif kind == "decorator":
            if form in ("list", "children"):
                self.error(
                    spec.loc,
                    f"'{shown(spec.type)}' is a decorator: it takes one 'child:', not a list",
                    "wrap several nodes in a sequence under 'child:'",
                )
            elif form is None:
                self.error(spec.loc, f"'{shown(spec.type)}' needs a 'child:'")
        elif kind == "composite" and node_type.max_children == 1:  # one `child:`, like a decorator's
            if form in ("list", "children"):
                self.error(
                    spec.loc,
                    f"'{shown(spec.type)}' takes one 'child:', not a list",
                    "wrap several nodes in a sequence under 'child:'",
                )
            elif form is None:
                self.error(spec.loc, f"'{shown(spec.type)}' needs a 'child:'")
        elif kind == "composite":
            if node_type.max_children is not None and n > node_type.max_children:
                self.error(
                    spec.loc, f"'{shown(spec.type)}' takes at most {node_type.max_children} children, got {n}"
                )
            elif form == "child":
                self.error(spec.loc, f"'{shown(spec.type)}' is a composite: give it 'children:' (a list)")
            elif n == 0 and form != "child":
                self.error(
                    spec.loc,
                    f"'{shown(spec.type)}' has no children",
                    "give it a list of nodes under 'children:'",
                )

    def ports(self, spec: NodeSpec, node_type: NodeType, scope: _Scope) -> None:
        if spec.shorthand is not None and not self.apply_shorthand(spec, node_type):
            return
        for pname, value in spec.params.items():
            port = node_type.port(pname)
            if port is None:
                names = [p.name for p in node_type.ports]
                hint = did_you_mean(pname, names) or (
                    f"'{shown(spec.type)}' has ports: {', '.join(names)}"
                    if names
                    else f"'{shown(spec.type)}' has no ports"
                )
                self.error(
                    spec.param_key_locs[pname],
                    f"unknown port '{shown(pname)}' for '{shown(spec.type)}'",
                    hint,
                )
                continue
            self.port_value(spec, port, value, spec.param_locs[pname], scope)
        missing = [p for p in node_type.ports if p.required and p.name not in spec.params]
        for port in missing:
            self.error(
                spec.loc,
                f"'{shown(spec.type)}' is missing port '{port.name}' ({port.type_name})",
                f"{port.name}: {port.doc}" if port.doc else None,
            )
        if node_type.check_tree is not None:
            node_type.check_tree(spec, self.tree, self)
        if node_type.check is not None:
            for pname, problem in node_type.check(spec.params, len(spec.children)):
                loc = spec.param_locs.get(pname, spec.loc)
                self.error(
                    loc, f"bad value {describe(spec.params.get(pname))} for port '{shown(pname)}'", problem
                )

    def apply_shorthand(self, spec: NodeSpec, node_type: NodeType) -> bool:
        assert spec.shorthand is not None
        value, loc = spec.shorthand
        candidates = [p for p in node_type.ports if p.required] or list(node_type.ports)
        if len(candidates) != 1:
            names = ", ".join(p.name for p in node_type.ports) or "none"
            self.error(
                loc,
                f"'{shown(spec.type)}' takes its ports as a mapping, not a bare value {shown(repr(value))}",
                f"write '{spec.type}: {{port: value}}'; its ports are: {names}",
            )
            return False
        spec.params = {candidates[0].name: value}
        spec.param_locs = {candidates[0].name: loc}
        spec.param_key_locs = {candidates[0].name: loc}
        spec.shorthand = None
        return True

    def port_value(self, spec: NodeSpec, port: Port, value: Any, loc: Location, scope: _Scope) -> None:
        if port.type is KeyMap:
            keys = value.values() if isinstance(value, dict) else None
            parsed = (
                [parse_key(v) if isinstance(v, str) else None for v in keys] if keys is not None else [None]
            )
            if not isinstance(value, dict) or None in parsed:
                self.error(
                    loc,
                    f"port '{port.name}' of '{shown(spec.type)}' maps names to blackboard keys; "
                    f"got {describe(value)}",
                    'write it like {emotion: "{emotion}"}',
                )
                return
            scope.reads.extend((key, loc) for key in parsed if key is not None)
            return
        if port.names_key:
            key = parse_key(value) if isinstance(value, str) else None
            if key is None:
                self.error(
                    loc,
                    f"port '{port.name}' of '{spec.type}' names a blackboard key; got {describe(value)}",
                    "write a key name of letters, digits, '_' and '.', like 'part' or '{part}'",
                )
                return
            (scope.writes.add(key) if port.direction == "out" else scope.reads.append((key, loc)))
            return
        ref = parse_ref(value)
        if ref == "":
            self.error(
                loc,
                f"malformed reference {shown(repr(value))}",
                "a reference is '{key}' with no spaces inside",
            )
        elif ref is not None:
            if port.static:
                self.error(
                    loc,
                    f"port '{port.name}' of '{shown(spec.type)}' takes a literal value, not a reference",
                    "it shapes the tree when it is built, before any key has a value",
                )
            else:
                scope.reads.append((ref, loc))
        else:
            problem = port.check_literal(value)
            if problem:
                self.error(
                    loc,
                    f"bad value {describe(value)} for port '{port.name}' of '{shown(spec.type)}'",
                    problem,
                )

    def instance(self, spec: NodeSpec, subtree: SubtreeDef, scope: _Scope) -> None:
        scope.uses.append((subtree.name, spec.loc))
        if spec.children_form is not None:
            self.error(spec.loc, f"subtree instance '{shown(spec.type)}' takes no children")
        if spec.shorthand is not None:
            value, loc = spec.shorthand
            self.error(
                loc, f"subtree '{shown(spec.type)}' takes its ports as a mapping, not {shown(repr(value))}"
            )
        for pname, value in spec.params.items():
            loc = spec.param_locs[pname]
            port = subtree.ports.get(pname)
            if port is None:
                names = list(subtree.ports)
                hint = did_you_mean(pname, names) or (
                    f"subtree '{shown(subtree.name)}' has ports: {', '.join(names)}"
                    if names
                    else "it has no ports"
                )
                self.error(
                    spec.param_key_locs[pname],
                    f"unknown port '{shown(pname)}' for subtree '{shown(subtree.name)}'",
                    hint,
                )
                continue
            if port.direction == "out":
                key = parse_key(value) if isinstance(value, str) else None
                if key is None:
                    self.error(
                        loc, f"output port '{shown(pname)}' names a blackboard key; got {describe(value)}"
                    )
                else:
                    scope.writes.add(key)
                continue
            ref = parse_ref(value)
            if ref == "":
                self.error(
                    loc,
                    f"malformed reference {shown(repr(value))}",
                    "a reference is '{key}' with no spaces inside",
                )
            elif ref is not None:
                scope.reads.append((ref, loc))
            elif not type_matches(port.type, value):
                self.error(
                    loc,
                    f"bad value {describe(value)} for port '{shown(pname)}'"
                    f" of subtree '{shown(subtree.name)}'",
                )
        for port in subtree.ports.values():
            if port.required and port.name not in spec.params:
                self.error(
                    spec.loc,
                    f"subtree '{shown(subtree.name)}' is missing port '{port.name}'",
                    port.doc or f"declared at line {port.loc.line}",
                )

    # -- whole-scope checks ----------------------------------------------------------------
    def check_keys(self, scope: _Scope) -> None:
        defined = scope.known | scope.writes
        for key, loc in scope.reads:
            if key in defined:
                continue
            hint = did_you_mean(key, sorted(defined))
            where = "under 'blackboard:'" if scope.label == "tree" else "as a port of the subtree"
            self.error(
                loc,
                f"key '{shown(key)}' is read here but nothing in the {scope.label} gives it a value",
                hint or f"give it an initial value {where}, or write it with an output port (e.g. 'set')",
            )

    def check_recursion(self, scopes: dict[str | None, _Scope]) -> bool:
        """Report subtrees that instantiate themselves; True when any does."""
        graph = {name: scope.uses for name, scope in scopes.items() if name is not None}
        found = False
        reported: set[str] = set()
        state: dict[str, int] = {}

        def visit(name: str, chain: list[str]) -> None:
            nonlocal found
            state[name] = 1
            for used, loc in graph.get(name, []):
                if state.get(used) == 1:
                    cycle = [*chain[chain.index(used) :], used] if used in chain else [name, used]
                    if used not in reported:
                        reported.add(used)
                        found = True
                        self.error(
                            loc,
                            f"subtree '{shown(used)}' instantiates itself: {' -> '.join(cycle)}",
                            "trees are finite: use repeat, repeat_until, loop or for_each to do something "
                            "several times",
                        )
                elif state.get(used) is None and used in graph:
                    visit(used, [*chain, used])
            state[name] = 2

        for name in graph:
            if state.get(name) is None:
                visit(name, [name])
        return found

    def check_size(self) -> None:
        sizes: dict[str, int] = {}

        def size(spec: NodeSpec | None) -> int:
            if spec is None:
                return 0
            total = 0
            for node in spec.walk():
                total += 1
                sub = self.tree.subtrees.get(node.type)
                if sub is not None and node.type not in self.registry:
                    if sub.name not in sizes:
                        sizes[sub.name] = 0  # guards against a cycle already reported
                        sizes[sub.name] = size(sub.root)
                    total += sizes[sub.name]
                if total > MAX_EXPANDED_NODES:
                    return total
            return total

        if self.tree.root is not None:
            n = size(self.tree.root)
            if n > MAX_EXPANDED_NODES:
                if self.tree.subtrees:
                    message = f"the tree expands to more than {MAX_EXPANDED_NODES} nodes through its subtrees"
                    hint = "nested subtree instances multiply; use for_each over a list instead"
                else:
                    message = f"the tree has more than {MAX_EXPANDED_NODES} nodes"
                    hint = "no task needs that many: repeat or for_each run a node many times"
                self.error(self.tree.root.loc, message, hint)


def blackboard_keys(tree: TreeSpec, registry: Registry) -> set[str]:
    """The keys of the main tree's blackboard: those under ``blackboard:`` and those its nodes read
    or write (what ``hrc run --set`` may set; keys of subtree definitions are the subtrees' own)."""
    validator = _Validator(tree, registry)
    validator.run()
    main = validator.main
    if main is None:
        return set(tree.blackboard)
    return set(tree.blackboard) | main.writes | {key for key, _ in main.reads}


def validate(tree: TreeSpec, registry: Registry, scene: SceneLookup | None = None) -> list[Diagnostic]:
    """Every problem of ``tree`` against ``registry`` and its scene (empty when the tree is valid).

    ``scene`` is what is known of the tree's scene; by default the world plug-in describes it
    (no scene checks without a plug-in that can)."""
    validator = _Validator(tree, registry)
    diagnostics = validator.run()
    if tree.scene is not None:
        check_scene(tree, registry, validator, scene or look_up_scene(tree.scene))
    return diagnostics
