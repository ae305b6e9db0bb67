"""What the scene tests share (``test_scenes.py``, ``test_scene_parts.py``): the shipped scenes,
compiled (cached) or fresh, and what they are asked about — the parts, the robot's bodies, the
home state built from the robot's spec, the contacts, a geom's extent along a direction::

    from scene_helpers import SCENES, home_state, load

    for name in SCENES:
        d = home_state(load(name))
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from hrc.scenes.robot import load_robot_spec
from hrc.scenes.scene_names import robot_slot, scene_spec

mujoco = pytest.importorskip("mujoco")


SCENES_DIR = Path(__file__).resolve().parents[2] / "scenes"
SCENES = ["workcell_demo", "birdhouse", "lettered_blocks", "box_assembly", "coloured_balls", "jenga"]


def scene_path(name: str) -> Path:
    return SCENES_DIR / f"{name}.xml"


def robot_of(name: str):
    """The spec of the robot the scene names in its robot slot."""
    slot = robot_slot(scene_path(name))
    assert slot is not None, f"{name} has no robot slot"
    return load_robot_spec(slot[1])


_NAME_OF: dict[int, str] = {}


def compile_scene(name: str):
    """A fresh compiled scene, its robot in its robot slot."""
    m = scene_spec(scene_path(name))[0].compile()
    _NAME_OF[id(m)] = name
    return m


_MODELS: dict[str, object] = {}


def load(name: str):
    """The compiled scene (cached: MjModel is not modified by the tests)."""
    if name not in _MODELS:
        _MODELS[name] = compile_scene(name)
    return _MODELS[name]


def parts_of(m) -> list[str]:
    """The parts: bodies with a free joint, in model order."""
    return [
        m.body(m.jnt_bodyid[j]).name for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_FREE
    ]


def robot_root(m) -> int:
    """The robot's root body: the one the tool site hangs from."""
    return int(m.body_rootid[m.site_bodyid[m.site("tool").id]])


def robot_body_ids(m) -> set[int]:
    root = robot_root(m)
    return {b for b in range(m.nbody) if m.body_rootid[b] == root}


def extent(m, d, geoms: list[int], axis: np.ndarray) -> tuple[float, float]:
    """The interval the geoms cover along a world direction (from their axis-aligned boxes)."""
    lo, hi = np.inf, -np.inf
    for g in geoms:
        centre_local, half = m.geom_aabb[g][:3], m.geom_aabb[g][3:]
        rot = d.geom_xmat[g].reshape(3, 3)
        centre = float(axis @ (d.geom_xpos[g] + rot @ centre_local))
        radius = float(np.abs(axis @ rot) @ half)
        lo, hi = min(lo, centre - radius), max(hi, centre + radius)
    return lo, hi


def home_state(m):
    """Data at the robot's home pose (from its spec), holding it, the gripper open, with
    everything else at qpos0. Built by hand, not from the scene's key."""
    spec = robot_of(_NAME_OF[id(m)])
    d = mujoco.MjData(m)
    d.qpos[:] = m.qpos0
    for j, a, value in zip(spec.arm_joints, spec.arm_actuators, spec.home, strict=True):
        d.qpos[m.joint(j).qposadr[0]] = value
        d.ctrl[m.actuator(a).id] = value
    for j in spec.gripper_joints:
        d.qpos[m.joint(j).qposadr[0]] = spec.gripper_open
    for a in spec.gripper_actuators:
        d.ctrl[m.actuator(a).id] = spec.gripper_open
    for j, value in spec.rest:  # the robot's other joints (the iCub's left arm)
        d.qpos[m.joint(j).qposadr[0]] = value
        for a in range(m.nu):
            if m.actuator_trnid[a, 0] == m.joint(j).id:
                d.ctrl[a] = value
    mujoco.mj_forward(m, d)
    return d


def contacts(m, d) -> list[tuple[int, int, float]]:
    return [
        (int(d.contact[i].geom1), int(d.contact[i].geom2), float(d.contact[i].dist)) for i in range(d.ncon)
    ]
