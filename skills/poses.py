"""Tool orientations the skills ask for: top-down grasps and pointing along a ray.

>>> R = top_down(0.0)
>>> R[:, 2].tolist()       # the approach axis points down
[0.0, 0.0, -1.0]
"""

from __future__ import annotations

import numpy as np


def top_down(yaw: float) -> np.ndarray:
    """Approach axis (tool z) down, fingers closing along the horizontal direction ``yaw``."""
    y = np.array([np.cos(yaw), np.sin(yaw), 0.0])
    z = np.array([0.0, 0.0, -1.0])
    x = np.cross(y, z)
    return np.column_stack([x, y, z])


def looking_along(direction: np.ndarray) -> np.ndarray:
    """A rotation whose approach axis (tool z) points along ``direction``."""
    z = np.asarray(direction, dtype=float)
    z = z / np.linalg.norm(z)
    helper = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


def closing_yaw(part_rot: np.ndarray, tool_rot: np.ndarray) -> float:
    """The grasp yaw across a part's y axis, of the two symmetric ones the closer to the tool's now.

    Parts are grasped across their local y axis (their narrow side, by the scenes' convention);
    the gripper is symmetric, so yaw and yaw + pi grasp alike and the wrist turns the least.
    """
    y = part_rot[:, 1]
    yaw = float(np.arctan2(y[1], y[0])) if np.hypot(y[0], y[1]) > 1e-6 else 0.0
    current = float(np.arctan2(tool_rot[1, 1], tool_rot[0, 1]))
    options = [yaw, yaw + np.pi]
    return min(options, key=lambda a: abs(np.angle(np.exp(1j * (a - current)))))


def ray_miss(origin: np.ndarray, direction: np.ndarray, target: np.ndarray) -> float:
    """Distance from ``target`` to the ray from ``origin`` along ``direction`` (m)."""
    d = np.asarray(direction, dtype=float) / np.linalg.norm(direction)
    v = np.asarray(target, dtype=float) - np.asarray(origin, dtype=float)
    t = max(0.0, float(v @ d))
    return float(np.linalg.norm(v - t * d))
