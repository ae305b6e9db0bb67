"""Simple leaves: fixed outcomes and waiting on the simulated clock.

::

    - always_success
    - always_failure: {reason: part_missing}
    - running                       # never finishes (until halted)
    - wait: {seconds: 0.5}          # simulated seconds
"""

from __future__ import annotations

from py_trees.common import Status

from hrc.errors import FailureReason

from ..node import Node
from ..ports import Input
from ..registry import builtin


@builtin
class AlwaysSuccess(Node):
    """Succeed at once."""

    type_name = "always_success"

    def update(self) -> Status:
        return Status.SUCCESS


@builtin
class AlwaysFailure(Node):
    """Fail at once, with a reason."""

    type_name = "always_failure"
    ports = (Input("reason", str, FailureReason.FAILED.value, "the failure reason to report"),)

    def update(self) -> Status:
        return self.fail(self.input("reason"))


@builtin
class Running(Node):
    """Stay RUNNING until halted."""

    type_name = "running"

    def update(self) -> Status:
        return Status.RUNNING


@builtin
class Wait(Node):
    """Stay RUNNING for ``seconds`` of simulated time, then succeed."""

    type_name = "wait"
    ports = (Input("seconds", float, doc="simulated seconds to wait", minimum=0.0),)

    def initialise(self) -> None:
        self.until = self.now + float(self.input("seconds"))

    def update(self) -> Status:
        if self.now >= self.until - 1e-9:
            self.feedback_message = f"waited {self.input('seconds'):g} s"
            return Status.SUCCESS
        self.feedback_message = f"{self.until - self.now:.2f} s left"
        return Status.RUNNING
