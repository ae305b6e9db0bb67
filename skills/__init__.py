"""The skill library: node types that move a robot in a MuJoCo world.

Each skill is a node type (registered through the ``hrc_orchestrator.nodes`` entry point in
``pyproject.toml``) whose motions come from :mod:`skills.motion`. See :mod:`skills.skill` for
how to write one.
"""

import scenes  # noqa: F401 - picks headless rendering before anything imports mujoco
