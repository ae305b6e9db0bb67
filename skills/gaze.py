"""``gaze``: turn the pan-tilt head to look at a target."""

from __future__ import annotations

import numpy as np
from py_trees.common import Status

from hrc.errors import FailureReason
from hrc.orchestrator import Input

from .skill import Run, Skill, SkillFailed
from .world import RobotWorld


def gaze_error_deg(world: RobotWorld, target: np.ndarray) -> float:
    """The angle between the head's gaze axis and the direction to ``target``, in degrees."""
    origin, axis = world.head_gaze()
    want = (target - origin) / np.linalg.norm(target - origin)
    return float(np.degrees(np.arccos(np.clip(axis @ want, -1.0, 1.0))))


class Gaze(Skill):
    """Look at a target (a site, body or part) with the pan-tilt head; succeed once the head is on it.

    Fails with ``object_missing`` (no such target, or no head in the scene), ``unreachable`` (the
    target is outside the head's range) or ``timeout`` (the head did not settle within
    ``max_time_s``). Once on it, it keeps looking for ``hold_s`` (an anticipatory gaze before the
    arm moves). Records ``gaze_error_deg``.
    """

    type_name = "gaze"
    ports = (
        Skill.REASON,
        Input("target", str, doc="what to look at: a site, body or part name", names="frame"),
        Input("tolerance_deg", float, 2.0, "how close the gaze must come (degrees)", minimum=0.1),
        Input("max_time_s", float, 3.0, "how long the head may take (s)", minimum=0.0),
        Input("hold_s", float, 0.0, "how long to keep looking once on the target (s)", minimum=0.0),
    )

    def run(self) -> Run:
        world, name = self.world, self.input("target")
        if not world.has_head:
            raise SkillFailed(FailureReason.OBJECT_MISSING, "the scene has no pan-tilt head")
        target = self.target_point(name, "to look at")
        self.measurements["target"] = name
        start = self.now
        while True:
            # aimed again every tick: the head moves with the torso of a robot that has one (the iCub)
            pan, tilt, clipped = world.head_aim(target)
            world.set_head(pan, tilt)
            error = gaze_error_deg(world, target)
            if error <= self.input("tolerance_deg"):
                break
            if self.now - start >= self.input("max_time_s") - 1e-9:
                self.measurements["gaze_error_deg"] = round(error, 3)
                reason = FailureReason.UNREACHABLE if clipped else FailureReason.TIMEOUT
                raise SkillFailed(reason, f"the head is {error:.1f} degrees off '{name}'")
            yield
        self.measurements["gaze_error_deg"] = round(error, 3)
        yield from self.wait(self.input("hold_s"))
        return Status.SUCCESS
