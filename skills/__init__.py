"""The skill library: node types that move a robot in a world.

Each skill is a node type (registered through the ``hrc_orchestrator.nodes`` entry point in
``pyproject.toml``) whose motions come from :mod:`hrc.skills.motion`. See :mod:`hrc.skills.skill`
for how to write one.
"""
