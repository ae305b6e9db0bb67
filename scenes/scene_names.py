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
import re
from dataclasses import dataclass
from pathlib import Path

import mujoco

from hrc.errors import SceneError
from hrc.files import read_bytes
from hrc.skills.motion.robot_spec import RobotSpec

from .catalog import MAX_SCENE_BYTES, check_scene_file, find_scene, shipped_scenes
from .person_model import PERSON_X_NUMERIC, add_person, stand_person
from .robot import ROBOTS_DIR, load_robot_spec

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


#: A scene's robot slot: ``<include file="robots/NAME.xml"/>`` (or ``robots/NAME/NAME.xml``).
_ROBOT_SLOT = re.compile(r"""<include\s+file\s*=\s*["'](robots/([A-Za-z0-9_.-]+?)(?:/\2)?\.xml)["']\s*/>""")


def robot_slot(path: Path) -> tuple[str, str] | None:
    """The scene's robot include and the robot it names (``("robots/panda.xml", "panda")``), or
    None for a scene that includes no shipped robot (it then brings its robot's file itself)."""
    text = read_bytes(path, MAX_SCENE_BYTES, "scene").decode("utf-8", errors="replace")
    found = _ROBOT_SLOT.search(text)
    if found is None or not (ROBOTS_DIR / found.group(2) / f"{found.group(2)}.yaml").is_file():
        return None
    return found.group(1), found.group(2)


def scene_spec(path: Path, robot: RobotSpec | None = None) -> tuple[mujoco.MjSpec, str]:
    """The scene's MjSpec with a robot in its robot slot, and that robot's name.

    The slot's include is given the robot's MJCF (built from its URDF, in the cache); ``robot``
    replaces the robot the scene names. Raises :class:`SceneError` if MuJoCo cannot read it::

        spec, robot = scene_spec(find_scene("jenga"))    # (MjSpec, "xarm7")
        model = spec.compile()
    """
    check_scene_file(path)
    slot = robot_slot(path)
    include: dict[str, bytes] = {}
    name = robot.name if robot is not None else DEFAULT_ROBOT
    if slot is not None:
        spec = robot if robot is not None else load_robot_spec(slot[1])
        include[slot[0]] = spec.mjcf_path.read_bytes()
        name = spec.name
    try:
        scene = mujoco.MjSpec.from_file(str(path), include=include or None)
    except Exception as exc:  # MuJoCo's parser raises a bare ValueError with its own message
        message = str(exc).split("\n")[0].removeprefix("XML Error: ").removeprefix("Error: ")
        if robot is not None and slot is not None and "repeated name" in message:
            raise SceneError(
                f"{path}: robot '{name}' does not fit this scene: {message} (a robot with a head of "
                "its own, the iCub, goes in a scene without common/head.xml; the scene's robot is "
                f"'{slot[1]}')"
            ) from None
        raise SceneError(f"{path}: {exc}") from None
    if any(b.name == "person_hand" for b in scene.bodies):
        try:
            stand_person(scene)  # where the scene stands them (hrc_person_x): the hand, table edge move
            add_person(scene)  # the person's body, whose hand the mocap body person_hand leads
        except SceneError as exc:  # at the numeric's line, when the scene file itself sets it
            lines = path.read_text(encoding="utf-8").splitlines()
            at = next((f":{i}" for i, line in enumerate(lines, 1) if f'"{PERSON_X_NUMERIC}"' in line), "")
            raise SceneError(f"{path}{at}: {exc}") from None
    return scene, name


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
    spec, robot = scene_spec(path)
    bodies = [b for b in spec.bodies if b.name]
    parts = tuple(parts_of(spec))
    sites = [s.name for s in spec.sites if s.name]
    return SceneNames(
        scene=path.stem,
        parts=parts,
        places=tuple(s for s in sites if s.startswith("place_")),
        frames=tuple(dict.fromkeys([*sites, *(b.name for b in bodies)])),
        cameras=tuple(c.name for c in spec.cameras if c.name),
        robot=robot,
    )
