"""Turning a validated :class:`~hrc.orchestrator.spec.TreeSpec` into a py_trees tree.

All the work of the YAML layer happens here, once per episode: ports become constants or
blackboard keys resolved to their absolute names, subtrees are expanded with their key
remapping, and every behaviour — a :class:`~hrc.orchestrator.tree_node.TreeNode` — is placed in
the tree with its ``path`` (as in the event log) and ``type_name`` (the YAML node type). What is
left to tick is the behaviours themselves — no layer of the YAML between them and py_trees.

>>> from orchestrator import load_tree_text, MemoryWorld
>>> tree = load_tree_text("version: 1\\nroot: {sequence: [always_success]}")
>>> root = build_tree(tree, new_context(MemoryWorld(), tree, seed=0))
>>> [b.path for b in root.iterate()]
['/sequence/always_success', '/sequence']
"""

from __future__ import annotations

import copy
from typing import Any

import numpy as np
import py_trees
from py_trees.common import Status

from hrc.errors import RegistryError

from .blackboard import Blackboard
from .node import Const, Context, Ref
from .ports import REQUIRED, KeyMap, parse_key, parse_ref
from .registry import BuildArgs, Registry
from .spec import NodeSpec, SubtreeDef, TreeSpec
from .tree_node import TreeNode
from .world import World


class SubtreeInstance(TreeNode, py_trees.decorators.Decorator):
    """The node a subtree instance becomes: writes its literal ports, then runs the subtree."""

    def __init__(self, name: str, child: py_trees.behaviour.Behaviour, context: Context, inits: list):
        super().__init__(name=name, child=child)
        self.context = context
        self.inits = inits  # [(absolute key, literal value)]

    def initialise(self) -> None:
        data = self.context.blackboard.data
        for key, value in self.inits:
            data[key] = copy.deepcopy(value)

    def update(self) -> Status:
        return self.decorated.status


class _Scope:
    __slots__ = ("prefix", "remap")

    def __init__(self, prefix: str, remap: dict[str, str]):
        self.prefix = prefix
        self.remap = remap

    def resolve(self, key: str) -> str:
        return self.remap.get(key) or self.prefix + key


class _Builder:
    def __init__(self, tree: TreeSpec, registry: Registry, context: Context):
        self.tree = tree
        self.registry = registry
        self.context = context

    def node(self, spec: NodeSpec, scope: _Scope, path: str) -> TreeNode:
        children_paths = _child_paths(spec.children, path)
        node_type = self.registry.get(spec.type)
        if node_type is None:
            behaviour = self.instance(spec, self.tree.subtrees[spec.type], scope, path)
        else:
            children = [self.node(c, scope, p) for c, p in zip(spec.children, children_paths, strict=True)]
            inputs: dict[str, Any] = {}
            keys: dict[str, str | None] = {}
            for port in node_type.ports:
                value = spec.params.get(port.name, port.default)
                if port.type is KeyMap:  # names to absolute keys, read when the node runs
                    mapping = value or {}
                    inputs[port.name] = Const(
                        {k: scope.resolve(parse_key(v) or "") for k, v in mapping.items()}
                    )
                    continue
                if port.names_key:
                    key = parse_key(value) if isinstance(value, str) else None
                    keys[port.name] = scope.resolve(key) if key else None
                    continue
                ref = parse_ref(value) if port.name in spec.params else None
                inputs[port.name] = Ref(scope.resolve(ref), port) if ref else Const(value)
            args = BuildArgs(spec.label, self.context, inputs, keys, children)
            behaviour = node_type.factory(args)
            if not isinstance(behaviour, TreeNode):
                raise RegistryError(
                    f"node type '{spec.type}' ({node_type.source}) made a {type(behaviour).__qualname__}, "
                    "not a hrc.orchestrator.TreeNode"
                )
        behaviour.place(self.context, path, spec.type)
        return behaviour

    def instance(self, spec: NodeSpec, subtree: SubtreeDef, scope: _Scope, path: str) -> TreeNode:
        prefix = path + "/"
        remap: dict[str, str] = {}
        inits: list[tuple[str, Any]] = []
        for pname, port in subtree.ports.items():
            if pname in spec.params:
                value = spec.params[pname]
                key = parse_key(value) if port.direction == "out" else parse_ref(value)
                if key:
                    remap[pname] = scope.resolve(key)
                else:
                    inits.append((prefix + pname, value))
            elif port.default is not REQUIRED:
                inits.append((prefix + pname, port.default))
        assert subtree.root is not None
        inner = _Scope(prefix, remap)
        child = self.node(subtree.root, inner, prefix + subtree.root.label)
        return SubtreeInstance(spec.label, child, self.context, inits)


def _child_paths(children: list[NodeSpec], path: str) -> list[str]:
    """Paths of siblings; a label that repeats gets ``#2``, ``#3``... so paths stay unique."""
    seen: dict[str, int] = {}
    out = []
    for child in children:
        label = child.label
        seen[label] = seen.get(label, 0) + 1
        out.append(f"{path}/{label}" if seen[label] == 1 else f"{path}/{label}#{seen[label]}")
    return out


def initial_blackboard(tree: TreeSpec, overrides: dict[str, Any] | None = None) -> Blackboard:
    """A fresh blackboard for an episode: the file's initial values, then ``overrides``."""
    values = copy.deepcopy(tree.blackboard)
    values.update(copy.deepcopy(overrides or {}))
    return Blackboard(values)


def episode_seed(seed: int, episode: int) -> int:
    """The seed of episode ``episode`` of a run seeded with ``seed`` (independent of episode count)."""
    return int(np.random.SeedSequence([seed, episode]).generate_state(1)[0])


def new_context(
    world: World,
    tree: TreeSpec,
    seed: int,
    episode: int = 0,
    blackboard: dict[str, Any] | None = None,
) -> Context:
    """The shared context of one episode (blackboard, seeded random generator, world)."""
    rng = np.random.default_rng(np.random.SeedSequence([seed, episode, 1]))
    return Context(
        world=world,
        blackboard=initial_blackboard(tree, blackboard),
        rng=rng,
        episode=episode,
        tree_file=tree.file,
    )


def build_tree(tree: TreeSpec, context: Context, registry: Registry | None = None) -> TreeNode:
    """Build the py_trees tree of ``tree`` for one episode."""
    if tree.root is None:
        raise ValueError(f"{tree.file}: the tree has no 'root' (a file of subtrees can only be included)")
    registry = registry or Registry.default()
    builder = _Builder(tree, registry, context)

    def build_node(node_type: str, params: dict[str, Any], path: str, name: str | None = None) -> TreeNode:
        """A node built while the episode runs (a handling action), with literal ports only."""
        assert tree.root is not None
        spec = NodeSpec(node_type, tree.root.loc, name=name, params=dict(params))
        return builder.node(spec, _Scope("", {}), path)

    context.build_node = build_node
    return builder.node(tree.root, _Scope("", {}), "/" + tree.root.label)
