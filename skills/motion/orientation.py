"""Orientations: a target given as a rotation matrix or a wxyz quaternion, its distance to another,
and the geodesic between two (for a tool that turns while it moves along a line)."""

from __future__ import annotations

import mujoco
import numpy as np
import numpy.typing as npt


def as_rotation_matrix(rot: npt.ArrayLike) -> np.ndarray:
    """A (3, 3) rotation matrix from a rotation matrix or a unit quaternion ``(w, x, y, z)``.

    Raises:
        ValueError: ``rot`` has another shape, is not finite, is not a proper rotation, or is a
            quaternion of zero length.
    """
    r = np.asarray(rot, dtype=float)
    if not np.all(np.isfinite(r)):
        raise ValueError(f"orientation must be finite, got {r.tolist()}")
    if r.shape == (4,):
        norm = float(np.linalg.norm(r))
        if norm < 1e-9:
            raise ValueError(f"a quaternion (w, x, y, z) must have unit length, got {r.tolist()}")
        out = np.empty(9)
        mujoco.mju_quat2Mat(out, r / norm)
        return out.reshape(3, 3)
    if r.shape != (3, 3):
        raise ValueError(
            f"orientation must be a (3, 3) rotation matrix or a wxyz quaternion (4,), got shape {r.shape}"
        )
    if np.abs(r.T @ r - np.eye(3)).max() > 1e-6 or np.linalg.det(r) < 0:
        raise ValueError(f"orientation is not a rotation matrix (orthonormal, det +1): {r.tolist()}")
    return r.copy()


def rotation_angle(r_a: np.ndarray, r_b: np.ndarray) -> float:
    """Angle in rad of the rotation that takes ``r_a`` to ``r_b``."""
    cos = 0.5 * (float(np.einsum("ij,ij->", r_a, r_b)) - 1.0)  # (trace(r_a^T r_b) - 1) / 2
    return float(np.arccos(min(1.0, max(-1.0, cos))))


def rotation_vector(r: np.ndarray) -> np.ndarray:
    """Axis times angle of a rotation matrix (the SO(3) logarithm)."""
    quat = np.empty(4)
    mujoco.mju_mat2Quat(quat, r.reshape(9))
    vel = np.empty(3)
    mujoco.mju_quat2Vel(vel, quat, 1.0)
    return vel


def rotation_from_vector(w: np.ndarray) -> np.ndarray:
    """Rotation matrix of axis times angle ``w`` (the SO(3) exponential)."""
    angle = float(np.linalg.norm(w))
    quat = np.array([1.0, 0.0, 0.0, 0.0])
    if angle > 1e-12:
        mujoco.mju_axisAngle2Quat(quat, w / angle, angle)
    out = np.empty(9)
    mujoco.mju_quat2Mat(out, quat)
    return out.reshape(3, 3)


def slerp(r_a: np.ndarray, r_b: np.ndarray, s: float) -> np.ndarray:
    """The rotation a fraction ``s`` in [0, 1] of the way from ``r_a`` to ``r_b`` (geodesic)."""
    return r_a @ rotation_from_vector(s * rotation_vector(r_a.T @ r_b))
