"""The pan-tilt head: its command, its angles, where it looks, and the angles that look at a point.

A head may have eyes that tilt too (joint and actuator ``eyes_tilt``, the iCub's): the head's tilt
is then the neck's and the eyes' together, the neck taking what its range allows and the eyes the
rest, as a person looks down with the head first and the eyes after."""

from __future__ import annotations

import mujoco
import numpy as np

from .lookups import Lookups


class Head:
    """The scene's pan-tilt head (actuators ``head_pan``, ``head_tilt``, the site ``head_gaze``)::

    if head.present:
        pan, tilt, clipped = head.aim(target)
        head.command(pan, tilt)
    """

    def __init__(self, lookups: Lookups):
        self.lookups = lookups
        self.model, self.data = lookups.model, lookups.data
        m = self.model
        self.present = (
            lookups.has_site("head_gaze")
            and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "head_pan") >= 0
        )
        self._scratch: mujoco.MjData | None = None
        self.eyes = self.present and mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_ACTUATOR, "eyes_tilt") >= 0
        self.neck_range, self.eyes_range = (0.0, 0.0), (0.0, 0.0)
        if self.present:
            neck = m.jnt_range[m.joint("head_tilt").id]
            self.neck_range = (float(neck[0]), float(neck[1]))
            eyes = m.jnt_range[m.joint("eyes_tilt").id] if self.eyes else (0.0, 0.0)
            self.eyes_range = (float(eyes[0]), float(eyes[1]))

    def split(self, tilt: float) -> tuple[float, float]:
        """The neck's and the eyes' share of a tilt: the neck as far as its range goes, the eyes
        the rest (0 without eyes)."""
        neck = min(max(tilt, self.neck_range[0]), self.neck_range[1])
        eyes = min(max(tilt - neck, self.eyes_range[0]), self.eyes_range[1]) if self.eyes else 0.0
        return neck, eyes

    def command(self, pan: float, tilt: float) -> None:
        """Command the head's pan and tilt (rad)."""
        m, d = self.model, self.data
        neck, eyes = self.split(tilt)
        d.ctrl[m.actuator("head_pan").id] = pan
        d.ctrl[m.actuator("head_tilt").id] = neck
        if self.eyes:
            d.ctrl[m.actuator("eyes_tilt").id] = eyes

    def _set(self, d: mujoco.MjData, pan: float, tilt: float) -> None:
        m = self.model
        neck, eyes = self.split(tilt)
        d.qpos[m.joint("head_pan").qposadr[0]] = pan
        d.qpos[m.joint("head_tilt").qposadr[0]] = neck
        if self.eyes:
            d.qpos[m.joint("eyes_tilt").qposadr[0]] = eyes

    def place(self, pan: float, tilt: float) -> None:
        """Put the head at pan and tilt at once (no dynamics)."""
        self._set(self.data, pan, tilt)
        mujoco.mj_kinematics(self.model, self.data)

    def angles(self) -> tuple[float, float]:
        """Pan and tilt (the neck's and the eyes' together), rad."""
        d = self.data
        eyes = float(d.joint("eyes_tilt").qpos[0]) if self.eyes else 0.0
        return float(d.joint("head_pan").qpos[0]), float(d.joint("head_tilt").qpos[0]) + eyes

    def gaze(self) -> tuple[np.ndarray, np.ndarray]:
        """Origin and unit axis (the site's x axis) of the head's gaze."""
        pos, rot = self.lookups.site_pose("head_gaze")
        return pos, rot[:, 0]

    def scratch_data(self) -> mujoco.MjData:
        """A second MjData of this model, for what-if kinematics that must not touch the simulation."""
        if self._scratch is None:
            self._scratch = mujoco.MjData(self.model)
        return self._scratch

    def _aim_error(self, scratch: mujoco.MjData, target: np.ndarray, pan: float, tilt: float) -> np.ndarray:
        """How far the gaze axis at (pan, tilt) is off the target: its azimuth and elevation short
        of the target's (rad)."""
        self._set(scratch, pan, tilt)
        mujoco.mj_kinematics(self.model, scratch)
        site = self.model.site("head_gaze").id
        origin, axis = scratch.site_xpos[site], scratch.site_xmat[site].reshape(3, 3)[:, 0]
        want = target - origin
        azimuth = np.arctan2(want[1], want[0]) - np.arctan2(axis[1], axis[0])
        elevation = np.arctan2(want[2], np.hypot(want[0], want[1])) - np.arctan2(
            axis[2], np.hypot(axis[0], axis[1])
        )
        return np.array([np.angle(np.exp(1j * azimuth)), elevation])

    def aim(self, target: np.ndarray, iterations: int = 8) -> tuple[float, float, bool]:
        """Pan and tilt that point the gaze axis at ``target``, and whether the joint ranges cut
        them short.

        The gaze origin is off the joint axes, and a neck may pitch before it yaws (the iCub's), so
        the angles are found by a few Gauss-Newton steps on a scratch copy of the kinematics: the
        gaze axis's azimuth and elevation errors, their derivatives by finite differences, each step
        kept within the joint ranges.
        """
        m = self.model
        scratch = self.scratch_data()
        scratch.qpos[:] = self.data.qpos
        lo_p, hi_p = (float(v) for v in m.jnt_range[m.joint("head_pan").id])
        lo_t, hi_t = self.neck_range[0] + self.eyes_range[0], self.neck_range[1] + self.eyes_range[1]
        pan, tilt = self.angles()
        h = 1e-5
        for _ in range(iterations):
            error = self._aim_error(scratch, target, pan, tilt)
            if np.abs(error).max() < 1e-6:
                break
            hp = -h if pan + h > hi_p else h  # at a limit, the difference is taken inside the range
            ht = -h if tilt + h > hi_t else h
            jac = np.column_stack(
                [
                    (self._aim_error(scratch, target, pan + hp, tilt) - error) / hp,
                    (self._aim_error(scratch, target, pan, tilt + ht) - error) / ht,
                ]
            )
            step = np.linalg.solve(jac.T @ jac + 1e-6 * np.eye(2), -jac.T @ error)
            pan = float(np.clip(np.angle(np.exp(1j * (pan + step[0]))), lo_p, hi_p))
            tilt = float(np.clip(tilt + step[1], lo_t, hi_t))
        clipped = any(
            abs(a - lo) < 1e-6 or abs(a - hi) < 1e-6 for a, lo, hi in ((pan, lo_p, hi_p), (tilt, lo_t, hi_t))
        )
        return pan, tilt, clipped
