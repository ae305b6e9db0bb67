"""The MuJoCo world as a plug-in of the ``hrc_orchestrator.worlds`` entry-point group (``mujoco``).

A world plug-in is a module (or any object) with ``open_world(scene, **options)``; this one also
names what a scene holds without opening a world (``describe_scene``) and lists the shipped
scenes, which is how ``hrc validate`` checks a tree's names against its scene::

    [project.entry-points."hrc_orchestrator.worlds"]
    mujoco = "hrc.scenes.plugin"
"""

from __future__ import annotations

from importlib import import_module
from typing import TYPE_CHECKING, Any

from .catalog import shipped_scenes
from .scene_names import SceneNames, describe_scene

if TYPE_CHECKING:
    from .world import open_world

__all__ = ["SceneNames", "describe_scene", "open_world", "shipped_scenes"]


def __getattr__(name: str) -> Any:
    """``open_world`` is loaded when a world is opened: naming what a scene holds (``hrc
    validate``) needs neither MuJoCo's world nor its modules."""
    if name != "open_world":
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = import_module(".world", __package__).open_world
    globals()[name] = value
    return value
