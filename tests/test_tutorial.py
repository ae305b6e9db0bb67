"""docs/tutorial.md works as the page shows it: its files, its commands and their output."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

PAGE = Path(__file__).resolve().parents[1] / "docs" / "tutorial.md"
#: A fenced block: its info string (language, then words like file=NAME or output) and its text.
BLOCK = re.compile(r"^```([^\n]*)\n(.*?)^```$", re.S | re.M)
WALL = re.compile(r"\d+\.\d ms wall")  # the only figure of the output that is not the seed's


def blocks() -> list[tuple[list[str], str]]:
    return [(info.split(), text) for info, text in BLOCK.findall(PAGE.read_text(encoding="utf-8"))]


def test_the_tutorials_files_and_commands_give_the_output_the_page_shows(tmp_path):
    steps = blocks()
    files = [
        (info[1].removeprefix("file="), text) for info, text in steps if info[1:2] and "file=" in info[1]
    ]
    assert [name for name, _ in files] == ["people/ordered.yaml", "two_parts.yaml", "tally.py", "run_task.py"]
    for name, text in files:
        (tmp_path / name).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / name).write_text(text, encoding="utf-8")
    ran = 0
    for i, (info, text) in enumerate(steps):
        if info[:1] != ["sh"]:
            continue
        (command,) = text.splitlines()
        argv = shlex.split(command)
        argv = [sys.executable, "-m", "hrc", *argv[1:]] if argv[0] == "hrc" else [sys.executable, *argv[1:]]
        done = subprocess.run(argv, cwd=tmp_path, capture_output=True, text=True, timeout=600)
        assert done.returncode == 0, f"{command}: {done.stderr}"
        shown_info, shown = steps[i + 1]
        assert shown_info == ["text", "output"], f"the page shows no output after {command}"
        assert WALL.sub("WALL", done.stdout) == WALL.sub("WALL", shown), f"{command} printed:\n{done.stdout}"
        ran += 1
    assert ran == 3
