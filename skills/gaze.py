"""``gaze``: turn the pan-tilt head to look at a target."""

from __future__ import annotations

import mujoco
import numpy as np
from py_trees.common import Status

from hrc.orchestrator import Input

from .skill import Run, Skill, SkillFailed


def head_angles_towards(world, target: np.ndarray, iterations: int = 6) -> tuple[float, float]:
    """Pan and tilt that point the head's gaze axis at ``target``.

    The gaze origin is off the joint axes, so the angles are refined a few times on a scratch
    copy of the kinematics: each pass corrects pan by the horizontal and tilt by the vertical
    angle between the gaze axis and the direction to the target.
    """
    m = world.model
    scratch = world.scratch_data()
    scratch.qpos[:] = world.data.qpos
    pan_adr, tilt_adr = m.joint("head_pan").qposadr[0], m.joint("head_tilt").qposadr[0]
    site = m.site("head_gaze").id
    pan, tilt = world.head_angles()
    for _ in range(iterations):
        scratch.qpos[pan_adr], scratch.qpos[tilt_adr] = pan, tilt
        mujoco.mj_kinematics(m, scratch)
        origin, axis = scratch.site_xpos[site], scratch.site_xmat[site].reshape(3, 3)[:, 0]
        want = target - origin
        pan += np.arctan2(want[1], want[0]) - np.arctan2(axis[1], axis[0])
        tilt -= np.arctan2(want[2], np.hypot(want[0], want[1])) - np.arctan2(
            axis[2], np.hypot(axis[0], axis[1])
        )
    lo_p, hi_p = m.jnt_range[m.joint("head_pan").id]
    lo_t, hi_t = m.jnt_range[m.joint("head_tilt").id]
    return float(np.clip(np.angle(np.exp(1j * pan)), lo_p, hi_p)), float(np.clip(tilt, lo_t, hi_t))


def gaze_error_deg(world, target: np.ndarray) -> float:
    origin, axis = world.head_gaze()
    want = (target - origin) / np.linalg.norm(target - origin)
    return float(np.degrees(np.arccos(np.clip(axis @ want, -1.0, 1.0))))


class Gaze(Skill):
    """Look at a target (a site, body or part) with the pan-tilt head; succeed once the head is on it.

    Fails with ``object_missing`` (no such target, or no head in the scene), ``unreachable`` (the
    target is outside the head's range) or ``timeout`` (the head did not settle within
    ``max_time_s``). Records ``gaze_error_deg``.
    """

    type_name = "gaze"
    ports = (
        Skill.REASON,
        Input("target", str, doc="what to look at: a site, body or part name"),
        Input("tolerance_deg", float, 2.0, "how close the gaze must come (degrees)", minimum=0.1),
        Input("max_time_s", float, 3.0, "how long the head may take (s)", minimum=0.0),
    )

    def run(self) -> Run:
        world, name = self.world, self.input("target")
        if not world.has_head:
            raise SkillFailed("object_missing", "the scene has no pan-tilt head")
        try:
            target = world.grasp_point(name) if name in world.parts else world.frame(name)[0]
        except KeyError:
            raise SkillFailed("object_missing", f"nothing named '{name}' in the scene to look at") from None
        self.measurements["target"] = name
        pan, tilt = head_angles_towards(world, target)
        world.set_head(pan, tilt)
        start = self.now
        while True:
            error = gaze_error_deg(world, target)
            if error <= self.input("tolerance_deg"):
                break
            if self.now - start >= self.input("max_time_s") - 1e-9:
                self.measurements["gaze_error_deg"] = round(error, 3)
                reason = "unreachable" if self._clipped(pan, tilt) else "timeout"
                raise SkillFailed(reason, f"the head is {error:.1f} degrees off '{name}'")
            yield
        self.measurements["gaze_error_deg"] = round(error, 3)
        return Status.SUCCESS

    def _clipped(self, pan: float, tilt: float) -> bool:
        m = self.world.model
        ranges = [m.jnt_range[m.joint(j).id] for j in ("head_pan", "head_tilt")]
        return any(
            abs(a - lo) < 1e-6 or abs(a - hi) < 1e-6 for a, (lo, hi) in zip((pan, tilt), ranges, strict=True)
        )
