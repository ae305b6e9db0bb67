"""Reachability: whether the arm could bring its tool to some poses from where it is, by IK alone
(no trajectory, no torque check) — a quick question to rule options out before planning::

    can_reach(planner, [(above, down), (grasp, down)], q0=world.robot_q())
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np
import numpy.typing as npt

from .exceptions import MotionError
from .planner import MotionPlanner


def can_reach(
    planner: MotionPlanner, poses: Iterable[tuple[npt.ArrayLike, npt.ArrayLike]], q0: npt.ArrayLike
) -> bool:
    """True if IK reaches every tool pose (position in m, rotation matrix) in ``poses``, each
    solved from the joint positions ``q0``."""
    start = np.asarray(q0, dtype=float)
    try:
        for pos, rot in poses:
            planner.ik.solve(pos, rot, start)
    except MotionError:
        return False
    return True
