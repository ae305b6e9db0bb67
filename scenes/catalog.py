"""The scenes shipped in ``scenes/``, and finding a scene file by name or path."""

from __future__ import annotations

from pathlib import Path

SCENES_DIR = Path(__file__).resolve().parent


def find_scene(name_or_path: str | Path) -> Path:
    """A scene file by path, or a shipped scene by name (``workcell_demo``)."""
    path = Path(name_or_path)
    if path.suffix == ".xml" or path.exists():
        return path
    return SCENES_DIR / f"{name_or_path}.xml"


def shipped_scenes() -> list[str]:
    """Names of the scenes shipped in ``scenes/``."""
    return sorted(p.stem for p in SCENES_DIR.glob("*.xml"))
