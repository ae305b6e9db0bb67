"""The package installs as one import name, `hrc`, and each of its modules has one name."""

from __future__ import annotations

import importlib
import importlib.util
import pkgutil
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import hrc

REPO = Path(__file__).resolve().parents[1]
FOLDERS = ("orchestrator", "skills", "policies", "scenes", "trees")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    """The wheel built from the repository's files (copied, so the checkout is left as it was)."""
    src = tmp_path_factory.mktemp("src") / "hrc-orchestrator"
    ignore = shutil.ignore_patterns(".git", ".venv", "__pycache__", "build", "dist", "*.egg-info", "out")
    shutil.copytree(REPO, src, ignore=ignore)
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", out, src],
        check=True,
        capture_output=True,
    )
    (found,) = out.glob("hrc_orchestrator-*.whl")
    return found


def test_the_wheel_adds_exactly_one_top_level_import_name(wheel):
    names = zipfile.ZipFile(wheel).namelist()
    top = {n.split("/")[0] for n in names if not n.split("/")[0].endswith(".dist-info")}
    assert top == {"hrc"}
    # the data a run needs comes along: shipped trees, scenes, robots, participant profiles
    for needed in (
        "hrc/__init__.py",
        "hrc/orchestrator/cli/__init__.py",
        "hrc/trees/birdhouse_handover.yaml",
        "hrc/scenes/workcell_demo.xml",
        "hrc/scenes/robots/panda/panda.yaml",
        "hrc/orchestrator/hri/profiles/cautious.yaml",
        *(
            f"hrc/orchestrator/monitor/static/{page}"
            for page in (
                "index.html",
                *(f"{part}.{ext}" for part in ("monitor", "graph", "person") for ext in ("js", "css")),
            )
        ),
    ):
        assert needed in names
    assert not any(n.startswith("hrc/tests/") or n.startswith("hrc/benchmarks/") for n in names)
    # every subpackage comes along (one left out of pyproject's `packages` would be missing)
    for folder in FOLDERS:
        for init in sorted((REPO / folder).rglob("__init__.py")):
            module = "hrc/" + init.relative_to(REPO).as_posix()
            assert module in names, f"{module} is not in the wheel: add its package to pyproject.toml"


def test_the_public_api_is_where_a_user_expects_it():
    import hrc.policies
    from hrc import load_tree, run
    from hrc.policies import Decision, Param, Policy

    assert callable(load_tree) and callable(run)
    assert (Decision, Param, Policy) == (hrc.policies.Decision, hrc.policies.Param, hrc.policies.Policy)
    with pytest.raises(AttributeError, match="no attribute 'nothing'"):
        hrc.nothing  # noqa: B018


def test_no_module_is_importable_under_a_second_name():
    for folder in FOLDERS:
        assert importlib.util.find_spec(folder) is None, f"'{folder}' is importable outside hrc"
    for info in pkgutil.walk_packages(hrc.__path__, "hrc."):
        if not info.name.endswith("__main__"):
            importlib.import_module(info.name)
    # the package's own files: the root's modules and the subpackages' folders (not .venv, tests, ...)
    folders = [REPO / f for f in FOLDERS]
    for name, module in list(sys.modules.items()):
        file = getattr(module, "__file__", None)
        if not file:
            continue
        path = Path(file).resolve()
        if path.parent == REPO or any(path.is_relative_to(d) for d in folders):
            assert name == "hrc" or name.startswith("hrc."), f"{path} is imported as '{name}'"
