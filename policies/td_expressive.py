"""Transparent TD learning (papers/003): tabular Q-learning of a pointing sequence from a human
teacher's joystick, whose TD error drives the robot's expression.

The task (Sec. III-D, III-E): the robot points at one of five balls after the other; the state
is the step of the sequence the robot is at (0-4: "each state represented which step in the
sequence the robot was in", a 5 x 5 Q-table), the action the ball it points at next, and the
reward the teacher's joystick feedback over the action (Eq. 10, computed by the tree's
``joystick_reward`` node). After the fifth action the epoch ends in the final state (step 5, or
no next observation: no bootstrap).

Update and TD error, as written::

    TD      = r(s) + gamma * max_a' Q(s', a') - Q(s, a)             # Eq. 9
    Q(s, a) = Q(s, a) + alpha * TD                                   # Eq. 8

Expression (Sec. III-F): the robot stores the last TD error of each state and, in the same state
at the next epoch, moves *certainly* with an *anticipatory gaze* when it was >= 0 and
*uncertainly* with no anticipatory gaze when it was < 0; at the very beginning (no TD yet) it is
uncertain. Its face, right after the TD error is computed, is Table I: the TD error rounded to the
nearest integer in [-2, 2] (very_sad, sad, neutral, happy, very_happy)::

    policy = TdExpressive()
    d = policy.act({"step": 0}, ["red", "green", "blue", "yellow", "purple"])
    d.info["movement"], d.info["gaze"]          # ('uncertain', 'none'): no TD error stored yet
    policy.learn(d, 0.9, {"step": 1})           # {'td': 0.9, 'face': 'happy', ...}; step 5: final
    policy.act({"step": 0}, [...]).info["movement"]   # 'certain'

Selection is epsilon-decreasing (Sec. IV-A, papers/003 line 190: "after each action, the
probability to choose the best action—according to the Q-Table—increased"; "a maximum of 20
epochs for each learning session"). The paper gives no numbers. The default reads it as a
decrease after every action of the whole session, to the session's end:
``epsilon_schedule: linear``, epsilon = max(epsilon_min, epsilon_start * (1 - n /
epsilon_horizon)) after n actions, with the horizon the 100 actions of 20 epochs of five, so the
robot still explores in its last epochs (0.2 at the 16th, 0.05 at the 20th). Before issue 26 the
default was ``exponential``, epsilon_start * epsilon_decay ** n (x 0.95: below 0.01 after 90
actions, no exploration in the last two epochs), kept as the ablation. Ties among
the best actions are broken at random (an all-zero row at the start is a uniform choice).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from .policy import Decision, Param, Policy, PolicyError, first_options

#: Table I: the face for the TD error rounded to -2..2.
FACES = ("very_sad", "sad", "neutral", "happy", "very_happy")
#: Every expression the face shows: Table I, and doubt (Fig. 4) during uncertain sub-movements.
EXPRESSIONS = (*FACES, "doubt")


def face_for(td: float) -> str:
    """Table I: the facial expression whose TD value (-2..2) is closest to ``td``.

    Halves round away from zero (0.5 is happy, -0.5 sad: the value is as close to either, and the
    paper says no more); beyond the range the end expressions hold.

    >>> [face_for(x) for x in (-3.0, -1.5, -0.49, 0.0, 0.5, 1.49, 2.0, 7.0)]
    ['very_sad', 'very_sad', 'neutral', 'neutral', 'happy', 'happy', 'very_happy', 'very_happy']
    """
    if not np.isfinite(td):
        raise PolicyError(f"a TD error must be a finite number, got {td!r}")
    rounded = int(np.sign(td) * np.floor(abs(td) + 0.5))
    return FACES[max(-2, min(2, rounded)) + 2]


def td_error(reward: float, q_sa: float, next_q: Sequence[float] | None, gamma: float) -> float:
    """Eq. 9: ``r(s) + gamma * max_a' Q(s', a') - Q(s, a)``; no bootstrap at the final state
    (``next_q`` None).

    >>> td_error(0.5, 0.2, [0.1, 0.4], 0.9)      # 0.5 + 0.9 * 0.4 - 0.2
    0.66
    """
    bootstrap = 0.0 if next_q is None else gamma * float(max(next_q))
    return round(float(reward) + bootstrap - float(q_sa), 12)


class TdExpressive(Policy):
    """Q-learning of a sequence (paper 003) whose TD error drives movement, gaze and face."""

    kind = "td_expressive"
    state_version = 1
    params = (
        Param("alpha", float, 0.8, "learning rate of Eq. 8 (the paper's 0.8)", minimum=0.0),
        Param("gamma", float, 0.9, "discount of Eq. 8-9 (the paper's 0.9)", minimum=0.0),
        Param("steps", int, 5, "actions per epoch: the states are the steps 0..steps-1", minimum=1),
        Param("epsilon_start", float, 1.0, "exploration rate before the first action", minimum=0.0),
        Param("epsilon_decay", float, 0.95, "epsilon is multiplied by this after each action", minimum=0.0),
        Param("epsilon_min", float, 0.0, "the floor of epsilon", minimum=0.0),
        Param(
            "epsilon_schedule",
            str,
            "linear",
            "exponential: start * decay ** n; linear: start * (1 - n / horizon)",
            choices=("exponential", "linear"),
        ),
        Param("epsilon_horizon", int, 100, "linear schedule: the actions until epsilon is 0", minimum=1),
        Param(
            "frozen",
            bool,
            False,
            "true: greedy choices (ties drawn), and learn changes nothing (a test phase)",
        ),
    )

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        if self.config["epsilon_decay"] > 1.0 or self.config["epsilon_start"] > 1.0:
            raise PolicyError("td_expressive: epsilon_start and epsilon_decay must be at most 1")
        self.actions: tuple[str, ...] = ()
        n = self.config["steps"]
        self.q = np.zeros((n, 0))
        self.td = np.full(n, np.nan)  # the last TD error of each state (NaN: none yet)
        self.n_actions = 0  # actions chosen so far (the epsilon schedule's clock)

    # -- what it is -------------------------------------------------------------------------
    @property
    def epsilon(self) -> float:
        c = self.config
        if c["frozen"]:
            return 0.0
        if c["epsilon_schedule"] == "linear":
            eps = c["epsilon_start"] * max(0.0, 1.0 - self.n_actions / c["epsilon_horizon"])
        else:
            eps = c["epsilon_start"] * c["epsilon_decay"] ** self.n_actions
        return float(max(c["epsilon_min"], eps))

    def expression(self, step: int) -> dict[str, Any]:
        """The movement and gaze the stored TD error of ``step`` calls for (Sec. III-F 1-2)."""
        td = float(self.td[step])
        certain = bool(np.isfinite(td) and td >= 0.0)
        return {
            "td": None if not np.isfinite(td) else round(td, 6),
            "movement": "certain" if certain else "uncertain",
            "gaze": "anticipatory" if certain else "none",
        }

    def greedy(self) -> list[str | None]:
        """The best action of each step, None where several share the best value (nothing learned
        apart there, e.g. an untried row of zeros), to judge what it has learned."""
        out: list[str | None] = []
        for row in self.q if self.actions else []:
            best = np.flatnonzero(row == row.max())
            out.append(self.actions[int(best[0])] if len(best) == 1 else None)
        return out

    # -- the policy interface ---------------------------------------------------------------
    def _step(self, observation: Mapping[str, Any] | None, what: str, final: bool = False) -> int:
        step = (observation or {}).get("step")
        n = self.config["steps"] + (1 if final else 0)  # the final state only comes next
        if not isinstance(step, int) or isinstance(step, bool) or not 0 <= step < n:
            raise PolicyError(f"td_expressive needs {what} 'step', an integer 0..{n - 1}; got {step!r}")
        return step

    def _options(self, options: Sequence[str]) -> None:
        if first_options(self.kind, self.actions, options, "options"):
            self.actions = tuple(options)
            self.q = np.zeros((self.config["steps"], len(options)))

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        step = self._step(observation, "an observation")
        self._options(options)
        row = self.q[step]
        explored = bool(self.rng.random() < self.epsilon)
        if explored:
            index = int(self.rng.integers(len(self.actions)))
        else:
            best = np.flatnonzero(row == row.max())
            index = int(self.rng.choice(best))  # a tie is no knowledge: drawn, frozen or not
        if not self.config["frozen"]:
            self.n_actions += 1
        return Decision(
            option=self.actions[index],
            options=self.actions,
            observation={"step": step},
            values={a: float(v) for a, v in zip(self.actions, row, strict=True)},
            explored=explored,
            info=self.expression(step),
        )

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        """Eq. 8-9 for the decision's (step, ball); returns the TD error and the face of Table I."""
        if not np.isfinite(reward):
            raise PolicyError(f"td_expressive: the reward must be a finite number, got {reward!r}")
        step = self._step(decision.observation, "the decision's")
        if decision.option not in self.actions:
            raise PolicyError(f"td_expressive: {decision.option!r} is not one of {list(self.actions)}")
        a = self.actions.index(decision.option)
        following = None if next_observation is None else self._step(next_observation, "the next", final=True)
        next_q = None if following is None or following == self.config["steps"] else self.q[following]
        td = td_error(
            reward, float(self.q[step, a]), None if next_q is None else list(next_q), self.config["gamma"]
        )
        if self.config["frozen"]:
            return {"td": round(td, 6), "face": face_for(td), "frozen": True}
        self.q[step, a] += self.config["alpha"] * td  # Eq. 8
        self.td[step] = td  # the expression of this state at the next epoch
        return {"td": round(td, 6), "face": face_for(td), "q": round(float(self.q[step, a]), 6)}

    # -- saving -------------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        return {
            "actions": list(self.actions),
            "q": self.q.copy(),
            "td": np.where(np.isfinite(self.td), self.td, 0.0),
            "has_td": np.isfinite(self.td).astype(float),
            "n_actions": self.n_actions,
        }

    def load(self, state: Mapping[str, Any]) -> None:
        n = self.config["steps"]
        actions = tuple(str(a) for a in state.get("actions", ()))
        q = np.asarray(state.get("q", np.zeros((n, len(actions)))), dtype=float).reshape(
            -1, len(actions) or 1
        )
        td, has = (np.asarray(state.get(k, np.zeros(n)), dtype=float) for k in ("td", "has_td"))
        if q.shape != (n, len(actions)) or td.shape != (n,) or has.shape != (n,):
            raise PolicyError(
                f"td_expressive state does not fit {n} steps and {len(actions)} actions (Q {q.shape})"
            )
        self.actions, self.q = actions, q
        self.td = np.where(has > 0, td, np.nan)
        self.n_actions = int(state.get("n_actions", 0))
