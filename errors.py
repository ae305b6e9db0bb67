"""The errors of hrc: one base class, one subclass per kind of bad input, and diagnostics.

Every error hrc raises on purpose is an :class:`HrcError`. Bad input of any kind, a file or an
argument that cannot be used, is an :class:`InputError`; the CLI exits with code 2 for it and
prints its message (or each diagnostic) without a traceback::

    HrcError
    ├── InputError                      exit 2: bad input, nothing ran or nothing more runs
    │   ├── LocatedError                diagnostics, each at FILE:LINE:COL
    │   │   ├── TreeError               a tree file or a file it includes
    │   │   └── RobotSpecError          a robot spec file (also a SceneError)
    │   ├── SceneError                  a scene cannot be loaded or lacks what is needed
    │   │   └── WorldError              a world cannot be opened (unknown kind, bad option)
    │   ├── PolicyError                 a policy's kind, parameters or saved state
    │   │   └── PolicyStateError        a saved policy profile cannot be read
    │   ├── ParticipantError            a participant profile or model
    │   ├── UsageError                  the command line or the Python API
    │   ├── RegistryError               a node type or plug-in that cannot be registered
    │   └── VideoError                  a video cannot be recorded here
    └── (run-time failures raised inside a run: MotionError, SkillFailed, PortError)

Why a node of a tree failed is a :class:`FailureReason`: one enumeration for the skills, the
motion stack and the nodes of the core and the HRI layer (documented in docs/skills.md).

A problem in a tree file becomes a :class:`Diagnostic` that names the file, the line and the
column, says what is wrong and, where it can, how to fix it::

    trees/demo.yaml:12:7: error: unknown node type 'sequnce'
      hint: did you mean 'sequence'?

Loading and validation collect all the diagnostics of a file they can find in one pass and raise
one :class:`TreeError` with the list.
"""

from __future__ import annotations

import difflib
import functools
import math
import sys
from collections.abc import Iterable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

#: How many characters of a name from the input a diagnostic shows before an ellipsis.
MAX_SHOWN = 60


def escape(text: str) -> str:
    """``text`` with control and escape characters written as Python escapes (``\\x1b``,
    ``\\n``), so that a name from a file can never move the cursor or recolour a terminal."""
    if text.isprintable():
        return text
    return "".join(c if c.isprintable() else repr(c)[1:-1] for c in text)


def printable(text: str) -> str:
    r"""``text`` for a terminal: every line escaped (:func:`escape`), the line breaks kept, so that
    nothing read from a file or a command line (a tree's name, a file name) reaches the terminal
    as a control sequence.

    >>> printable("tree" + chr(27) + "[31m" + chr(10) + "hint" + chr(7)).split(chr(10))
    ['tree\\x1b[31m', 'hint\\x07']
    """
    if text.isprintable():
        return text
    return "\n".join(escape(line) for line in text.split("\n"))


def shown(name: object, limit: int = MAX_SHOWN) -> str:
    """A name from the input as a diagnostic shows it: escaped (:func:`escape`) and cut to
    ``limit`` characters with an ellipsis.

    >>> shown("bell" + chr(7)), shown("x" * 70)[-4:]
    ('bell\\\\x07', 'xxx…')
    """
    text = escape(name if isinstance(name, str) else str(name))
    return text if len(text) <= limit else text[: limit - 1] + "…"


def is_finite(value: int | float) -> bool:
    """Whether a number is finite and usable as a float (``10**400`` as an integer is not)."""
    if isinstance(value, int):
        return -sys.float_info.max <= value <= sys.float_info.max
    return math.isfinite(value)


def nonfinite(value: Any, depth: int = 0) -> str | None:
    """``nan``, ``inf`` or ``-inf`` (or an integer too large for a float) when ``value`` is or
    holds one (in a list or a mapping), else None: such a number never reaches the robot."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int | float):
        if is_finite(value):
            return None
        return "a number too large" if isinstance(value, int) else repr(float(value))
    if depth < 64 and isinstance(value, list | tuple):
        return next((bad for item in value if (bad := nonfinite(item, depth + 1)) is not None), None)
    if depth < 64 and isinstance(value, dict):
        return next((bad for item in value.values() if (bad := nonfinite(item, depth + 1)) is not None), None)
    return None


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
        # Names from the input are escaped where they are quoted (shown()); this is the net
        # under that: no control character of a message reaches the terminal raw.
        text = f"{self.location}: {self.severity}: {_lines(self.message)}"
        if self.hint:
            text += f"\n  hint: {_lines(self.hint)}"
        return text


def _lines(text: str) -> str:
    return "\n".join(escape(line) for line in text.split("\n"))


class HrcError(Exception):
    """Base class of every error hrc raises on purpose."""


class InputError(HrcError):
    """Bad input: a file, a value or an argument that cannot be used (the CLI exits with 2)."""


class LocatedError(InputError):
    """Bad input found in a file: ``diagnostics`` lists every problem, each at FILE:LINE:COL."""

    def __init__(self, diagnostics: Iterable[Diagnostic]):
        self.diagnostics = sorted(
            diagnostics, key=lambda d: (d.location.file, d.location.line, d.location.col)
        )
        super().__init__("\n".join(str(d) for d in self.diagnostics))


class TreeError(LocatedError):
    """A tree file (or a file it includes) is invalid. ``diagnostics`` lists every problem found."""


class SceneError(InputError):
    """A scene could not be loaded or lacks what the world needs (named in the message)."""


class RobotSpecError(SceneError, LocatedError):
    """A robot spec file is invalid (the diagnostics name file, line and the bad value)."""


class WorldError(SceneError):
    """A world could not be opened (unknown kind, missing scene, bad option)."""


class PolicyError(InputError):
    """A policy could not be made or used: unknown kind, bad parameter, bad option, a saved state
    it cannot load, or (raised by the learner while the tree runs) data it refuses, such as a
    reward out of its range: the episode fails at the node that asked it and the run exits 2."""


class PolicyStateError(PolicyError):
    """A saved policy profile cannot be read (corrupt, another kind, another version)."""


class ParticipantError(InputError):
    """A participant could not be made (unknown profile or model, bad profile file)."""


class FileError(InputError):
    """A file cannot be written or read safely: a device, FIFO, directory or symlink where a
    regular file belongs, a file over its size cap, a full disk, a folder that is in use."""


class UsageError(InputError):
    """The command line or the Python API was called with a bad argument."""


class RegistryError(InputError):
    """A node type could not be registered (bad declaration, duplicate name, broken plug-in)."""


class VideoError(InputError):
    """A video cannot be recorded here (no offscreen rendering, no encoder, bad file name)."""


def did_you_mean(word: str, candidates: Iterable[str], synonyms: dict[str, str] | None = None) -> str | None:
    """Return a ``did you mean 'x'?`` hint for a misspelt ``word``, or None.

    >>> did_you_mean("sequnce", ["sequence", "selector"])
    "did you mean 'sequence'?"
    """
    if not isinstance(word, str):  # a key of a YAML mapping may be a number, a date, null
        word = str(word)
    if len(word) > 4 * MAX_SHOWN:  # no misspelling is that long (and difflib is quadratic)
        return None
    if synonyms and word.lower() in synonyms:
        return f"did you mean '{synonyms[word.lower()]}'?"
    pool = [c for c in candidates if isinstance(c, str)]
    lowered = {c.lower(): c for c in pool}
    if word.lower() in lowered:
        return f"did you mean '{shown(lowered[word.lower()])}'? (names are case-sensitive)"
    close = _close_matches(word, tuple(pool))
    if not close:
        return None
    if len(close) == 1:
        return f"did you mean '{shown(close[0])}'?"
    return "did you mean " + " or ".join(f"'{shown(c)}'" for c in close) + "?"


@functools.lru_cache(maxsize=1024)
def _close_matches(word: str, pool: tuple[str, ...]) -> list[str]:
    """difflib's close matches, remembered: a file of 100,000 misspelt nodes of a few kinds asks
    the same question 100,000 times, and each answer costs milliseconds."""
    return difflib.get_close_matches(word, pool, n=3, cutoff=0.6)


class FailureReason(StrEnum):
    """Why a node failed: a skill, a motion, a node of the tree core or of the HRI layer.

    Each member is a ``str`` equal to its value (the string in the event log and the report)::

        raise SkillFailed(FailureReason.GRASP_MISSED, "the fingers closed on nothing")
        FailureReason.UNREACHABLE == "unreachable"          # True
    """

    # -- skills and the motion stack --------------------------------------------------------

    #: IK did not reach the pose, a joint goal is outside the limits, or the head cannot look there.
    UNREACHABLE = "unreachable"
    #: The plan needs more torque than a joint has, even slowed down.
    TORQUE_LIMIT = "torque_limit"
    #: A trajectory could not be planned (time parametrisation, line tolerance).
    PLANNING_FAILED = "planning_failed"
    #: Any other refusal of the motion stack.
    MOTION_FAILED = "motion_failed"
    #: The robot's spec and MJCF do not describe an arm the motion stack can plan for.
    INVALID_ROBOT = "invalid_robot"
    #: No such part, place or target; the part is not where it must be (held by someone else,
    #: taken away, not in the gripper); no head or person in the scene.
    OBJECT_MISSING = "object_missing"
    #: The gripper already holds another part.
    GRIPPER_FULL = "gripper_full"
    #: The fingers closed but the part is not between them.
    GRASP_MISSED = "grasp_missed"
    #: The part slipped out of the gripper (for 0.1 s) while moving or waiting.
    GRASP_LOST = "grasp_lost"
    #: The arm touched something other than the part it handles (dynamic physics).
    COLLISION = "collision"
    #: The part came to rest farther from the place than the tolerance.
    MISPLACED = "misplaced"
    #: Blocks that stood on the tower moved more than the tolerance while a block was stacked.
    TOWER_KNOCKED = "tower_knocked"
    #: The person refused the part (they asked for another one).
    REJECTED = "rejected"
    #: What was awaited did not happen in time (nobody took the part, the head did not settle,
    #: the person did not finish their step).
    TIMEOUT = "timeout"

    # -- nodes of the tree core ---------------------------------------------------------------
    #: ``check``: the key's value does not compare as the node asks.
    CONDITION = "condition"
    #: ``append``, ``remove``, ``pop``, ``length``, ``loop``: the key holds something other than a list.
    NOT_A_LIST = "not_a_list"
    #: ``pop``: the list is empty (``loop`` over an empty queue ends with its ``if_empty`` instead).
    EMPTY = "empty"
    #: ``remove``: the list does not hold the value.
    NOT_FOUND = "not_found"
    #: ``guard``: the condition stopped holding while the child ran.
    GUARD = "guard"
    #: ``for_each``: the child failed for an item.
    ITEM_FAILED = "item_failed"
    #: ``parallel``: more children failed than its ``success`` allows.
    CHILDREN_FAILED = "children_failed"
    #: ``always_failure`` without a ``reason`` of its own.
    FAILED = "failed"

    # -- HRI nodes ------------------------------------------------------------------------------
    #: ``request_part``: the participant asks for nothing more.
    NO_REQUEST = "no_request"
    #: ``recover``: the handling action chosen was to give up (the robot went home).
    GAVE_UP = "gave_up"
    #: ``recover``: the step failed for a reason that is not a deviation it handles.
    UNHANDLED = "unhandled"
    #: ``choose``, ``reward``, ``recover``, ``demonstrations``, ``demonstrate``, ``pretrain``: the
    #: policy the node asked raised (a ``PolicyError``: bad data for that learner, the run exits 2;
    #: any other exception: a bug of the learner, exit 1); the message names the policy and its kind.
    POLICY_ERROR = "policy_error"
