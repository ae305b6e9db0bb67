"""The built-in node types: composites, decorators, blackboard nodes and simple leaves.

Importing this package registers them in :data:`hrc.orchestrator.registry.BUILTINS`.
"""

from . import (  # noqa: F401
    blackboard_nodes,
    composites,
    decorators,
    learning,
    leaves,
    participant_nodes,
    recovery,
)
