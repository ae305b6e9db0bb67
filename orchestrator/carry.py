"""The ``carry:`` section: blackboard keys whose value at the end of an episode is their initial
value in the next episode of the same run (the robot keeps its settings from one assembly to the
next)::

    blackboard: {speed: 0.5, delay: 0.0}
    carry: [speed, delay]

Every run starts from the file's values; from the second episode on, the carried keys start where
the episode before left them (over ``--set`` values too).
"""

from __future__ import annotations

import copy
from typing import Any

from hrc.errors import Location, did_you_mean
from hrc.source import YSeq

from .node import Context
from .ports import KEY_PATTERN
from .section import Reporter, RunSetup, Section, Session
from .spec import TreeSpec


class Carry(Session):
    """Takes the carried keys' values at the end of each episode into the next one."""

    def __init__(self, keys: list[str]):
        self.keys = keys
        self.carried: dict[str, Any] = {}  # as the last episode left them

    def start_run(self, seed: int) -> None:
        self.carried = {}  # a run starts from the file's values

    def start_episode(self, context: Context, seed: int) -> None:
        data = context.blackboard.data
        for key, value in self.carried.items():
            data[key] = copy.deepcopy(value)

    def end_episode(self, context: Context) -> None:
        data = context.blackboard.data
        self.carried = {k: copy.deepcopy(data[k]) for k in self.keys if k in data}


class CarrySection(Section[list[str]]):
    """``carry: [key, ...]``: keys of the file's ``blackboard:`` that carry over between episodes."""

    key = "carry"
    doc = "blackboard keys whose value at the end of an episode starts the next one"

    def read(self, value: object, loc: Location, tree: TreeSpec, report: Reporter) -> list[str] | None:
        if not isinstance(value, YSeq):
            report.error(loc, "'carry' must be a list of blackboard keys, e.g. [speed, delay]")
            return None
        keys: list[str] = []
        for i, key in enumerate(value):
            if not isinstance(key, str) or key not in tree.blackboard:
                report.error(
                    value.where(i),
                    f"carry names {key!r}, which is not a key of this file's 'blackboard:' section",
                    did_you_mean(str(key), tree.blackboard)
                    or "a carried key needs an initial value for the first episode: add it to 'blackboard:'",
                )
            elif key in keys:
                report.error(value.where(i), f"carry names {key!r} twice")
            else:
                keys.append(key)
        return keys

    def schema(self) -> dict[str, Any]:
        return {
            "description": self.doc,
            "type": ["array", "null"],
            "items": {"type": "string", "pattern": f"^{KEY_PATTERN}$"},
            "uniqueItems": True,
        }

    def open(self, value: list[str] | None, setup: RunSetup) -> Session | None:
        return Carry(value) if value else None
