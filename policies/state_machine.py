"""The state-machine baseline of TLPC (papers/001): the approach of the authors' earlier work
(the paper's ref. [15]), against which the deep-Q learner is compared.

Each demonstrated ordering is a fixed sequence of states; the robot finds the demonstrations
whose beginning is the sequence so far and fetches the part that comes next in the first of them
(in the order they were demonstrated). A rejection moves it to the next such demonstration for
as long as the sequence stays where it is — a transition of the state machine, not learning:
nothing carries over to the next state or the next collaboration, and the order of the
demonstrations never changes::

    sm = StateMachine()
    sm.demonstrate(["R", "O", "B", "O", "T"], parts)
    sm.demonstrate(["R", "O", "M", "O", "T"], parts)
    sm.act({"sequence": ["R", "O"]}, parts).option    # 'B': ROBOT was demonstrated first
    # rejected: the next fetch at RO is 'M' (ROMOT); at ROM and after, ROMOT alone matches

A sequence that no demonstration begins with (the person went their own way) is no state of
the machine: it fetches the first of the options still available (the observation's
``available``: the parts that lie in the secondary workspace), then the next after each
rejection; so it does too once every demonstrated transition of a state has been rejected. A
demonstrated next part that is not available is skipped.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .policy import Decision, Param, Policy, PolicyError


class StateMachine(Policy):
    """TLPC's baseline: the demonstrated orderings as a fixed state machine, no learning."""

    kind = "state_machine"
    state_version = 1
    params = (Param("max_length", int, 15, "the longest sequence it accepts", minimum=1),)

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        self.demos: list[list[str]] = []
        self._at: tuple[str, ...] | None = None  # the state the rejections below were counted in
        self._rejected = 0

    def demonstrate(self, sequence: Sequence[str], options: Sequence[str]) -> int:
        """Add a demonstrated ordering (a fixed sequence of states); returns its length."""
        seq = [str(p) for p in sequence]
        if not seq or len(seq) > self.config["max_length"]:
            raise PolicyError(f"a demonstration needs 1 to {self.config['max_length']} parts, got {len(seq)}")
        unknown = [p for p in seq if p not in options]
        if unknown:
            raise PolicyError(f"parts {unknown} of the demonstration are not options ({', '.join(options)})")
        self.demos.append(seq)
        return len(seq)

    def demonstrations(self) -> int:
        """How many orderings it has been shown."""
        return len(self.demos)

    def simulate(self) -> int:
        """A state machine explores nothing: 0."""
        return 0

    def pretrain(self, steps: int) -> list[float]:
        """A state machine has nothing to train: its states are the demonstrations."""
        return []

    def candidates(self, sequence: Sequence[str]) -> list[str]:
        """The next part of each demonstration that begins with ``sequence``, in demonstration
        order, each part once."""
        out: list[str] = []
        n = len(sequence)
        for demo in self.demos:
            if len(demo) > n and demo[:n] == list(sequence) and demo[n] not in out:
                out.append(demo[n])
        return out

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        seq = observation.get("sequence")
        if not isinstance(seq, list | tuple) or not all(isinstance(p, str) for p in seq):
            raise PolicyError(f"state_machine needs an observation 'sequence', got {seq!r}")
        state = tuple(seq)
        if state != self._at:
            self._at, self._rejected = state, 0  # a new state: its first transition again
        available = observation.get("available")
        if available is None:
            available = list(options)
        elif not isinstance(available, list | tuple) or not all(isinstance(p, str) for p in available):
            raise PolicyError(f"the observation's 'available' must be a list of parts, got {available!r}")
        nexts = [p for p in self.candidates(seq) if p in options and p in available]
        # then (no demonstrated state, or every demonstrated transition rejected) the parts left,
        # in the options' order
        nexts += [p for p in options if p in available and p not in nexts]
        nexts = nexts or list(options)
        option = nexts[self._rejected % len(nexts)]
        return Decision(option=option, options=tuple(options), observation={"sequence": list(seq)})

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        """A rejection (reward < 0) in the same state moves to the next matching demonstration;
        nothing else changes."""
        if reward < 0 and tuple(decision.observation.get("sequence", ())) == self._at:
            self._rejected += 1
        return {"rejections_here": self._rejected}

    def state(self) -> dict[str, Any]:
        return {"demos": [" ".join(d) for d in self.demos]}

    def load(self, state: Mapping[str, Any]) -> None:
        demos = state.get("demos", [])
        if not isinstance(demos, list | tuple) or not all(isinstance(d, str) for d in demos):
            raise PolicyError(f"state_machine state's 'demos' must be strings of parts, got {demos!r}")
        self.demos = [d.split() for d in demos]
