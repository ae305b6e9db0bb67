"""The robots shipped with the scenes, found by name: ``scenes/robots/<name>/<name>.yaml``.

A robot is an MJCF file of its own plus a spec file beside it. The spec's data types and the
reading of a spec file belong to the motion stack (:mod:`hrc.skills.motion.robot_spec`); this
module only finds a shipped robot::

    spec = load_robot_spec("panda")               # a shipped robot by name, or a path to a spec
    spec.arm_joints[0], spec.limits.velocity[0]   # ('joint1', 2.175)
"""

from __future__ import annotations

from pathlib import Path

from hrc.errors import Diagnostic, Location, RobotSpecError
from hrc.skills.motion.robot_spec import Limits, RobotSpec, position_limits, read_robot_spec

ROBOTS_DIR = Path(__file__).resolve().parent / "robots"

__all__ = [
    "ROBOTS_DIR",
    "Limits",
    "RobotSpec",
    "RobotSpecError",
    "find_robot_spec",
    "load_robot_spec",
    "position_limits",
    "shipped_robots",
]


def find_robot_spec(name_or_path: str | Path) -> Path:
    """A spec file by path, or a shipped robot by name (``panda``)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    return ROBOTS_DIR / str(name_or_path) / f"{name_or_path}.yaml"


def shipped_robots() -> list[str]:
    """Names of the robots shipped in ``scenes/robots/``."""
    return sorted(p.parent.name for p in ROBOTS_DIR.glob("*/*.yaml") if p.stem == p.parent.name)


def load_robot_spec(name_or_path: str | Path) -> RobotSpec:
    """Read and check a robot spec (a shipped robot by name, or a spec file); raises
    :class:`RobotSpecError` listing every problem."""
    path = find_robot_spec(name_or_path)
    if not path.exists() and path.parent.parent == ROBOTS_DIR:
        where = Location(str(name_or_path), 1, 1)
        shipped = ", ".join(shipped_robots())
        raise RobotSpecError([Diagnostic(where, f"no robot '{name_or_path}'; shipped robots: {shipped}")])
    return read_robot_spec(path)
