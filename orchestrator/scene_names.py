"""What a tree's scene names, as the validator sees it: parts, places, frames and cameras.

The core never imports a simulator: the names come from the world plug-in of the
``hrc_orchestrator.worlds`` entry points (the MuJoCo world's is ``hrc.scenes.plugin``), which
reads them from the scene file without opening a world. A port declares what kind of name its
literal is (``Input("part", str, names="part")``); the validator checks every such literal
against these names::

    scene = look_up_scene("box_assembly")   # None when no world plug-in describes scenes
    "heater" in scene.of("part")            # True

A plug-in describes a scene with ``describe_scene(scene)`` (raising an
:class:`~hrc.errors.InputError` for an unknown or unreadable scene) and lists its shipped
scenes with ``shipped_scenes()``; a plug-in without ``describe_scene`` is not checked against.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

from hrc.errors import InputError

from .world import world_plugin

#: The kinds of scene name a port may declare (``Input(..., names="place")``).
NAME_KINDS = ("part", "place", "frame", "camera")


class SceneNames(Protocol):
    """The names of one scene, as a world plug-in's ``describe_scene`` returns them."""

    @property
    def parts(self) -> Sequence[str]:
        """The parts: what the robot picks and the person takes (MuJoCo: the free bodies)."""

    @property
    def places(self) -> Sequence[str]:
        """Where parts go (MuJoCo: the ``place_*`` sites)."""

    @property
    def frames(self) -> Sequence[str]:
        """Everything the robot can aim at by name, the parts and places included (sites, bodies)."""

    @property
    def cameras(self) -> Sequence[str]:
        """The cameras a video can be rendered from."""

    @property
    def robot(self) -> str:
        """The robot the world opens with."""


@dataclass(frozen=True)
class SceneLookup:
    """What the validator knows of the scene a tree names: its names, or why it has none."""

    names: SceneNames | None
    problem: str | None = None  # why the scene could not be described (unknown, unreadable)
    shipped: tuple[str, ...] = ()  # the plug-in's shipped scenes, for a did-you-mean

    def of(self, kind: str) -> Sequence[str]:
        """The names of ``kind`` (one of :data:`NAME_KINDS`); empty without names."""
        if self.names is None:
            return ()
        return {
            "part": self.names.parts,
            "place": self.names.places,
            "frame": self.names.frames,
            "camera": self.names.cameras,
        }[kind]


def look_up_scene(scene: str, kind: str = "mujoco") -> SceneLookup | None:
    """Describe ``scene`` through the world plug-in ``kind``; None when no installed plug-in
    describes scenes (then nothing is checked against a scene)."""
    plugin = world_plugin(kind)
    describe: Callable[[str], SceneNames] | None = getattr(plugin, "describe_scene", None)
    if describe is None:
        return None
    listing: Callable[[], Sequence[str]] | None = getattr(plugin, "shipped_scenes", None)
    shipped = tuple(listing()) if listing is not None else ()
    try:
        return SceneLookup(describe(scene), shipped=shipped)
    except (InputError, OSError) as exc:
        return SceneLookup(None, str(exc), shipped)
