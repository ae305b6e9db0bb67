"""Meshes MuJoCo cannot read, converted once into ones it can.

MuJoCo reads STL, OBJ and MSH; the robot descriptions of ``example-robot-data`` ship many of their
meshes as COLLADA (``.dae``), with a colour per material. :func:`convert_collada` reads such a file
with trimesh (and pycollada), applies its scene graph's transforms, and writes one binary STL per
colour, so that a robot keeps its look (the Panda's white links and black joints)::

    parts = convert_collada(Path(".../panda_description/meshes/visual/link0.dae"), out_dir, "link0")
    parts[0].file, parts[0].rgba       # Path('.../link0_0.stl'), (0.90, 0.92, 0.93, 1.0)

The robot builder (:mod:`hrc.skills.motion.robot_build`) calls it only when its cache misses;
trimesh is imported then, not before.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: Colour of a mesh whose file names none (light grey).
DEFAULT_RGBA = (0.75, 0.75, 0.75, 1.0)
#: Edge of the grid a visual mesh's vertices are merged on (m): detail finer than 5 mm does not
#: show in a 640x480 frame of the workcell, and drawing it cost a video frame twice the time.
VISUAL_CELL_M = 0.005


@dataclass(frozen=True)
class MeshPart:
    """One colour of a converted mesh: its STL file and the colour (r, g, b, a in [0, 1])."""

    file: Path
    rgba: tuple[float, float, float, float]


def write_stl(path: Path, vertices: np.ndarray, faces: np.ndarray) -> None:
    """Write triangles as a binary STL file (what MuJoCo reads fastest)."""
    tri = np.asarray(vertices, dtype=np.float32)[np.asarray(faces, dtype=np.int64)]  # (n, 3, 3)
    normals = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    normals = np.divide(normals, lengths, out=np.zeros_like(normals), where=lengths > 0)
    record = np.zeros(len(tri), dtype=[("n", "<f4", 3), ("v", "<f4", (3, 3)), ("attr", "<u2")])
    record["n"], record["v"] = normals, tri
    with open(path, "wb") as out:
        out.write(b"hrc: converted from COLLADA".ljust(80, b" "))
        out.write(struct.pack("<I", len(tri)))
        out.write(record.tobytes())


def simplify(vertices: np.ndarray, faces: np.ndarray, cell: float) -> tuple[np.ndarray, np.ndarray]:
    """Vertex clustering: every vertex moved to the mean of the vertices in its grid cell of edge
    ``cell``, the faces that collapse dropped. Keeps the shape to within a cell::

        v, f = simplify(vertices, faces, 0.0015)
    """
    keys = np.floor(np.asarray(vertices, dtype=float) / cell).astype(np.int64)
    _, cluster, counts = np.unique(keys, axis=0, return_inverse=True, return_counts=True)
    cluster = cluster.reshape(-1)
    merged = np.zeros((len(counts), 3))
    np.add.at(merged, cluster, vertices)
    merged /= counts[:, None]
    tri = cluster[np.asarray(faces, dtype=np.int64)]
    keep = (tri[:, 0] != tri[:, 1]) & (tri[:, 1] != tri[:, 2]) & (tri[:, 0] != tri[:, 2])
    tri = tri[keep]
    _, first = np.unique(np.sort(tri, axis=1), axis=0, return_index=True)  # each triangle once
    return merged, tri[np.sort(first)]


def _colour_of(geometry: object) -> tuple[float, float, float, float]:
    visual = getattr(geometry, "visual", None)
    kind = getattr(visual, "kind", None)
    if kind == "texture":
        colour = getattr(getattr(visual, "material", None), "main_color", None)
    elif kind in ("face", "vertex"):
        colour = getattr(visual, "main_color", None)
    else:
        colour = None
    if colour is None:
        return DEFAULT_RGBA
    r, g, b, a = (float(c) / 255.0 for c in np.asarray(colour)[:4])
    return (round(r, 4), round(g, 4), round(b, 4), round(a, 4) or 1.0)


#: COLLADA's up axes, as the rotation that turns each into z up (trimesh leaves it to the reader).
_UP = {
    "Z_UP": np.eye(3),
    "Y_UP": np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]]),  # +90 deg about x
    "X_UP": np.array([[0.0, -1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]]),
}


def _up_axis(source: Path) -> np.ndarray:
    """The rotation to z up for a COLLADA file's ``<up_axis>`` (z up when it names none)."""
    head = source.read_bytes()[:4096].decode("utf-8", errors="replace")
    for name, rotation in _UP.items():
        if f"<up_axis>{name}</up_axis>" in head:
            return rotation
    return _UP["Z_UP"]


def convert_collada(
    source: Path, out_dir: Path, stem: str, merge: bool = False, cell: float = VISUAL_CELL_M
) -> list[MeshPart]:
    """Convert a COLLADA (or STL) file into binary STL files in ``out_dir``: one per colour
    (``STEM_0.stl``, ``STEM_1.stl`` ...), simplified on a grid of ``cell`` (in the file's units), or a
    single ``STEM.stl`` as it is with ``merge`` (a collision mesh, whose colour nobody sees and
    whose shape must stay). Parts of fewer than 4 triangles are dropped (MuJoCo rejects meshes it
    cannot make a volume of)."""
    import trimesh  # heavy, and needed only when the cache misses

    scene: Any = trimesh.load(str(source), force="scene")
    up = _up_axis(source)
    by_colour: dict[tuple[float, float, float, float], list[np.ndarray]] = {}
    faces_of: dict[tuple[float, float, float, float], list[np.ndarray]] = {}
    for node in scene.graph.nodes_geometry:
        transform, name = scene.graph[node]
        geometry = scene.geometry[name]
        vertices = np.asarray(geometry.vertices, dtype=float)
        vertices = vertices @ transform[:3, :3].T + transform[:3, 3]
        vertices = vertices @ up.T
        colour = DEFAULT_RGBA if merge else _colour_of(geometry)
        chunks = by_colour.setdefault(colour, [])
        offset = sum(len(v) for v in chunks)
        chunks.append(vertices)
        faces_of.setdefault(colour, []).append(np.asarray(geometry.faces, dtype=np.int64) + offset)
    parts: list[MeshPart] = []
    for colour, chunks in by_colour.items():
        vertices, faces = np.concatenate(chunks), np.concatenate(faces_of[colour])
        if not merge:
            vertices, faces = simplify(vertices, faces, cell)
        if len(faces) < 4:
            continue
        file = out_dir / (f"{stem}.stl" if merge else f"{stem}_{len(parts)}.stl")
        write_stl(file, vertices, faces)
        parts.append(MeshPart(file, colour))
    if not parts:
        raise ValueError(f"{source}: no triangles to convert")
    return parts
