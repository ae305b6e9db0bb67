"""The scenes shipped in ``scenes/``, and finding a scene file by name or path."""

from __future__ import annotations

from pathlib import Path

from hrc.files import read_bytes

SCENES_DIR = Path(__file__).resolve().parent
#: The largest scene file read (MJCF text; the shipped ones are under 20 kB).
MAX_SCENE_BYTES = 4_000_000


def find_scene(name_or_path: str | Path) -> Path:
    """A scene file by path, or a shipped scene by name (``workcell_demo``)."""
    path = Path(name_or_path)
    if path.suffix == ".xml" or path.exists():
        return path
    return SCENES_DIR / f"{name_or_path}.xml"


def check_scene_file(path: Path) -> None:
    """Refuse a scene file that is not a regular file of at most :data:`MAX_SCENE_BYTES` (a device,
    a FIFO, ``/proc``) with a :class:`~hrc.errors.FileError`, before MuJoCo's parser opens it."""
    read_bytes(path, MAX_SCENE_BYTES, "scene")


def shipped_scenes() -> list[str]:
    """Names of the scenes shipped in ``scenes/``."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.xml"))
