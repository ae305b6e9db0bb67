"""The registry of node types: names the YAML uses, with their declared ports.

Built-in node types register here; third-party packages add theirs through the entry-point group
``hrc_orchestrator.nodes`` — in the plug-in's ``pyproject.toml``::

    [project.entry-points."hrc_orchestrator.nodes"]
    beep = "my_package.nodes:Beep"

The entry point's value is a :class:`~hrc.orchestrator.node.Node` subclass (registered under its
``type_name``) or a :class:`NodeType`. ``hrc list`` shows every registered type with its ports.

Tree-file sections (top-level keys such as ``carry`` or ``policies``) are registered here too, in
the group ``hrc_orchestrator.sections``: the value is a
:class:`~hrc.orchestrator.section.Section` subclass or instance (see that module).

>>> reg = Registry.default()
>>> reg.get("sequence").kind
'composite'
"""

from __future__ import annotations

import logging
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from importlib import import_module, metadata
from typing import TYPE_CHECKING, Any

from hrc.errors import RegistryError

from .btcpp.rules import btcpp_name, model_name_problem, port_name_problem
from .carry import CarrySection
from .node import Context
from .ports import Port
from .section import CORE_SECTIONS, Reporter, Section
from .tree_node import TreeNode

if TYPE_CHECKING:
    from .spec import NodeSpec, TreeSpec

ENTRY_POINT_GROUP = "hrc_orchestrator.nodes"
SECTIONS_ENTRY_POINT_GROUP = "hrc_orchestrator.sections"
_log = logging.getLogger(__name__)  # plug-ins that cannot be loaded are warned of here
#: The module whose import registers the built-in node types (see :meth:`Registry.default`).
BUILTIN_NODES = f"{__package__}.nodes"
KINDS = ("leaf", "decorator", "composite")


@dataclass
class BuildArgs:
    """What a node type's factory receives to make its behaviour."""

    name: str
    context: Context
    inputs: dict[str, Any]  # value port name -> Const | Ref
    keys: dict[str, str | None]  # key-naming port (outputs, Key inputs) -> absolute key or None
    children: list[TreeNode] = field(default_factory=list)

    def literal(self, port: str) -> Any:
        """The literal value of a static port."""
        return self.inputs[port].value


#: Makes a node type's behaviour: a :class:`~hrc.orchestrator.tree_node.TreeNode` (the builder
#: refuses anything else), e.g. a subclass of TreeNode and a py_trees composite or decorator.
Factory = Callable[[BuildArgs], TreeNode]
#: A node type's check of one of its nodes against the whole tree (e.g. that the policy it names is
#: declared): reports problems through the reporter, at the node's locations.
TreeCheck = Callable[["NodeSpec", "TreeSpec", Reporter], None]


@dataclass(frozen=True)
class NodeType:
    """A registered node type: its YAML name, kind, ports, doc line and factory."""

    name: str
    kind: str
    ports: tuple[Port, ...]
    doc: str
    factory: Factory
    source: str = "builtin"
    #: Optional extra check at validation time: (params, number of children) -> [(port, problem)].
    check: Callable[[dict[str, Any], int], list[tuple[str, str]]] | None = None
    #: Optional check of a node against the tree it is in (its sections, subtrees), at validation.
    check_tree: TreeCheck | None = None
    #: A composite that takes at most this many children (1: the file gives it one ``child:``).
    max_children: int | None = None
    #: The world protocols a node of this type needs (a skill: a robot world), so that a tree
    #: run without a scene is refused before it starts (:func:`hrc.orchestrator.needs.unmet_needs`).
    needs_world: tuple[type, ...] = ()

    def port(self, name: str) -> Port | None:
        for port in self.ports:
            if port.name == name:
                return port
        return None

    @classmethod
    def from_class(cls, node_class: type, source: str = "builtin") -> NodeType:
        """Make a NodeType from a :class:`~hrc.orchestrator.node.Node` subclass."""
        name = getattr(node_class, "type_name", "")
        if not name:
            raise RegistryError(f"{node_class.__qualname__} has no type_name")
        ports = tuple(getattr(node_class, "ports", ()))

        def factory(args: BuildArgs) -> TreeNode:
            node: TreeNode = node_class(args.name, args.context, args.inputs, args.keys)
            return node

        doc = (node_class.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        kind = getattr(node_class, "kind", "leaf")
        check_tree = getattr(node_class, "check_tree", None)
        needs = tuple(getattr(node_class, "needs_world", ()))
        return cls(name, kind, ports, doc, factory, source, check_tree=check_tree, needs_world=needs)

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description, as printed by ``hrc list --json``."""
        return {
            "name": self.name,
            "kind": self.kind,
            "doc": self.doc,
            "source": self.source,
            "ports": [p.describe() for p in self.ports],
        }


RESERVED_PORTS = ("name", "child", "children")


class Registry:
    """Node types by name."""

    _default: Registry | None = None

    def __init__(self) -> None:
        self._types: dict[str, NodeType] = {}
        self._sections: dict[str, Section[Any]] = {}  # in the order registered
        self.problems: list[str] = []  # plug-ins that could not be loaded

    def register(self, node_type: NodeType | type, source: str | None = None) -> NodeType:
        """Add a node type (a NodeType or a Node subclass); its name must be new."""
        if not isinstance(node_type, NodeType):
            node_type = NodeType.from_class(node_type, source or "builtin")
        if node_type.kind not in KINDS:
            raise RegistryError(f"node type '{node_type.name}': kind must be one of {KINDS}")
        problem = model_name_problem(node_type.name)
        if problem is not None:  # the name is also the type's element in BehaviorTree.CPP XML
            raise RegistryError(
                f"node type name {node_type.name!r}: {problem}; did you mean '{btcpp_name(node_type.name)}'?"
            )
        if node_type.name in self._types:
            other = self._types[node_type.name].source
            raise RegistryError(f"node type '{node_type.name}' is already registered (by {other})")
        seen: set[str] = set()
        for port in node_type.ports:
            if port.name in RESERVED_PORTS or port.name in seen or port_name_problem(port.name):
                raise RegistryError(f"node type '{node_type.name}': bad or repeated port name '{port.name}'")
            seen.add(port.name)
        self._types[node_type.name] = node_type
        return node_type

    def get(self, name: str) -> NodeType | None:
        return self._types.get(name)

    def __contains__(self, name: object) -> bool:
        return name in self._types

    def __iter__(self) -> Iterator[NodeType]:
        return iter(sorted(self._types.values(), key=lambda t: t.name))

    def names(self) -> list[str]:
        return sorted(self._types)

    def copy(self) -> Registry:
        """A registry with the same types and sections, to which a test can add its own."""
        other = Registry()
        other._types = dict(self._types)
        other._sections = dict(self._sections)
        other.problems = list(self.problems)
        return other

    # -- sections ---------------------------------------------------------------------------
    def register_section(self, section: Section[Any] | type[Section[Any]]) -> Section[Any]:
        """Add a tree-file section (a Section subclass or instance); its key must be new."""
        if isinstance(section, type):
            section = section()
        if not isinstance(section, Section):
            raise RegistryError(f"{section!r} is not a Section")
        key = section.key
        if not key or not key.isidentifier() or key in CORE_SECTIONS:
            raise RegistryError(f"section key {key!r} must be a new identifier, not one of {CORE_SECTIONS}")
        if key in self._sections:
            raise RegistryError(
                f"section '{key}' is already registered (by {type(self._sections[key]).__name__})"
            )
        self._sections[key] = section
        return section

    def section(self, key: str) -> Section[Any] | None:
        """The section registered under the top-level key ``key``, if any."""
        return self._sections.get(key)

    def sections(self) -> list[Section[Any]]:
        """The registered sections, in the order they were registered (built-ins first)."""
        return list(self._sections.values())

    def load_section_entry_points(self, group: str = SECTIONS_ENTRY_POINT_GROUP) -> None:
        """Register the sections that installed packages declare in ``group``."""
        for entry in sorted(metadata.entry_points(group=group), key=lambda e: e.name):
            source = f"{entry.dist.name if entry.dist is not None else '?'} ({entry.value})"
            try:
                loaded = entry.load()
                section = loaded() if isinstance(loaded, type) else loaded
                if getattr(section, "key", None) != entry.name:
                    key = getattr(section, "key", None)
                    raise RegistryError(f"entry point is named '{entry.name}' but the section is {key!r}")
                self.register_section(section)
            except Exception as exc:  # a broken plug-in must not take the others down
                self.problems.append(f"plug-in section '{entry.name}' from {source}: {exc}")

    def load_entry_points(self, group: str = ENTRY_POINT_GROUP) -> None:
        """Register the node types that installed packages declare in ``group``."""
        for entry in sorted(metadata.entry_points(group=group), key=lambda e: e.name):
            dist = entry.dist.name if entry.dist is not None else "?"
            source = f"{dist} ({entry.value})"
            try:
                loaded = entry.load()
                node_type = loaded if isinstance(loaded, NodeType) else NodeType.from_class(loaded, source)
                if node_type.name != entry.name:
                    raise RegistryError(
                        f"entry point is named '{entry.name}' but the node type is '{node_type.name}'"
                    )
                if isinstance(loaded, NodeType):
                    node_type = NodeType(**{**node_type.__dict__, "source": source})
                self.register(node_type)
            except Exception as exc:  # a broken plug-in must not take the others down
                self.problems.append(f"plug-in node type '{entry.name}' from {source}: {exc}")

    @classmethod
    def default(cls) -> Registry:
        """The built-in node types plus every installed plug-in (loaded once per process).

        The built-ins register themselves into :data:`BUILTINS` when their modules are imported,
        which the first call does (:data:`BUILTIN_NODES`).
        """
        if cls._default is None:
            # The built-in nodes' modules (py_trees, numpy) are loaded here, by name, rather than
            # when the package is imported, so that `hrc --help` starts at once; they import this
            # module (and register into BUILTINS), never the other way round.
            import_module(BUILTIN_NODES)
            registry = BUILTINS.copy()
            registry.load_entry_points()
            registry.load_section_entry_points()
            for problem in registry.problems:
                _log.warning(problem)
            cls._default = registry
        return cls._default

    @classmethod
    def reset_default(cls) -> None:
        """Forget the cached default registry (after installing a plug-in in a running process)."""
        cls._default = None


BUILTINS = Registry()
BUILTINS.register_section(CarrySection)  # the core's own section, registered as a package's would be


def builtin(node_class: type) -> type:
    """Class decorator that registers a built-in Node subclass."""
    BUILTINS.register(node_class)
    return node_class


def builtin_factory(
    name: str,
    kind: str,
    ports: tuple[Port, ...],
    doc: str,
    check: Callable[[dict[str, Any], int], list[tuple[str, str]]] | None = None,
    *,
    check_tree: TreeCheck | None = None,
    max_children: int | None = None,
) -> Callable[[Factory], Factory]:
    """Decorator that registers a built-in factory function (for wrapped py_trees classes)."""

    def wrap(factory: Factory) -> Factory:
        node_type = NodeType(
            name, kind, ports, doc, factory, check=check, check_tree=check_tree, max_children=max_children
        )
        BUILTINS.register(node_type)
        return factory

    return wrap
