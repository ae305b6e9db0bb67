"""eIRL: deviation handling learned from the user's choices and their like / dislike.

From "Towards Learning to Handle Deviations Using User Preferences in a Human Robot
Collaboration Scenario" (papers/002_9cd9c11dc33ea7a3), Fig. 3. The task's optimal sequence
(Q*, pi*) is known. When a step fails with a deviation, the robot proposes the handling actions
that are feasible now; the deviation Q-vector of this (state, step) pair and deviation holds one
value per handling action. A vector of zeros means the robot does not know: the user chooses
(line 15); otherwise the robot takes the action of highest value (line 17). After the handling,
the user likes or dislikes it and the vector is updated with alpha = 1, gamma = 0: the liked
action gets r_max and every other 0; a dislike sets them all to 0, so the next time the user is
asked again and can teach a different action::

    handler = DeviationQ()
    seen = {"state": ["base"], "step": "heater", "deviation": "grasp_missed"}
    d = handler.act(seen, ["retry", "pick_place tray", "giveup"])
    d.ask                                          # True: a new vector, all zeros (lines 11-15)
    d = handler.told(d, "pick_place tray")         # the user's card (line 15)
    handler.learn(d, handler.feedback_reward(True))    # liked: lines 19-28
    handler.act(seen, ["retry", "pick_place tray", "giveup"]).option   # 'pick_place tray' (line 17)

The recover node (``orchestrator/hri/recovery.py``) proposes, executes, asks and observes;
this file holds only the algorithm's values. Q* is kept as the value of each (state, step) pair
on the optimal sequence, associated with its deviation vectors (line 13) and never changed by
them (the paper: "the original optimal policy should not be directly affected").

:class:`ExploreHandling` is the baseline of the paper's Fig. 6a: it never asks; it tries the
proposed actions in turn, one per occurrence of the deviation, until the user likes one.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from hrc.policies.policy import Decision, Param, Policy, PolicyError


def deviation_key(observation: Mapping[str, Any]) -> tuple[str, str]:
    """(the (state, step) pair's key, the deviation) of an observation.

    ``state`` lists the steps done (the known state s_t), ``step`` is the optimal action a_ti that
    failed, ``deviation`` the failure (the skills' reason: unreachable, object_missing, ...).

    >>> deviation_key({"state": ["base", "tray"], "step": "heater", "deviation": "unreachable"})
    ('base+tray|heater', 'unreachable')
    """
    try:
        state, step, deviation = observation["state"], observation["step"], observation["deviation"]
    except (KeyError, TypeError):
        raise PolicyError(
            f"a deviation observation needs 'state', 'step' and 'deviation', got {observation!r}"
        ) from None
    if not isinstance(state, list | tuple) or not all(isinstance(s, str) for s in state):
        raise PolicyError(f"a deviation observation's 'state' must be a list of step names, got {state!r}")
    if not isinstance(step, str) or not isinstance(deviation, str):
        raise PolicyError(f"'step' and 'deviation' must be names, got {step!r} and {deviation!r}")
    return "+".join(state) + "|" + step, deviation


class DeviationQ(Policy):
    """eIRL (Fig. 3): a deviation Q-vector per (state, step) pair and deviation, taught by the user."""

    kind = "eirl"
    params = (
        Param("r_max", float, 1.0, "line 24: the reward of a liked handling", minimum=0.0),
        Param("alpha", float, 1.0, "line 21: the learning rate (the paper: 1)", minimum=0.0),
        Param("gamma", float, 0.0, "line 21: the discount of the next known state's value (the paper: 0)"),
    )
    #: The user chooses when the vector holds only zeros (line 14): the recover node asks then.
    asks = True

    def __init__(self, rng: Any = None, **config: Any):
        super().__init__(rng, **config)
        if self.config["r_max"] <= 0.0:
            raise PolicyError("parameter 'r_max' of policy kind 'eirl' must be > 0 (line 23: r_max in R+)")
        self.vectors: dict[str, dict[str, dict[str, float]]] = {}  # pair -> deviation -> action -> Q
        self.q_star: dict[str, float] = {}  # pair -> Q*_{t,i}: the optimal action's value, unchanged

    # -- lines 10-17 ---------------------------------------------------------------------------
    def vector(self, observation: Mapping[str, Any], options: Sequence[str]) -> dict[str, float]:
        """The deviation Q-vector of the observation, created with zeros if new (lines 11-13),
        with a 0 entry added for a proposed action it has not seen."""
        pair, deviation = deviation_key(observation)
        if not options or len(set(options)) != len(options):
            raise PolicyError(f"a deviation needs distinct handling actions to choose among, got {options!r}")
        if pair not in self.q_star:
            self.q_star[pair] = self.config["r_max"]  # line 1: the optimal step's value, known
        vectors = self.vectors.setdefault(pair, {})  # line 13: Q*_{t,i} ~ its deviation vectors
        vector = vectors.setdefault(deviation, {})  # line 12: a new vector ...
        for option in options:
            vector.setdefault(option, 0.0)  # ... with Q^Delta_{ti,j} = 0
        return vector

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        vector = self.vector(observation, options)
        values = {o: vector[o] for o in options}  # only the actions feasible now can be taken
        best = max(values.values())
        if best == 0.0:  # line 14: the vector holds the initial values: the user shall select (line 15)
            return Decision(options[0], tuple(options), dict(observation), values, info={"ask": True})
        choice = next(o for o in options if values[o] == best)  # line 17: argmax (first on ties)
        return Decision(choice, tuple(options), dict(observation), values, info={"ask": False})

    def told(self, decision: Decision, option: str) -> Decision:
        """The decision with the option the user selected (line 15)."""
        if option not in decision.options:
            raise PolicyError(f"the user chose {option!r}, not one of {list(decision.options)}")
        info = {**decision.info, "ask": True, "chosen_by": "participant"}
        return Decision(option, decision.options, decision.observation, decision.values, False, info)

    # -- lines 19-28 ---------------------------------------------------------------------------
    def feedback_reward(self, liked: bool) -> float:
        """Lines 23-26: r_max when the user likes the handling, 0 when they dislike it."""
        return self.config["r_max"] if liked else 0.0

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        if not isinstance(reward, int | float) or isinstance(reward, bool) or not math.isfinite(reward):
            raise PolicyError(f"reward must be a finite number, got {reward!r}")
        vector = self.vector(decision.observation, decision.options)
        if decision.option not in vector:
            raise PolicyError(f"decision chose {decision.option!r}, not a handling action of this deviation")
        alpha, gamma = self.config["alpha"], self.config["gamma"]
        future = 0.0
        if gamma and next_observation is not None and "state" in next_observation:
            # line 21: gamma max_l Q_{t+1,l}: the optimal value of the known state reached
            future = self.q_star.get(
                "+".join(next_observation["state"]) + "|" + next_observation["step"], 0.0
            )
        for action in vector:  # line 20: every entry of the vector
            r = float(reward) if action == decision.option else 0.0  # lines 22-28: r_{t,j}
            vector[action] += alpha * (r + gamma * future - vector[action])  # line 21
        return {"vector": dict(vector), "liked": reward > 0.0}

    # -- persistence ---------------------------------------------------------------------------
    def state(self) -> dict[str, Any]:
        return {"vectors": self.vectors, "q_star": self.q_star}

    def load(self, state: Mapping[str, Any]) -> None:
        vectors, q_star = state.get("vectors"), state.get("q_star")
        if not isinstance(vectors, Mapping) or not isinstance(q_star, Mapping):
            raise PolicyError("eirl state needs 'vectors' and 'q_star' mappings")
        clean: dict[str, dict[str, dict[str, float]]] = {}
        for pair, by_deviation in vectors.items():
            if not isinstance(by_deviation, Mapping):
                raise PolicyError(f"eirl state: the vectors of {pair!r} must be a mapping")
            clean[str(pair)] = {}
            for deviation, vector in by_deviation.items():
                if not isinstance(vector, Mapping) or not all(
                    isinstance(v, int | float) and math.isfinite(v) for v in vector.values()
                ):
                    raise PolicyError(
                        f"eirl state: vector {pair!r}/{deviation!r} must map actions to numbers"
                    )
                clean[str(pair)][str(deviation)] = {str(a): float(v) for a, v in vector.items()}
        if not all(isinstance(v, int | float) and math.isfinite(v) for v in q_star.values()):
            raise PolicyError("eirl state: 'q_star' must map pairs to numbers")
        self.vectors, self.q_star = clean, {str(k): float(v) for k, v in q_star.items()}

    def learned(self) -> dict[str, dict[str, str | None]]:
        """Per (state, step) pair and deviation, the action of highest value (None: not taught)."""
        out: dict[str, dict[str, str | None]] = {}
        for pair, by_deviation in self.vectors.items():
            for deviation, vector in by_deviation.items():
                best = max(vector.values(), default=0.0)
                out.setdefault(pair, {})[deviation] = (
                    next(a for a, v in vector.items() if v == best) if best > 0.0 else None
                )
        return out


class ExploreHandling(DeviationQ):
    """The baseline of Fig. 6a: no questions. As a learner without the user's guidance must, it
    tries every proposed handling action once, in turn, one per occurrence of the deviation (an
    action that fails counts as tried); then it keeps the best one the user liked."""

    kind = "eirl_explore"
    asks = False

    def __init__(self, rng: Any = None, **config: Any):
        super().__init__(rng, **config)
        self.tried: dict[str, dict[str, list[str]]] = {}  # pair -> deviation -> actions tried

    def _tried(self, observation: Mapping[str, Any]) -> list[str]:
        pair, deviation = deviation_key(observation)
        return self.tried.setdefault(pair, {}).setdefault(deviation, [])

    def untried(self, observation: Mapping[str, Any], options: Sequence[str]) -> list[str]:
        """The proposed actions not tried yet for this deviation."""
        tried = self._tried(observation)
        return [o for o in options if o not in tried]

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        vector = self.vector(observation, options)
        values = {o: vector[o] for o in options}
        untried = self.untried(observation, options)
        if untried:  # exploring: the next one in turn
            return Decision(untried[0], tuple(options), dict(observation), values, True, {"ask": False})
        best = max(values.values())
        choice = next(o for o in options if values[o] == best)  # all tried: the best liked (or first)
        return Decision(choice, tuple(options), dict(observation), values, False, {"ask": False})

    def failed(self, decision: Decision) -> None:
        """The handling action did not reach its expected state: it counts as tried."""
        tried = self._tried(decision.observation)
        if decision.option not in tried:
            tried.append(decision.option)

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        vector = self.vector(decision.observation, decision.options)
        before = dict(vector)
        out = super().learn(decision, reward, next_observation)
        if not out["liked"]:  # a dislike of one action must not erase what another earned
            vector.update({a: v for a, v in before.items() if a != decision.option})
        self.failed(decision)  # tried
        out["vector"] = dict(vector)
        return out

    def state(self) -> dict[str, Any]:
        return {**super().state(), "tried": self.tried}

    def load(self, state: Mapping[str, Any]) -> None:
        super().load(state)
        tried = state.get("tried", {})
        if not isinstance(tried, Mapping):
            raise PolicyError("eirl_explore state: 'tried' must be a mapping")
        self.tried = {
            str(p): {str(d): [str(a) for a in done] for d, done in by.items()} for p, by in tried.items()
        }
