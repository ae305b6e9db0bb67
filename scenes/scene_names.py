"""What a scene names — its parts, places, frames and cameras — read from its MJCF without
compiling it or opening a world, so that a tree is checked against its scene before it runs::

    names = describe_scene("box_assembly")
    names.parts      # ('base', 'heater', 'tray', 'ring', ...): the free bodies
    names.places     # ('place_box', 'place_heater', ...): the ``place_*`` sites
    names.frames     # every named site and body (what move_to, point and gaze can aim at)
    names.cameras    # ('head_camera', 'overview', 'top')

Parsing a scene takes a millisecond or two; the result is kept per scene file (and its
modification time), so validating many trees of one scene parses it once.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass
from pathlib import Path

import mujoco

from hrc.errors import SceneError

from .catalog import check_scene_file, find_scene, shipped_scenes

#: The robot a world opens with unless told otherwise (``MujocoWorld(robot=...)``).
DEFAULT_ROBOT = "panda"


@dataclass(frozen=True)
class SceneNames:
    """The names a tree may use in a scene (the core's ``hrc.orchestrator.scene_names.SceneNames``)."""

    scene: str
    parts: tuple[str, ...]
    places: tuple[str, ...]
    frames: tuple[str, ...]
    cameras: tuple[str, ...]
    robot: str = DEFAULT_ROBOT


def describe_scene(scene: str | Path) -> SceneNames:
    """The names of a shipped scene (by name) or of an MJCF file; raises :class:`SceneError` when
    there is no such scene or its MJCF cannot be read."""
    path = find_scene(scene)
    if not path.is_file():
        raise SceneError(
            f"scene '{scene}' not found (looked for {path}); shipped scenes: {', '.join(shipped_scenes())}"
        )
    real = path.resolve()
    return _names_of(real, real.stat().st_mtime_ns)


def parts_of(spec: mujoco.MjSpec) -> list[str]:
    """A scene's parts: its named free bodies (what the robot picks and the person takes)."""
    free = mujoco.mjtJoint.mjJNT_FREE
    return [b.name for b in spec.bodies if b.name and any(j.type == free for j in b.joints)]


@functools.lru_cache(maxsize=32)
def _names_of(path: Path, mtime_ns: int) -> SceneNames:
    check_scene_file(path)
    try:
        spec = mujoco.MjSpec.from_file(str(path))
    except Exception as exc:  # MuJoCo's parser raises a bare ValueError with its own message
        raise SceneError(f"{path}: {exc}") from None
    bodies = [b for b in spec.bodies if b.name]
    parts = tuple(parts_of(spec))
    sites = [s.name for s in spec.sites if s.name]
    return SceneNames(
        scene=path.stem,
        parts=parts,
        places=tuple(s for s in sites if s.startswith("place_")),
        frames=tuple(dict.fromkeys([*sites, *(b.name for b in bodies)])),
        cameras=tuple(c.name for c in spec.cameras if c.name),
    )
