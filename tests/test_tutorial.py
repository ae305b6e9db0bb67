"""docs/tutorial.md works as the page shows it: its files, its commands and their output."""

from __future__ import annotations

import re
import shlex
import subprocess
import sys
from pathlib import Path

from hrc import load_tree, run
from hrc.scenes.world import MujocoWorld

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


README = PAGE.parents[1] / "README.md"


def test_the_readmes_tree_runs_with_the_tutorials_person(tmp_path):
    (tree,) = [text for info, text in BLOCK.findall(README.read_text(encoding="utf-8")) if info == "yaml"]
    (profile,) = [text for info, text in blocks() if info == ["yaml", "file=people/ordered.yaml"]]
    (tmp_path / "people").mkdir()
    (tmp_path / "people" / "ordered.yaml").write_text(profile, encoding="utf-8")
    (tmp_path / "hand_over.yaml").write_text(tree, encoding="utf-8")
    world = MujocoWorld("workcell_demo", physics="kinematic")
    result = run(load_tree(tmp_path / "hand_over.yaml"), world=world)
    assert result.ok and result.episodes[0].blackboard["parts_left"] == []
    assert world.in_person_hand("block_red")  # the last one asked for (the blue one is put down)


def test_the_readmes_own_tests_pass():
    (code,) = [text for info, text in BLOCK.findall(README.read_text(encoding="utf-8")) if info == "python"]
    namespace: dict = {}
    exec(compile(code, str(README), "exec"), namespace)  # the README's own code, as a reader copies it
    tests = [f for name, f in namespace.items() if name.startswith("test_")]
    assert tests
    for test in tests:
        test()


def test_the_readmes_first_command_prints_what_the_readme_shows(tmp_path):
    shown = next(
        text
        for info, text in BLOCK.findall(README.read_text(encoding="utf-8"))
        if "episodes succeeded" in text
    )
    done = subprocess.run(
        [sys.executable, "-m", "hrc", "run"], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert done.returncode == 0, done.stderr
    assert WALL.sub("WALL", done.stdout) == WALL.sub("WALL", shown)
