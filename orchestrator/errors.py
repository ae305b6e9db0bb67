"""Diagnostics and the exceptions that carry them.

Every problem found in a tree file becomes a :class:`Diagnostic` that names the file, the line
and the column, says what is wrong and, where it can, how to fix it::

    trees/demo.yaml:12:7: error: unknown node type 'sequnce'
      hint: did you mean 'sequence'?

Loading and validation collect all the diagnostics of a file they can find in one pass and raise
:class:`TreeError` with the list. The CLI prints them and exits with code 2.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable
from dataclasses import dataclass


@dataclass(frozen=True)
class Location:
    """A place in a file: 1-based line and column."""

    file: str
    line: int
    col: int

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One problem in a tree file."""

    location: Location
    message: str
    hint: str | None = None
    severity: str = "error"

    def __str__(self) -> str:
        text = f"{self.location}: {self.severity}: {self.message}"
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


class OrchestratorError(Exception):
    """Base class of the orchestrator's own errors."""


class TreeError(OrchestratorError):
    """A tree file (or a file it includes) is invalid. ``diagnostics`` lists every problem found."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics = sorted(
            diagnostics, key=lambda d: (d.location.file, d.location.line, d.location.col)
        )
        super().__init__("\n".join(str(d) for d in self.diagnostics))


class UsageError(OrchestratorError):
    """The command line or the Python API was called with a bad argument."""


class RegistryError(OrchestratorError):
    """A node type could not be registered (bad declaration, duplicate name, broken plug-in)."""


def did_you_mean(word: str, candidates: Iterable[str], synonyms: dict[str, str] | None = None) -> str | None:
    """Return a ``did you mean 'x'?`` hint for a misspelt ``word``, or None.

    >>> did_you_mean("sequnce", ["sequence", "selector"])
    "did you mean 'sequence'?"
    """
    if synonyms and word.lower() in synonyms:
        return f"did you mean '{synonyms[word.lower()]}'?"
    pool = list(candidates)
    lowered = {c.lower(): c for c in pool}
    if word.lower() in lowered:
        return f"did you mean '{lowered[word.lower()]}'? (names are case-sensitive)"
    close = difflib.get_close_matches(word, pool, n=3, cutoff=0.6)
    if not close:
        return None
    if len(close) == 1:
        return f"did you mean '{close[0]}'?"
    return "did you mean " + " or ".join(f"'{c}'" for c in close) + "?"
