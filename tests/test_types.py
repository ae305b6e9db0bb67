"""The type checker passes on the whole package (mypy, with the configuration in pyproject.toml)."""

from __future__ import annotations

from typecheck import run_mypy


def test_mypy_finds_no_error_in_the_package():
    result = run_mypy()
    assert result.returncode == 0, result.stdout + result.stderr
    assert "Success: no issues found" in result.stdout
