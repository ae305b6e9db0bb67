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

from py_trees.common import Status

from hrc.errors import Diagnostic, HrcError, InputError, Location, TreeError

from . import nodes  # noqa: F401 - the built-in node types register themselves into registry.BUILTINS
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
