"""Shared helpers: build a tree from a YAML string and run it headless."""

from __future__ import annotations

import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
# The suite tests the installed package `hrc`. `python -m pytest` from the repository root puts
# the root on sys.path, where the folders `orchestrator/`, `skills/`, ... would be importable a
# second time under their bare names; take it off so that every module has one name.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != REPO]

import pytest  # noqa: E402 - after the sys.path fix above

from hrc.orchestrator import RunResult, TreeError, load_tree_text, run  # noqa: E402

DATA = Path(__file__).parent / "data"


class _RootIsNotATestPackage:
    """pytest collects every folder with an ``__init__.py`` on the way to a test as a package and
    imports it under the folder's name; the repository root is the package ``hrc`` (installed
    under that name), so it is collected as a plain folder instead."""

    @pytest.hookimpl(tryfirst=True)
    def pytest_collect_directory(self, path: Path, parent: pytest.Collector) -> pytest.Collector | None:
        return pytest.Dir.from_parent(parent, path=path) if path == REPO else None


def pytest_configure(config: pytest.Config) -> None:
    # registered as a plugin (not a conftest hook), so that it is asked about the root folder too
    config.pluginmanager.register(_RootIsNotATestPackage(), "hrc-root-is-not-a-test-package")


@pytest.fixture(scope="module")
def browser() -> Iterator[object]:
    """Debian's chromium through Playwright, one per test module (tests/browser.py; skips the
    module where chromium or Playwright is missing)."""
    import browser as chromium  # a module of tests/: imported only by the tests that use a browser

    yield from chromium.launch()


def fake_site(folder: Path, dist: str, entry_points: str, modules: dict[str, str] | None = None) -> Path:
    """A folder that, on PYTHONPATH, looks like an installed distribution ``dist`` with these
    entry points (``entry_points.txt`` text) and modules (file name -> source)."""
    info = folder / f"{dist.replace('-', '_')}-0.1.dist-info"
    info.mkdir(parents=True)
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text(entry_points)
    for name, source in (modules or {}).items():
        (folder / name).write_text(source)
    return folder


def tree_text(body: str) -> str:
    """A tree file around ``body`` (the root node, indented as under 'root:')."""
    return "version: 1\nname: t\nroot:\n" + textwrap.indent(textwrap.dedent(body).strip("\n"), "  ") + "\n"


def run_yaml(text: str, **kwargs) -> RunResult:
    """Load a whole tree file given as text and run it."""
    return run(load_tree_text(textwrap.dedent(text)), **kwargs)


def errors_of(text: str, file: str = "t.yaml", base_dir: str | Path = ".") -> list[str]:
    """The diagnostics of an invalid tree, as printed (``file:line:col: error: ...``)."""
    with pytest.raises(TreeError) as info:
        load_tree_text(textwrap.dedent(text), file=file, base_dir=base_dir)
    return [str(d) for d in info.value.diagnostics]
