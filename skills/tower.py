"""The Jenga tower: where its n-th block goes, and which blocks stand on it now (read from the scene).

A standard Jenga layout: three blocks per layer side by side, each layer turned 90° from the one
below. Slot ``n`` is block ``n % 3`` of layer ``n // 3``, the middle block of a layer first, then
the two beside it (a single block on a layer rests on all three below). Layer 0 lies like the
blocks of the pile (their grasp axis along ``base_yaw``)::

    layout = TowerLayout(world.site_pos("place_tower"))
    pos, yaw = layout.slot(4)                 # layer 1, the block on the -side of its middle one
    on_tower = tower_blocks(world, layout)    # {slot: block} of the blocks resting on it now
    next_free_slot(on_tower)                  # the lowest free slot

``yaw`` is the direction of the block's y axis, the axis a part is grasped across (for the Jenga
blocks of ``scenes/jenga.xml``, their length).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hrc.orchestrator import Input, Output

from .world import RobotWorld

#: The order of a layer's three blocks: the middle one, then either side of it.
LAYER_ORDER = (0, -1, 1)
PER_LAYER = len(LAYER_ORDER)


@dataclass(frozen=True)
class TowerLayout:
    """The tower above ``base`` (its footprint centre on the table, m)."""

    base: np.ndarray
    #: Height of a layer, m (the block's thickness).
    layer_height: float = 0.015
    #: Centre-to-centre distance of two blocks side by side in a layer, m (2.5 cm blocks, 1 mm apart).
    pitch: float = 0.026
    #: Direction of layer 0's blocks' y axes (their length, for the Jenga blocks), rad.
    base_yaw: float = 0.0

    def slot(self, n: int) -> tuple[np.ndarray, float]:
        """The centre of the block in slot ``n`` (m) and the direction of its y axis (rad)."""
        if n < 0:
            raise ValueError(f"a tower slot is 0 or more, got {n}")
        layer, k = divmod(n, PER_LAYER)
        yaw = self.base_yaw + (math.pi / 2 if layer % 2 else 0.0)
        # blocks of a layer lie side by side across their length
        across = np.array([-math.sin(yaw), math.cos(yaw), 0.0])
        centre = np.asarray(self.base, dtype=float) + LAYER_ORDER[k] * self.pitch * across
        centre[2] += (layer + 0.5) * self.layer_height
        return centre, yaw


#: How far a block in a slot may tilt from lying flat (rad).
FLAT_TOLERANCE = math.radians(10.0)


def part_yaw(world: RobotWorld, part: str) -> float:
    """Direction of a part's y axis projected on the table (rad)."""
    y = world.body_pose(part)[1][:, 1]
    return math.atan2(y[1], y[0])


def yaw_error(a: float, b: float) -> float:
    """How far apart two axis directions are (rad, in [0, pi/2]: an axis has no sign)."""
    return abs(float(np.angle(np.exp(2j * (a - b))))) / 2


def in_slot(
    world: RobotWorld,
    layout: TowerLayout,
    part: str,
    n: int,
    tolerance: float = 0.01,
    yaw_tolerance: float = math.radians(15.0),
) -> bool:
    """The part rests in slot ``n``: its centre within ``tolerance`` horizontally and 5 mm in
    height of the slot's, its axis within ``yaw_tolerance``, lying flat (its z axis within
    :data:`FLAT_TOLERANCE` of the vertical, up or down: a block on its edge is 5 mm higher, and
    the next layer would not rest on it), and nobody holds it."""
    if world.in_gripper(part) or world.in_person_hand(part):
        return False
    centre, yaw = layout.slot(n)
    pos, rot = world.body_pose(part)
    return (
        float(np.linalg.norm(pos[:2] - centre[:2])) <= tolerance
        and abs(float(pos[2] - centre[2])) <= 0.005
        and abs(float(rot[2, 2])) >= math.cos(FLAT_TOLERANCE)
        and yaw_error(part_yaw(world, part), yaw) <= yaw_tolerance
    )


def tower_blocks(world: RobotWorld, layout: TowerLayout, blocks: list[str] | None = None) -> dict[int, str]:
    """{slot: block} of the blocks resting in a slot of the tower now (``blocks``: the parts to
    look at, all by default). A block that fell off or lies askew is in no slot."""
    found: dict[int, str] = {}
    candidates = list(world.parts if blocks is None else blocks)
    top = len(candidates)  # no more slots than blocks
    for part in candidates:
        pos = world.part_pos(part)
        layer = round(float(pos[2] - layout.base[2]) / layout.layer_height - 0.5)
        if not 0 <= layer <= top // PER_LAYER + 1:
            continue
        for k in range(PER_LAYER):
            n = layer * PER_LAYER + k
            if n not in found and in_slot(world, layout, part, n):
                found[n] = part
                break
    return dict(sorted(found.items()))


def next_free_slot(on_tower: dict[int, str]) -> int:
    """The lowest slot with no block in it."""
    n = 0
    while n in on_tower:
        n += 1
    return n


#: The ports every node that reads or builds the tower has (``stack``, ``tower_state``, ``person_stack``).
TOWER_PORTS = (
    Input(
        "tower",
        str,
        "place_tower",
        "the place the tower stands on (its footprint centre)",
        names="place",
    ),
    Input("layer_height", float, 0.015, "height of a layer, the blocks' thickness (m)", minimum=0.001),
    Input(
        "pitch",
        float,
        0.026,
        "centre-to-centre distance of two blocks side by side in a layer (m)",
        minimum=0.001,
    ),
)

#: The ``slot`` that means the next free one.
NEXT = -1

#: How a block is put on the tower and judged there (``stack`` and ``person_stack``).
PLACEMENT_PORTS = (
    Input("slot", int, NEXT, "the slot (0: layer 0's middle block); -1: the next free one", minimum=-1),
    Input("tolerance", float, 0.005, "how far from its slot the block may come to rest (m)", minimum=0.0),
    Input(
        "knock_tolerance",
        float,
        0.005,
        "how far a block already on the tower may move before the tower counts as knocked (m)",
        minimum=0.0,
    ),
    Output("placed_slot", "the key that receives the slot the block went to"),
)


def layout_of(world: RobotWorld, tower: str, layer_height: float, pitch: float, who: str) -> TowerLayout:
    """The layout a node's ports describe; raises ``LookupError`` with a sentence naming ``who``
    and the place when the scene has no place ``tower``."""
    if not world.has_site(tower):
        raise LookupError(f"{who}: no place '{tower}' in the scene (places: {', '.join(world.places)})")
    return TowerLayout(world.site_pos(tower), layer_height=float(layer_height), pitch=float(pitch))
