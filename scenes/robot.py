"""Robot specs: the arm joints, tool frame, gripper, home pose and limits of a robot.

A robot is an MJCF file of its own plus a spec file beside it (``scenes/robots/panda/``). Nothing
in the skills is hard-wired to one robot: they read everything they need from the spec::

    spec = load_robot_spec("panda")               # a shipped robot by name, or a path to a spec
    spec.arm_joints[0], spec.limits.velocity[0]   # ('joint1', 2.175)
    spec.mjcf_path                                # the robot's own MJCF file (pinocchio reads it)

Position limits are not in the spec: they are the joint ranges of the MJCF, read by
:func:`position_limits` from a compiled model.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import Diagnostic, Location, RobotSpecError, TreeError
from hrc.orchestrator.source import YMap, load_yaml_file

ROBOTS_DIR = Path(__file__).resolve().parent / "robots"



@dataclass(frozen=True)
class Limits:
    """Per-joint limits of the arm (rad/s, rad/s², rad/s³, Nm)."""

    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray
    torque: np.ndarray

    def scaled(self, speed: float) -> Limits:
        """Limits for a speed scale in (0, 1]: velocity x s, acceleration x s², jerk x s³.

        Scaling this way makes a trajectory exactly ``1/s`` times slower in time.
        """
        return Limits(self.velocity * speed, self.acceleration * speed**2, self.jerk * speed**3, self.torque)


@dataclass(frozen=True)
class RobotSpec:
    """What the skills know about a robot."""

    name: str
    file: Path
    mjcf_path: Path
    arm_joints: tuple[str, ...]
    arm_actuators: tuple[str, ...]
    home: np.ndarray
    limits: Limits
    tool_site: str
    approach_axis: int  # 0, 1 or 2: the tool-frame axis that points out of the gripper
    gripper_joints: tuple[str, ...]
    gripper_actuators: tuple[str, ...]
    gripper_open: float
    gripper_closed: float
    gripper_pads: tuple[str, ...]
    gripper_max_force: float

    @property
    def dof(self) -> int:
        return len(self.arm_joints)


def _err(loc: Location, message: str, hint: str | None = None) -> Diagnostic:
    return Diagnostic(loc, message, hint)


class _Reader:
    def __init__(self, doc: YMap):
        self.doc = doc
        self.problems: list[Diagnostic] = []

    def section(self, parent: YMap, key: str) -> YMap:
        value = parent.get(key)
        if not isinstance(value, YMap):
            self.problems.append(_err(parent.where(key), f"'{key}' must be a mapping"))
            empty = YMap()
            empty.loc, empty.key_locs, empty.value_locs = parent.where(key), {}, {}
            return empty
        return value

    def names(self, parent: YMap, key: str, n: int | None = None) -> tuple[str, ...]:
        value = parent.get(key)
        if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
            self.problems.append(_err(parent.where(key), f"'{key}' must be a list of names, got {value!r}"))
            return ()
        if n is not None and len(value) != n:
            self.problems.append(_err(parent.where(key), f"'{key}' must have {n} entries, got {len(value)}"))
        return tuple(value)

    def numbers(self, parent: YMap, key: str, n: int, positive: bool = True) -> np.ndarray:
        value = parent.get(key)
        ok = isinstance(value, list) and len(value) == n
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in value)
        if ok and positive:
            ok = all(v > 0 for v in value)
        if not ok:
            what = f"{n} positive numbers" if positive else f"{n} numbers"
            self.problems.append(_err(parent.where(key), f"'{key}' must be a list of {what}, got {value!r}"))
            return np.ones(n)
        return np.asarray(value, dtype=float)

    def number(self, parent: YMap, key: str) -> float:
        value = parent.get(key)
        if not isinstance(value, int | float) or isinstance(value, bool):
            self.problems.append(_err(parent.where(key), f"'{key}' must be a number, got {value!r}"))
            return 0.0
        return float(value)

    def text(self, parent: YMap, key: str) -> str:
        value = parent.get(key)
        if not isinstance(value, str) or not value:
            self.problems.append(_err(parent.where(key), f"'{key}' must be a name, got {value!r}"))
            return ""
        return value


def find_robot_spec(name_or_path: str | Path) -> Path:
    """A spec file by path, or a shipped robot by name (``panda``)."""
    path = Path(name_or_path)
    if path.suffix in (".yaml", ".yml") or path.exists():
        return path
    return ROBOTS_DIR / str(name_or_path) / f"{name_or_path}.yaml"


def load_robot_spec(name_or_path: str | Path) -> RobotSpec:
    """Read and check a robot spec; raises :class:`RobotSpecError` listing every problem."""
    path = find_robot_spec(name_or_path)
    try:
        doc = load_yaml_file(path)
    except TreeError as exc:
        raise RobotSpecError(exc.diagnostics) from None
    top = Location(str(path), 1, 1)
    if not isinstance(doc, YMap):
        raise RobotSpecError([_err(top, "a robot spec is a mapping (name, mjcf, arm, tool, gripper)")])
    r = _Reader(doc)
    arm, tool, gripper = r.section(doc, "arm"), r.section(doc, "tool"), r.section(doc, "gripper")
    joints = r.names(arm, "joints")
    n = len(joints) or 1
    limits_doc = r.section(arm, "limits")
    limits = Limits(
        r.numbers(limits_doc, "velocity", n),
        r.numbers(limits_doc, "acceleration", n),
        r.numbers(limits_doc, "jerk", n),
        r.numbers(limits_doc, "torque", n),
    )
    axis_name = tool.get("approach_axis", "z")
    if axis_name not in ("x", "y", "z"):
        r.problems.append(
            _err(tool.where("approach_axis"), f"approach_axis must be x, y or z, got {axis_name!r}")
        )
        axis_name = "z"
    mjcf = path.parent / r.text(doc, "mjcf")
    if r.text(doc, "mjcf") and not mjcf.is_file():
        r.problems.append(
            _err(doc.where("mjcf"), f"MJCF file '{doc.get('mjcf')}' not found (looked for {mjcf})")
        )
    spec = RobotSpec(
        name=r.text(doc, "name"),
        file=path,
        mjcf_path=mjcf,
        arm_joints=joints,
        arm_actuators=r.names(arm, "actuators", n),
        home=r.numbers(arm, "home", n, positive=False),
        limits=limits,
        tool_site=r.text(tool, "site"),
        approach_axis="xyz".index(axis_name),
        gripper_joints=r.names(gripper, "joints"),
        gripper_actuators=r.names(gripper, "actuators"),
        gripper_open=r.number(gripper, "open"),
        gripper_closed=r.number(gripper, "closed"),
        gripper_pads=r.names(gripper, "pads"),
        gripper_max_force=r.number(gripper, "max_force"),
    )
    if r.problems:
        raise RobotSpecError(r.problems)
    return spec


def position_limits(model: Any, spec: RobotSpec) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position limits of the arm joints, from a compiled MuJoCo model."""
    ids = [model.joint(name).id for name in spec.arm_joints]
    ranges = np.array([model.jnt_range[i] for i in ids])
    return ranges[:, 0].copy(), ranges[:, 1].copy()
