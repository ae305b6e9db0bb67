"""Tool orientations the skills ask for: top-down grasps and pointing along a ray.

>>> R = top_down(0.0)
>>> R[:, 2].tolist()       # the approach axis points down
[0.0, 0.0, -1.0]
"""

from __future__ import annotations

import numpy as np


def with_approach_axis(rot: np.ndarray, axis: int) -> np.ndarray:
    """Re-label a rotation built with the approach along its z column for a tool whose approach
    axis is ``axis`` (0, 1, 2 for x, y, z; the robot spec's ``approach_axis``).

    The columns are permuted cyclically, so the result is still a rotation: the approach goes to
    column ``axis``, the old x to the next column and the old y (the closing direction) to the one after.
    """
    out = np.empty((3, 3))
    out[:, axis] = rot[:, 2]
    out[:, (axis + 1) % 3] = rot[:, 0]
    out[:, (axis + 2) % 3] = rot[:, 1]
    return out


def top_down(yaw: float, axis: int = 2) -> np.ndarray:
    """Approach axis down, fingers closing along the horizontal direction ``yaw``."""
    y = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    z = np.array([0.0, 0.0, -1.0])
    x = np.cross(y, z)
    return with_approach_axis(np.column_stack([x, y, z]), axis)


def looking_along(direction: np.ndarray, axis: int = 2, roll: float = 0.0) -> np.ndarray:
    """A rotation whose approach axis points along ``direction``, turned by ``roll`` (rad) about it."""
    z = np.asarray(direction, dtype=float)
    z = z / np.linalg.norm(z)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c, s = np.cos(roll), np.sin(roll)
    x, y = c * x + s * y, c * y - s * x
    return with_approach_axis(np.column_stack([x, y, z]), axis)


def closing_yaw(part_rot: np.ndarray, tool_rot: np.ndarray, axis: int = 2) -> float:
    """The grasp yaw across a part's y axis, of the two symmetric ones the closer to the tool's now.

    Parts are grasped across their local y axis (their narrow side, by the scenes' convention);
    the gripper is symmetric, so yaw and yaw + pi grasp alike and the wrist turns the least.
    """
    y = part_rot[:, 1]
    yaw = float(np.arctan2(y[1], y[0])) if np.hypot(y[0], y[1]) > 1e-6 else 0.0
    closing = tool_rot[:, (axis + 2) % 3]
    current = float(np.arctan2(closing[1], closing[0]))
    options = [yaw, yaw + np.pi]
    return min(options, key=lambda a: abs(np.angle(np.exp(1j * (a - current)))))


def rotation_about(axis: np.ndarray, angle: float) -> np.ndarray:
    """The rotation by ``angle`` about the unit vector ``axis`` (Rodrigues' formula)."""
    k = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    K = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + np.sin(angle) * K + (1.0 - np.cos(angle)) * (K @ K)


def ray_miss(origin: np.ndarray, direction: np.ndarray, target: np.ndarray) -> float:
    """Distance from ``target`` to the ray from ``origin`` along ``direction`` (m)."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    v = np.asarray(target, dtype=float) - np.asarray(origin, dtype=float)
    t = max(0.0, float(v @ d))
    return float(np.linalg.norm(v - t * d))
