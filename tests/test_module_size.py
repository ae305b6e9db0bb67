"""Every module of the package ``hrc`` stays at most :data:`MOST_LINES` lines long (issue 28): a
longer one is split into cohesive modules (its public names re-exported where code imports them).

The package's modules are the files ``import hrc....`` reaches: the repository root's ``*.py`` and,
folder by folder, those of every subfolder that is a package (has an ``__init__.py``); the tests,
the benchmarks and the docs are not packages, so they are not counted::

    python -m pytest tests/test_module_size.py
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
#: The most lines a module of the package may have.
MOST_LINES = 600


def package_modules(folder: Path = REPO) -> Iterator[Path]:
    """The ``.py`` files of the package whose folder is ``folder``, its subpackages' included."""
    yield from sorted(folder.glob("*.py"))
    for sub in sorted(p for p in folder.iterdir() if p.is_dir() and not p.name.startswith(".")):
        if (sub / "__init__.py").is_file():
            yield from package_modules(sub)


def lines_of(path: Path) -> int:
    return len(path.read_text(encoding="utf-8").splitlines())


def test_the_package_is_found_and_the_tests_are_not_in_it():
    found = {p.relative_to(REPO).as_posix() for p in package_modules()}
    assert {"__init__.py", "orchestrator/runner.py", "orchestrator/experiments/erao.py"} <= found
    assert not any(f.split("/")[0] in ("tests", "benchmarks", "docs", ".venv") for f in found)


def test_every_module_has_at_most_600_lines():
    long = {p.relative_to(REPO).as_posix(): n for p in package_modules() if (n := lines_of(p)) > MOST_LINES}
    listed = "\n".join(f"  {file}: {n} lines" for file, n in sorted(long.items(), key=lambda kv: -kv[1]))
    assert not long, f"modules longer than {MOST_LINES} lines (split them by what they hold):\n{listed}"
