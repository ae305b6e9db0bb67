"""The built-in node types: composites, decorators, loops, blackboard and list nodes, simple leaves.

Importing this package registers them in :data:`hrc.orchestrator.registry.BUILTINS`.
"""

from . import blackboard_nodes, composites, decorators, leaves, lists, loops  # noqa: F401
