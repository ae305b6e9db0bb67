"""Robot specs: the arm joints, tool frame, gripper, home pose and limits of a robot, read from a
spec file.

A robot is an MJCF file of its own plus a spec file beside it (``scenes/robots/panda/``). Nothing
in the skills or the motion stack is hard-wired to one robot: they read what they need from the
spec. This module reads a spec file by path; :func:`hrc.scenes.robot.load_robot_spec` finds a
shipped robot by name::

    spec = read_robot_spec(Path("scenes/robots/panda/panda.yaml"))
    spec.arm_joints[0], spec.limits.velocity[0]   # ('joint1', 2.175)
    spec.mjcf_path                                # the robot's own MJCF file (pinocchio reads it)

Position limits are not in the spec: they are the joint ranges of the MJCF, read by
:func:`position_limits` from a compiled model.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from hrc.errors import Diagnostic, Location, RobotSpecError, TreeError
from hrc.source import YMap, load_yaml_file

from .robot_build import RobotBuildError, RobotDescription, build_robot_mjcf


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
    mjcf_path: Path  # the robot's own MJCF file: written by hand, or built from its URDF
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
    urdf_path: Path | None = None  # the URDF it was built from (pinocchio reads it), if any
    rest: tuple[tuple[str, float], ...] = ()  # where its other joints rest (model.rest), e.g. a free arm

    @property
    def dof(self) -> int:
        return len(self.arm_joints)

    def identity(self) -> tuple[object, ...]:
        """A hashable value equal for equal specs (the arrays by their bytes), e.g. to share a
        planner between the worlds of one robot."""
        limits = self.limits
        arrays = (self.home, limits.velocity, limits.acceleration, limits.jerk, limits.torque)
        arm, gripper = (self.arm_joints, self.arm_actuators), (self.gripper_joints, self.gripper_actuators)
        names = (*arm, *gripper, self.gripper_pads)
        numbers = (self.approach_axis, self.gripper_open, self.gripper_closed, self.gripper_max_force)
        paths = (str(self.file), str(self.mjcf_path))
        return (self.name, self.tool_site, *paths, *names, *numbers, *(a.tobytes() for a in arrays))


class _Reader:
    """Reads the spec's values, collecting every problem at its FILE:LINE:COL."""

    def __init__(self) -> None:
        self.problems: list[Diagnostic] = []

    def problem(self, loc: Location, message: str) -> None:
        self.problems.append(Diagnostic(loc, message))

    def section(self, parent: YMap, key: str) -> YMap:
        value = parent.get(key)
        if not isinstance(value, YMap):
            self.problem(parent.where(key), f"'{key}' must be a mapping")
            return YMap.empty(parent.where(key))
        return value

    def names(self, parent: YMap, key: str, n: int | None = None) -> tuple[str, ...]:
        value = parent.get(key)
        if not isinstance(value, list) or not value or not all(isinstance(v, str) for v in value):
            self.problem(parent.where(key), f"'{key}' must be a list of names, got {value!r}")
            return ()
        if n is not None and len(value) != n:
            self.problem(parent.where(key), f"'{key}' must have {n} entries, got {len(value)}")
        return tuple(value)

    def numbers(self, parent: YMap, key: str, n: int, positive: bool = True) -> np.ndarray:
        value = parent.get(key)
        items = value if isinstance(value, list) else []
        ok = isinstance(value, list) and len(items) == n
        ok = ok and all(isinstance(v, int | float) and not isinstance(v, bool) for v in items)
        if ok and positive:
            ok = all(v > 0 for v in items)
        if not ok:
            what = f"{n} positive numbers" if positive else f"{n} numbers"
            self.problem(parent.where(key), f"'{key}' must be a list of {what}, got {value!r}")
            return np.ones(n)
        return np.asarray(value, dtype=float)

    def number(self, parent: YMap, key: str) -> float:
        value = parent.get(key)
        if not isinstance(value, int | float) or isinstance(value, bool):
            self.problem(parent.where(key), f"'{key}' must be a number, got {value!r}")
            return 0.0
        return float(value)

    def text(self, parent: YMap, key: str) -> str:
        value = parent.get(key)
        if not isinstance(value, str) or not value:
            self.problem(parent.where(key), f"'{key}' must be a name, got {value!r}")
            return ""
        return value


def read_robot_spec(path: str | Path) -> RobotSpec:
    """Read and check the robot spec file at ``path``; raises :class:`RobotSpecError` listing every
    problem, each at FILE:LINE:COL."""
    path = Path(path)
    try:
        doc = load_yaml_file(path)  # the safe, located reader every user file goes through
    except TreeError as exc:
        raise RobotSpecError(exc.diagnostics) from None
    if not isinstance(doc, YMap):
        top = Location(str(path), 1, 1)
        raise RobotSpecError([Diagnostic(top, "a robot spec is a mapping (name, mjcf, arm, tool, gripper)")])
    r = _Reader()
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
        r.problem(tool.where("approach_axis"), f"approach_axis must be x, y or z, got {axis_name!r}")
        axis_name = "z"
    name = r.text(doc, "name")
    home = r.numbers(arm, "home", n, positive=False)
    gripper_joints, gripper_open = r.names(gripper, "joints"), r.number(gripper, "open")
    rest = _rest(r, doc)
    home_of = (*zip(joints, home.tolist(), strict=False), *((j, gripper_open) for j in gripper_joints), *rest)
    mjcf, urdf = _robot_model(r, doc, path, name, home_of)
    spec = RobotSpec(
        name=name,
        file=path,
        mjcf_path=mjcf,
        arm_joints=joints,
        arm_actuators=r.names(arm, "actuators", n),
        home=home,
        limits=limits,
        tool_site=r.text(tool, "site"),
        approach_axis="xyz".index(str(axis_name)),
        gripper_joints=gripper_joints,
        gripper_actuators=r.names(gripper, "actuators"),
        gripper_open=gripper_open,
        gripper_closed=r.number(gripper, "closed"),
        gripper_pads=r.names(gripper, "pads"),
        gripper_max_force=r.number(gripper, "max_force"),
        urdf_path=urdf,
        rest=rest,
    )
    if r.problems:
        raise RobotSpecError(r.problems)
    return spec


def _rest(r: _Reader, doc: YMap) -> tuple[tuple[str, float], ...]:
    """``model.rest``: joint -> position of joints that are neither the arm's nor the gripper's."""
    model = doc.get("model")
    rest = model.get("rest", {}) if isinstance(model, YMap) else {}
    if not isinstance(rest, dict) or not all(
        isinstance(k, str) and isinstance(v, int | float) and not isinstance(v, bool) for k, v in rest.items()
    ):
        assert isinstance(model, YMap)
        r.problem(model.where("rest"), f"'rest' must map joint names to positions, got {rest!r}")
        return ()
    return tuple((k, float(v)) for k, v in rest.items())


def _robot_model(
    r: _Reader, doc: YMap, path: Path, name: str, home: tuple[tuple[str, float], ...]
) -> tuple[Path, Path | None]:
    """The robot's MJCF file (``mjcf: FILE``, written by hand) or the one built from its URDF
    (``model:``, see :mod:`hrc.skills.motion.robot_build`), and that URDF."""
    if "model" not in doc:
        mjcf = path.parent / r.text(doc, "mjcf")
        if r.text(doc, "mjcf") and not mjcf.is_file():
            r.problem(doc.where("mjcf"), f"MJCF file '{doc.get('mjcf')}' not found (looked for {mjcf})")
        return mjcf, None
    model = r.section(doc, "model")
    urdf = r.text(model, "urdf")
    additions = model.get("additions")
    if additions is not None and not isinstance(additions, str):
        r.problem(model.where("additions"), f"'additions' must be a file name, got {additions!r}")
        additions = None
    drop = model.get("drop_collisions", [])
    if not isinstance(drop, list) or not all(isinstance(v, str) for v in drop):
        r.problem(model.where("drop_collisions"), f"'drop_collisions' must be a list of links, got {drop!r}")
        drop = []
    links = model.get("drop_links", [])
    if not isinstance(links, list) or not all(isinstance(v, str) for v in links):
        r.problem(model.where("drop_links"), f"'drop_links' must be a list of links, got {links!r}")
        links = []
    armature = r.number(model, "armature") if "armature" in model else 0.1
    base = tuple(r.numbers(model, "base", 3, positive=False).tolist()) if "base" in model else (0.0, 0.0, 0.0)
    if r.problems or not urdf or not name:
        return path.parent / f"{name}.xml", None
    description = RobotDescription(
        urdf=urdf,
        additions=path.parent / additions if additions else None,
        drop_collisions=tuple(drop),
        drop_links=tuple(links),
        base=(float(base[0]), float(base[1]), float(base[2])),
        base_yaw=r.number(model, "base_yaw") if "base_yaw" in model else 0.0,
        armature=armature,
        home=home,
    )
    try:
        return build_robot_mjcf(description, name), description.urdf_path()
    except RobotBuildError as exc:
        r.problem(model.where("urdf"), str(exc))
        return path.parent / f"{name}.xml", None


def position_limits(model: mujoco.MjModel, spec: RobotSpec) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position limits of the arm joints, from a compiled MuJoCo model."""
    ids = [model.joint(name).id for name in spec.arm_joints]
    ranges = np.array([model.jnt_range[i] for i in ids])
    return ranges[:, 0].copy(), ranges[:, 1].copy()
