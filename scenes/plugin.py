"""The MuJoCo world as a plug-in of the ``hrc_orchestrator.worlds`` entry-point group (``mujoco``).

A world plug-in is a module (or any object) with ``open_world(scene, **options)``; this one also
names what a scene holds without opening a world (``describe_scene``) and lists the shipped
scenes, which is how ``hrc validate`` checks a tree's names against its scene::

    [project.entry-points."hrc_orchestrator.worlds"]
    mujoco = "hrc.scenes.plugin"
"""

from __future__ import annotations

from .catalog import shipped_scenes
from .scene_names import SceneNames, describe_scene
from .world import open_world

__all__ = ["SceneNames", "describe_scene", "open_world", "shipped_scenes"]
