"""The separation between the robot and the person: which geoms count, and their distance.

The robot is the geoms of its moving bodies (:attr:`RobotIndex.arm_bodies`: the links, the
hand, the fingers), its collision geoms where it has any — the shapes its contacts are computed
with, which enclose its visual meshes' detail — else all of them. The person is every geom whose
name, or the name of whose body or an ancestor body, starts with ``person_`` (the scenes' naming
of the person's body, arms and hands), colliding or not; where some of them are drawn (MuJoCo's
visible groups 0-2), only those: a hidden helper such as the hand target's palm box
(``person_palm``, group 4) marks where the hand should be, it is not the person. The tool is the
robot's geoms below its last arm joint's body: what is mounted on the flange (the hand, the
fingers); the last link's own where nothing is.

A distance is MuJoCo's signed distance of two geoms (``mj_geomDistance``: negative when they
overlap, meshes as their convex hulls). Exact distances are costly (a call each), so the geoms'
bounding spheres give a lower bound of every pair first, and only pairs whose bound is below
what the caller needs are measured, nearest bound first::

    separation = Separation(model, index)
    separation.distance(data, below=0.5)        # (metres, robot geom, person geom): exact if < 0.5
    bounds = separation.bounds(data.geom_xpos)  # (robot geoms, person geoms) lower bounds
"""

from __future__ import annotations

import mujoco
import numpy as np

from .robot_index import RobotIndex

#: The prefix of every name of the person's geoms and bodies (scenes/SCENES.md).
PERSON_PREFIX = "person_"
#: MuJoCo's geom groups drawn by default; a person's geom in another group is a helper.
DRAWN_GROUPS = (0, 1, 2)
#: Taken off every bound (m), for the rounding of the product form of :meth:`Separation.bounds_many`.
ROUNDING_M = 1e-9


def person_geoms(m: mujoco.MjModel, exclude: np.ndarray) -> np.ndarray:
    """Ids of the geoms of the person: named ``person_*`` or on a body of that name (or below
    one), the drawn ones where there are any (see the module docstring)."""
    person_body = np.zeros(m.nbody, dtype=bool)
    for b in range(1, m.nbody):  # parents come before children in MuJoCo's body order
        name = m.body(b).name
        person_body[b] = name.startswith(PERSON_PREFIX) or name == "person" or person_body[m.body_parentid[b]]
    named = np.array([m.geom(g).name.startswith(PERSON_PREFIX) for g in range(m.ngeom)], dtype=bool)
    person = (named | person_body[m.geom_bodyid]) & ~exclude
    drawn = person & np.isin(m.geom_group, DRAWN_GROUPS)
    return np.flatnonzero(drawn if drawn.any() else person)


class Separation:
    """The robot's and the person's geoms of a model, and the distances between them (see the
    module docstring). ``robot`` lists the non-tool geoms first, then ``tool_from`` onwards the
    tool's; ``present`` is False when the scene has no person (or the robot no geoms)."""

    def __init__(self, m: mujoco.MjModel, index: RobotIndex):
        self.model = m
        arm = index.arm_geom_mask
        colliding = arm & ((m.geom_contype != 0) | (m.geom_conaffinity != 0))
        robot = np.flatnonzero(colliding if colliding.any() else arm)
        flange = int(m.jnt_bodyid[m.joint(index.spec.arm_joints[-1]).id])
        below = np.zeros(m.nbody, dtype=bool)
        for b in range(flange + 1, m.nbody):  # parents come before children in MuJoCo's body order
            below[b] = m.body_parentid[b] == flange or below[m.body_parentid[b]]
        on_tool = below[m.geom_bodyid[robot]]
        if not on_tool.any():
            on_tool = m.geom_bodyid[robot] == flange
        self.robot = np.concatenate([robot[~on_tool], robot[on_tool]])
        self.tool_from = int((~on_tool).sum())
        self.person = person_geoms(m, arm)
        self.present = len(self.robot) > 0 and len(self.person) > 0
        #: Every geom whose pose the distances need: the robot's, then the person's.
        self.geoms = np.concatenate([self.robot, self.person])
        self.n_robot = len(self.robot)
        self.radii = m.geom_rbound[self.robot][:, None] + m.geom_rbound[self.person][None, :]
        #: Each pair (robot geom, person geom) in the row-major order of :meth:`bounds`.
        self.pairs = [(int(r), int(p)) for r in self.robot for p in self.person]
        self.person_colliding = bool(
            (
                (m.geom_contype[self.robot][:, None] & m.geom_conaffinity[self.person][None, :])
                | (m.geom_conaffinity[self.robot][:, None] & m.geom_contype[self.person][None, :])
            ).any()
        )

    def bounds(self, xpos: np.ndarray) -> np.ndarray:
        """Lower bounds (m) of every pair's distance, (robot geoms, person geoms), from the
        geoms' positions ``xpos`` (rows of :attr:`geoms`, or the model's whole ``geom_xpos``)."""
        if len(xpos) != len(self.geoms):
            xpos = xpos[self.geoms]
        diff = xpos[: self.n_robot, None, :] - xpos[None, self.n_robot :, :]
        return np.sqrt(np.einsum("ijk,ijk->ij", diff, diff)) - self.radii

    def bounds_many(self, xpos: np.ndarray) -> np.ndarray:
        """:meth:`bounds` of many poses at once: ``xpos`` (n, geoms, 3) gives (n, robot, person)."""
        r, p = xpos[:, : self.n_robot], xpos[:, self.n_robot :]
        # |r - p|² = |r|² + |p|² - 2 r·p: one batched matrix product instead of an (n, r, p, 3)
        # difference, worked in place
        out = np.matmul(r, p.transpose(0, 2, 1))
        out *= -2.0
        out += np.einsum("kix,kix->ki", r, r)[:, :, None]
        out += np.einsum("kjx,kjx->kj", p, p)[:, None, :]
        np.maximum(out, 0.0, out=out)
        np.sqrt(out, out=out)
        out -= self.radii + ROUNDING_M
        return out

    def exact(
        self, data: mujoco.MjData, bounds: np.ndarray, below: float, tool_only: bool = False
    ) -> tuple[float, int]:
        """The smallest exact distance of the pairs (``bounds`` from :meth:`bounds`, of the same
        poses as ``data``), and the index of its pair in :attr:`pairs`; ``below`` and -1 when none
        is nearer than ``below``. ``tool_only``: the tool's geoms only."""
        flat = bounds[self.tool_from :].ravel() if tool_only else bounds.ravel()
        offset = self.tool_from * len(self.person) if tool_only else 0
        candidates = np.flatnonzero(flat < below)
        if len(candidates) > 1:
            candidates = candidates[np.argsort(flat[candidates], kind="stable")]
        best, which = below, -1
        m, distance, pairs = self.model, mujoco.mj_geomDistance, self.pairs
        for k in candidates.tolist():
            if flat[k] >= best:
                break  # every later pair's bound is farther than the nearest found
            robot, person = pairs[offset + k]
            found = distance(m, data, robot, person, best, None)
            if found < best:
                best, which = found, offset + k
        return float(best), which

    def distance(self, data: mujoco.MjData, below: float = np.inf) -> tuple[float, int]:
        """The separation now (m) and its pair's index, exact when nearer than ``below`` (else
        ``below``, -1): the smallest signed distance between any robot geom and any person geom."""
        if not self.present:
            return float("inf"), -1
        return self.exact(data, self.bounds(data.geom_xpos), below)

    def names(self, pair: int) -> tuple[str, str]:
        """The robot body and the person geom (or its body) of a pair, for a report."""
        m = self.model
        robot, person = self.pairs[pair]
        person_name = m.geom(person).name or m.body(m.geom_bodyid[person]).name
        return m.body(m.geom_bodyid[robot]).name, person_name
