"""scenes/SCENES.md opens with a table of every scene: it says what loading each scene says."""

from __future__ import annotations

from pathlib import Path

from hrc.scenes.world import MujocoWorld, shipped_scenes

SCENES_MD = Path(__file__).resolve().parents[2] / "scenes" / "SCENES.md"


def _names(cell: str) -> list[str]:
    return [] if cell.strip() == "none" else [n.strip().strip("`") for n in cell.split(",")]


def test_the_table_of_scenes_matches_the_scenes():
    lines = SCENES_MD.read_text().splitlines()
    start = lines.index("| scene | robot | parts | places | cameras | person's hand | head |") + 2
    rows = {}
    for line in lines[start:]:
        if not line.startswith("|"):
            break  # the table ends at the first line that is not a row
        cells = [c.strip() for c in line.strip("|").split("|")]
        rows[cells[0].strip("`")] = cells
    assert sorted(rows) == shipped_scenes()
    for name, (_, robot, parts, places, cameras, person, head) in rows.items():
        world = MujocoWorld(name, physics="kinematic")
        m = world.model
        assert robot == world.robot.name, name
        assert _names(parts) == list(world.parts), name
        assert _names(places) == list(world.places), name
        assert _names(cameras) == [m.camera(i).name for i in range(m.ncam)], name
        facts = ("yes" if world.has_person else "no", "yes" if world.has_head else "no")
        assert (person, head) == facts, name
