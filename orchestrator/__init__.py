"""hrc-orchestrator: behaviour trees in YAML for human-robot collaborative assembly.

The Python API in a few lines::

    from hrc import load_tree, run

    tree = load_tree("trees/assembly_demo.yaml")    # validates; raises TreeError
    result = run(tree, episodes=3, seed=1)          # headless, on the simulated clock
    assert result.ok, result.report()["summary"]

Node types subclass :class:`Node` (composites and decorators: :class:`TreeNode` with a py_trees
class); worlds implement :class:`World`; a tree file's sections (top-level keys owned by a module)
subclass :class:`Section`.
"""

from importlib import import_module
from typing import TYPE_CHECKING, Any

from hrc.errors import Diagnostic, HrcError, InputError, Location, TreeError

if TYPE_CHECKING:  # the names below, loaded on first use (see __getattr__)
    from py_trees.common import Status

    from .blackboard import Blackboard
    from .context_key import ContextKey
    from .node import Context, Node, PortError
    from .ports import REQUIRED, Input, Key, Output, Port
    from .registry import NodeType, Registry
    from .runner import EpisodeResult, Runner, RunResult, run
    from .section import RunSetup, Section, Session
    from .spec import TreeSpec
    from .tree_node import TreeNode, TreeObserver
    from .treefile import find_tree, load_tree, load_tree_text
    from .world import MemoryWorld, World

#: Where each name of the API lives. Importing this package loads none of them (nor numpy or
#: py_trees), so that ``hrc --help`` and the other light commands start at once; the first use
#: of a name imports its module (the registry module brings the built-in node types with it).
_EXPORTS = {
    "Status": "py_trees.common",
    "Blackboard": ".blackboard",
    "ContextKey": ".context_key",
    **dict.fromkeys(("Context", "Node", "PortError"), ".node"),
    **dict.fromkeys(("REQUIRED", "Input", "Key", "Output", "Port"), ".ports"),
    **dict.fromkeys(("NodeType", "Registry"), ".registry"),
    **dict.fromkeys(("EpisodeResult", "Runner", "RunResult", "run"), ".runner"),
    **dict.fromkeys(("RunSetup", "Section", "Session"), ".section"),
    "TreeSpec": ".spec",
    **dict.fromkeys(("TreeNode", "TreeObserver"), ".tree_node"),
    **dict.fromkeys(("find_tree", "load_tree", "load_tree_text"), ".treefile"),
    **dict.fromkeys(("MemoryWorld", "World"), ".world"),
}


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(import_module(module, __name__), name)
    globals()[name] = value  # once loaded, an attribute like any other
    return value


__version__ = "0.1.0"

__all__ = [
    "REQUIRED",
    "Blackboard",
    "Context",
    "ContextKey",
    "Diagnostic",
    "EpisodeResult",
    "HrcError",
    "Input",
    "InputError",
    "Key",
    "Location",
    "MemoryWorld",
    "Node",
    "NodeType",
    "Output",
    "Port",
    "PortError",
    "Registry",
    "RunResult",
    "RunSetup",
    "Runner",
    "Section",
    "Session",
    "Status",
    "TreeError",
    "TreeNode",
    "TreeObserver",
    "TreeSpec",
    "World",
    "find_tree",
    "load_tree",
    "load_tree_text",
    "run",
]
