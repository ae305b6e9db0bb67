"""The built-in node types: composites, decorators, blackboard nodes and simple leaves.

Importing this package registers them in :data:`hrc.orchestrator.registry.BUILTINS`.
"""

from . import blackboard_nodes, composites, decorators, leaves  # noqa: F401
