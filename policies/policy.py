"""The policy interface: act on an observation among named options, learn from a reward, save
and load what was learned.

A policy is what a ``choose`` node asks which of its branches to run. Tabular and neural
learners and fixed baselines are the same kind of thing to the tree::

    class Always(Policy):
        \"\"\"Always the first option.\"\"\"

        kind = "always_first"

        def act(self, observation, options):
            return Decision(options[0], tuple(options), dict(observation))

        def learn(self, decision, reward, next_observation=None):
            return {}

Policies know nothing of MuJoCo or skills: an observation is a mapping of plain values read from
blackboard keys, options are branch names, a reward is a number.
"""

from __future__ import annotations

import abc
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any, ClassVar, Protocol, runtime_checkable

import numpy as np

from hrc.errors import PolicyError, nonfinite, shown


@dataclass(frozen=True)
class Param:
    """A declared parameter of a policy kind (shown by ``hrc list``, checked when the tree loads)."""

    name: str
    type: type
    default: Any
    doc: str = ""
    choices: tuple[Any, ...] | None = None
    minimum: float | None = None

    def check(self, value: Any) -> str | None:
        """Why ``value`` is not acceptable, or None."""
        if self.type is float:
            ok = isinstance(value, int | float) and not isinstance(value, bool)
        elif self.type is int:
            ok = isinstance(value, int) and not isinstance(value, bool)
        elif self.type is list:
            ok = isinstance(value, list | tuple)
        else:
            ok = isinstance(value, self.type)
        if not ok:
            return f"expected {self.type.__name__}, got {shown(repr(value))}"
        bad = nonfinite(value)
        if bad is not None:  # a NaN learning rate or an infinite temperature is never meant
            return f"expected a finite number, got {bad}"
        if self.choices is not None and value not in self.choices:
            return "expected one of " + ", ".join(repr(c) for c in self.choices)
        if self.minimum is not None and value < self.minimum:
            return f"expected a value >= {self.minimum}"
        return None

    def describe(self) -> dict[str, Any]:
        out = {"name": self.name, "type": self.type.__name__, "default": self.default, "doc": self.doc}
        if self.choices is not None:
            out["choices"] = list(self.choices)
        return out


@dataclass
class Decision:
    """One choice a policy made: what it saw, what it could choose, what it chose and why."""

    option: str
    options: tuple[str, ...]
    observation: dict[str, Any]
    values: dict[str, float] | None = None  # Q-values or probabilities of the options
    explored: bool = False
    info: dict[str, Any] = field(default_factory=dict)

    def describe(self) -> dict[str, Any]:
        """A JSON-ready record for the event log."""
        out: dict[str, Any] = {
            "option": self.option,
            "options": list(self.options),
            "observation": self.observation,
            "explored": self.explored,
        }
        if self.values is not None:
            out["values"] = {k: round(float(v), 6) for k, v in self.values.items()}
        if self.info:
            out["info"] = self.info
        return out


class Policy(abc.ABC):
    """Base class of policy kinds; see the module docstring.

    ``params`` declares the parameters a tree file may set; they arrive validated as keyword
    arguments and are kept in ``self.config``. ``rng`` is the run's seeded generator: draw every
    random number from it. ``state()``/``load()`` carry what was learned (plain numbers, lists and
    numpy arrays only — it is saved without pickle); ``state_version`` changes when its layout does.
    """

    kind: ClassVar[str] = ""
    params: ClassVar[tuple[Param, ...]] = ()
    state_version: ClassVar[int] = 1

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        self.rng = rng if rng is not None else np.random.default_rng(0)
        known = {p.name: p for p in self.params}
        for name, value in config.items():
            if name not in known:
                raise PolicyError(f"policy kind '{self.kind}' has no parameter '{name}'")
            problem = known[name].check(value)
            if problem:
                raise PolicyError(f"parameter '{name}' of policy kind '{self.kind}': {problem}")
        self.config = {p.name: config.get(p.name, p.default) for p in self.params}

    @abc.abstractmethod
    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        """Choose one of ``options`` for ``observation``."""

    @abc.abstractmethod
    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        """Learn from the reward of an earlier decision; returns what changed (e.g. the TD error)."""

    def state(self) -> dict[str, Any]:
        """What was learned, to be saved (plain values and numpy arrays)."""
        return {}

    def load(self, state: Mapping[str, Any]) -> None:  # noqa: B027 - stateless policies load nothing
        """Restore what :meth:`state` returned."""

    def check_options(self, options: Sequence[str]) -> None:  # noqa: B027 - most kinds take any options
        """Raise :class:`PolicyError` when this policy's parameters do not fit the ``options`` of a
        ``choose`` node (e.g. a parameter that names an option the node does not have); the tree's
        validation calls it for every ``choose`` node of the policy, and reports it at its line."""

    @classmethod
    def migrate_state(cls, state: Mapping[str, Any], version: Any) -> dict[str, Any] | None:
        """The saved ``state`` of an older ``state_version`` in this kind's current layout, or None
        when this kind cannot read that version (the store then refuses the file, naming it)."""
        return None

    @classmethod
    def describe(cls) -> dict[str, Any]:
        doc = (cls.__doc__ or "").strip().split("\n\n")[0].replace("\n", " ")
        return {"kind": cls.kind, "doc": doc, "params": [p.describe() for p in cls.params]}


@runtime_checkable
class LearnsFromDemonstrations(Protocol):
    """A policy kind that a person can teach by demonstration (TLPC's ``dqfd``, its
    ``state_machine`` baseline): the tree's ``demonstrate`` and ``pretrain`` nodes call these."""

    def demonstrate(self, sequence: Sequence[str], options: Sequence[str]) -> int:
        """Take one demonstrated sequence of ``options``; returns how many transitions it gave."""
        ...

    def demonstrations(self) -> int:
        """How many sequences it has been shown."""
        ...

    def simulate(self) -> int:
        """Explore the demonstrations' states in a simulated environment; returns the experiences added."""
        ...

    def pretrain(self, steps: int) -> list[float]:
        """Learn ``steps`` steps from what it was shown; returns the loss of each."""
        ...


def first_options(kind: str, current: tuple[str, ...], options: Sequence[str], what: str) -> bool:
    """For a learner whose outputs are made for its first options: True when ``options`` are
    new (two or more distinct names: the caller builds for them now), False when they are the
    ones it has; raises :class:`PolicyError` when they differ from those (``what``: what the
    options are, for the message, e.g. "intentions").

    >>> first_options("ddqn", (), ["stop", "go"], "intentions")
    True
    >>> first_options("ddqn", ("stop", "go"), ("stop", "go"), "intentions")
    False
    """
    options = tuple(options)
    if current:
        if options != current:
            raise PolicyError(
                f"{kind} was created for {what} {list(current)}, now asked to choose among "
                f"{list(options)}; the {what} cannot change"
            )
        return False
    if len(options) < 2 or len(set(options)) != len(options):
        raise PolicyError(f"{kind} needs two or more distinct {what}, got {list(options)}")
    return True
