"""ERAO: two-layer hierarchical tabular Q-learning over the person's emotion.

From "Emotion-based Robotic Action Optimization System for Human-Robot Collaboration"
(papers/000_a1a9b0566a55517e). The robot reads the person's emotion, one of seven, and chooses
how to hand the next part over. A *high* layer picks the type of adjustment (movement speed,
drop-off distance, reaction time, success rate); one *low* layer per type picks the sub-action
(stop / slow / default speed, ...). Every layer is a Q-table with the emotions as rows and its
options as columns. The person's next emotion is the reward (Eq. 1); each table learns by
Q-learning (Eq. 2) and chooses epsilon-greedily with a decaying epsilon (Eq. 3); the high layer
learns from the low layer's reward, weighted so that no type wins merely by being chosen often
(Eqs. 4-5). Before meeting a person the tables are pre-trained on random emotions, the low
layers first, then the high layer on top of them (:func:`pretrain`)::

    high = EraoLayer(rng, layer="high")
    speed = EraoLayer(rng, layer="low")
    kind = high.act({"emotion": "fear"}, ["movement_speed", "drop_off_distance"])
    how = speed.act({"emotion": "fear"}, ["stop", "slow", "default"])
    r = emotion_reward("neutral")                           # the person calmed down: +R
    speed.learn(how, r, {"emotion": "neutral"})             # Eq. 2
    high.learn(kind, r, {"emotion": "neutral"})             # Eqs. 5, 4, then 2

Where the paper leaves a choice open, this file reads it as follows (and says so at the line):

- Eq. 1: happiness and neutral earn +R, the negative emotions (anger, disgust, fear, sadness)
  -R, surprise 0. The paper aims at "promoting neutral or positive emotional states" and
  measures satisfaction "by increased neutral and happy responses"; surprise is neither. The
  paper's R[s, a] may differ per pair but no values are given: one R per layer.
- Eq. 2: a' is the best action in s' (the paper calls it Q-learning, and the next action is not
  known when the reward arrives); no next emotion means a terminal update (target r).
- Eq. 3: epsilon is the probability of exploring, as the text says. The printed conditions
  (random when epsilon < x) would explore with probability 1 - epsilon, so that a decaying
  epsilon explored more and more; they are read as swapped. The decay is not given: it is
  multiplicative, once per update, down to a floor.
- Eq. 5: alpha is the layer's learning rate (the paper: "alpha represents the learning rate"); the
  counts are this emotion's row before the current choice is counted (the table "from the
  previous training iteration"), and the weight is recomputed at every update; with no choice
  yet in an emotion there is nothing to balance and the weight is 1.
- alpha, gamma, epsilon and R have no values in the paper; the defaults are textbook ones
  (alpha 0.1, gamma 0.9, epsilon from 1 by x0.99 per update down to 0.05, R 1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from hrc.policies.policy import Decision, Param, Policy, PolicyError

# The states, in the paper's order (Sec. V-A): the emotions the recogniser reports.
EMOTIONS: tuple[str, ...] = ("anger", "disgust", "fear", "happiness", "neutral", "sadness", "surprise")
NEGATIVE: frozenset[str] = frozenset({"anger", "disgust", "fear", "sadness"})  # Eq. 1: penalty
PLEASANT: tuple[str, ...] = ("happiness", "neutral")  # Eq. 1: reward ("neutral and happy responses")

# The paper's adjustment types (the high layer's options) and their sub-actions (Sec. IV-A),
# used by :func:`pretrain` for a low layer that has no options yet.
PAPER_ACTIONS: dict[str, tuple[str, ...]] = {
    "movement_speed": ("stop", "slow", "default"),
    "drop_off_distance": ("close", "middle", "far"),
    "reaction_time": ("no_delay", "slight_delay", "heavy_delay"),
    "success_rate": ("correct", "incorrect"),
}


def emotion_reward(emotion: str, r: float = 1.0) -> float:
    """Eq. 1: the reward of an action from the emotion the person shows after it.

    >>> emotion_reward("happiness"), emotion_reward("surprise"), emotion_reward("fear", r=2.0)
    (1.0, 0.0, -2.0)
    """
    if emotion not in EMOTIONS:
        raise PolicyError(f"unknown emotion {emotion!r}; expected one of: {', '.join(EMOTIONS)}")
    if emotion in PLEASANT:
        return float(r)  # Eq. 1: +R, a preferred action
    if emotion in NEGATIVE:
        return -float(r)  # Eq. 1: -R, an unpreferred action
    return 0.0  # Eq. 1: 0, neutral outcome (surprise is neither pleasant nor negative)


class EraoLayer(Policy):
    """One layer of ERAO: a 7 x N Q-table over the person's emotion, epsilon-greedy with decay.

    The observation is ``{"emotion": one of EMOTIONS}``; the options are the branch names of the
    ``choose`` node, fixed by the first :meth:`act`. ``layer: high`` turns the reward it is given
    (the low layer's, Eq. 1) into its own by Eqs. 4-5 before the Q update; ``layer: low`` learns
    from the reward as given.
    """

    kind = "erao"
    params = (
        Param(
            "layer",
            str,
            "low",
            "'high' picks the adjustment type and learns from the low layer's reward weighted by "
            "Eqs. 4-5; 'low' picks the sub-action and learns from the reward as given",
            choices=("high", "low"),
        ),
        Param("alpha", float, 0.1, "learning rate of Eq. 2, also the alpha of Eq. 5's weight", minimum=0.0),
        Param("gamma", float, 0.9, "discount of Eq. 2 on the next emotion's best value", minimum=0.0),
        Param("epsilon_start", float, 1.0, "Eq. 3: the chance of a random option at first", minimum=0.0),
        Param("epsilon_decay", float, 0.99, "Eq. 3: epsilon is multiplied by this per update", minimum=0.0),
        Param("epsilon_min", float, 0.05, "Eq. 3: epsilon never decays below this", minimum=0.0),
        Param("reward", float, 1.0, "R of Eq. 1: +R pleasant next emotion, -R negative one", minimum=0.0),
    )

    options: tuple[str, ...]  # the columns, fixed by the first act (or load)
    q: NDArray[np.float64]  # Q[s, a] of Eq. 2: rows EMOTIONS, columns options
    choices: NDArray[np.int64]  # choices[s, a] of Eq. 5: updates per pair

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        c = self.config
        for name in ("alpha", "gamma", "epsilon_start", "epsilon_decay", "epsilon_min"):
            if c[name] > 1:
                raise PolicyError(
                    f"parameter '{name}' of policy kind 'erao': expected a value <= 1, got {c[name]}"
                )
        if c["epsilon_min"] > c["epsilon_start"]:
            raise PolicyError(
                f"parameter 'epsilon_min' of policy kind 'erao': {c['epsilon_min']} is above "
                f"epsilon_start {c['epsilon_start']}; epsilon only decays"
            )
        self._empty()
        self.steps = 0  # updates so far: the clock of Eq. 3's decay

    @property
    def epsilon(self) -> float:
        """Eq. 3's epsilon now: epsilon_start * decay^steps, never below epsilon_min."""
        c = self.config
        return max(c["epsilon_min"], c["epsilon_start"] * c["epsilon_decay"] ** self.steps)

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        s = _emotion_index(observation, "the observation")
        self._table(options)
        row = self.q[s]
        epsilon = self.epsilon
        x = self.rng.random()  # Eq. 3: x ~ U(0, 1)
        explored = bool(x < epsilon)  # Eq. 3: explore with probability epsilon (the text; see the module doc)
        if explored:
            a = int(self.rng.integers(len(self.options)))  # Eq. 3: random(A)
        else:
            best = np.flatnonzero(row == row.max())  # Eq. 3: argmax Q[s, A] ...
            a = int(self.rng.choice(best))  # ... with ties broken at random
        return Decision(
            option=self.options[a],
            options=self.options,
            observation=dict(observation),
            values={o: float(v) for o, v in zip(self.options, row, strict=True)},
            explored=explored,
            info={"epsilon": epsilon, "layer": self.config["layer"]},
        )

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        if not self.options:
            raise PolicyError("erao layer asked to learn before it chose anything (no Q-table yet)")
        if tuple(decision.options) != self.options:
            raise PolicyError(
                f"decision among {list(decision.options)}, but this layer chooses among {list(self.options)}"
            )
        if decision.option not in self.options:
            raise PolicyError(f"decision chose {decision.option!r}, not one of {list(self.options)}")
        if not isinstance(reward, int | float | np.number) or not math.isfinite(reward):
            raise PolicyError(f"reward must be a finite number, got {reward!r}")
        s = _emotion_index(decision.observation, "the decision's observation")
        a = self.options.index(decision.option)
        nxt = None if next_observation is None else next_observation.get("emotion")
        alpha, gamma = self.config["alpha"], self.config["gamma"]
        r = float(reward)
        out: dict[str, Any] = {}

        if self.config["layer"] == "high":
            counts = self.choices[s]  # Eq. 5: counts from the previous iterations, this emotion's row
            share = counts[a] / counts.sum() if counts.sum() > 0 else 0.0  # nothing to balance yet: w = 1
            w = 1.0 - alpha * share  # Eq. 5: w[s, a] = 1 - alpha * choices[s, a] / sum_a choices[s, a]
            r = r * w  # Eq. 4: R_high = R_lower * w[s, a]
            out["weight"] = float(w)

        if nxt is None:
            future = 0.0  # Eq. 2, terminal: no next emotion, nothing to bootstrap from
        else:
            s_next = _emotion_index({"emotion": nxt}, "the next observation")
            future = gamma * self.q[s_next].max()  # Eq. 2: gamma Q[s', a'] with a' = argmax_a Q[s', a]
        td_error = r + future - self.q[s, a]  # Eq. 2: r + gamma Q[s', a'] - Q[s, a]
        self.q[s, a] += alpha * td_error  # Eq. 2: Q[s, a] += alpha (...)
        self.choices[s, a] += 1  # Eq. 5: the count the next iteration's weight uses
        self.steps += 1  # Eq. 3: epsilon decays once per update

        return {"td_error": float(td_error), "reward": r, **out}

    def state(self) -> dict[str, Any]:
        options, q, choices = list(self.options), self.q.copy(), self.choices.copy()
        return {
            "layer": self.config["layer"],
            "emotions": list(EMOTIONS),
            "options": options,
            "q": q,
            "choices": choices,
            "steps": self.steps,
            "epsilon": self.epsilon,  # for reading only; load() recomputes it from steps
        }

    def load(self, state: Mapping[str, Any]) -> None:
        missing = [k for k in ("layer", "options", "q", "choices", "steps") if k not in state]
        if missing:
            raise PolicyError(f"erao state lacks {', '.join(missing)}")
        if state["layer"] != self.config["layer"]:
            raise PolicyError(
                f"erao state is of a '{state['layer']}' layer, this is a '{self.config['layer']}' layer"
            )
        if list(state.get("emotions", EMOTIONS)) != list(EMOTIONS):
            raise PolicyError(f"erao state has emotions {list(state['emotions'])}, expected {list(EMOTIONS)}")
        options = tuple(state["options"])
        if not all(isinstance(o, str) for o in options) or len(set(options)) != len(options):
            raise PolicyError(f"erao state's options must be distinct names, got {list(options)}")
        if self.options and options != self.options:
            raise PolicyError(
                f"erao state is for options {list(options)}, "
                f"but this layer chooses among {list(self.options)}"
            )
        shape = (len(EMOTIONS), len(options))
        q, choices = np.asarray(state["q"], dtype=float), np.asarray(state["choices"])
        for name, array in (("q", q), ("choices", choices)):
            if array.shape != shape:
                raise PolicyError(
                    f"erao state's '{name}' has shape {array.shape}, expected {shape} (emotions x options)"
                )
        if not np.all(np.isfinite(q)):
            raise PolicyError("erao state's 'q' has values that are not finite")
        if not np.all(choices >= 0) or not np.all(choices == np.round(choices)):
            raise PolicyError("erao state's 'choices' must be counts (whole numbers >= 0)")
        steps = state["steps"]
        if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 0:
            raise PolicyError(f"erao state's 'steps' must be a whole number >= 0, got {steps!r}")
        if options:
            self.options, self.q, self.choices = options, q.copy(), choices.astype(np.int64)
        else:
            self._empty()
        self.steps = int(steps)

    def _empty(self) -> None:
        """No options yet: the table has no columns until the first act (or load) fixes them."""
        self.options = ()
        self.q = np.zeros((len(EMOTIONS), 0))
        self.choices = np.zeros((len(EMOTIONS), 0), np.int64)

    def _table(self, options: Sequence[str]) -> None:
        """Create the Q-table for the first options; afterwards, insist on the same options."""
        options = tuple(options)
        if not self.options:
            if not options or len(set(options)) != len(options):
                raise PolicyError(f"erao layer needs distinct options to choose among, got {list(options)}")
            self.options = options
            self.q = np.zeros((len(EMOTIONS), len(options)))  # zeroed Q-values until learned
            self.choices = np.zeros((len(EMOTIONS), len(options)), dtype=np.int64)
        elif options != self.options:
            raise PolicyError(
                f"erao layer was created for options {list(self.options)}, now asked to choose among "
                f"{list(options)}; a layer's options cannot change"
            )


def _emotion_index(observation: Mapping[str, Any] | None, where: str) -> int:
    """The row of the observation's emotion (the state s)."""
    emotion = None if observation is None else observation.get("emotion")
    if emotion not in EMOTIONS:
        raise PolicyError(
            f"{where} has emotion {emotion!r}; "
            f"an erao layer needs 'emotion' to be one of: {', '.join(EMOTIONS)}"
        )
    return EMOTIONS.index(emotion)


def pretrain(
    low_layers: Mapping[str, EraoLayer],
    high: EraoLayer,
    episodes: int,
    rng: np.random.Generator,
    preferences: Mapping[str, Mapping[str, str]] | None = None,
    *,
    options: Mapping[str, Sequence[str]] | None = None,
    steps_per_episode: int = 1,
) -> dict[str, list[float]]:
    """The paper's pre-training on random emotions: the low layers first, then the high layer.

    "A brief simulated run using randomly selected emotions to establish a baseline for
    action-reward associations" (Sec. V-B). Each episode starts from an emotion drawn uniformly
    from EMOTIONS and lasts ``steps_per_episode`` handovers (default 1: one emotion, one choice,
    one reward). In a handover the layer chooses (Eq. 3), the simulated person answers with a
    next emotion, the reward is Eq. 1 of that emotion (with the acting low layer's R), the layer
    learns with it as s' (Eq. 2) and the next handover starts from it.

    The person's next emotion: with no ``preferences`` it is drawn uniformly from EMOTIONS,
    whatever the robot did (the paper's random emotions). ``preferences`` maps a layer ("high",
    or a key of ``low_layers``) to {emotion: the option the person prefers then}; a choice that
    meets every preference stated for the current emotion (at least one) is answered with
    happiness or neutral (at random), any other with a uniformly random emotion.

    Phase 1 trains each low layer in turn for ``episodes`` episodes (the high layer is not
    consulted). Phase 2 trains the high layer for ``episodes`` episodes: its choice names the low
    layer, which chooses as trained (Eq. 3 at its decayed epsilon) without learning; the high layer
    learns from that low reward through Eqs. 4-5. Low layers without options take them from
    ``options`` or PAPER_ACTIONS.

    Returns per phase the average reward of each episode ("low": averaged over the low layers,
    "high": the weighted reward of Eq. 4 the high layer learned from) and the running mean of
    those over the episodes so far ("low_running", "high_running"), the reading of Fig. 5 whose
    first values "fluctuate near extreme values" before they settle.
    """
    if not low_layers:
        raise PolicyError("pretrain needs at least one low layer")
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise PolicyError(f"episodes must be a whole number >= 1, got {episodes!r}")
    if isinstance(steps_per_episode, bool) or not isinstance(steps_per_episode, int) or steps_per_episode < 1:
        raise PolicyError(f"steps_per_episode must be a whole number >= 1, got {steps_per_episode!r}")
    if high.config["layer"] != "high":
        raise PolicyError("pretrain's 'high' layer must be declared with layer: high")
    for name, layer in low_layers.items():
        if name == "high" or layer.config["layer"] != "low":
            raise PolicyError(f"low layer {name!r} must be declared with layer: low and not be named 'high'")
    low_options = {name: _pretrain_options(name, layer, options) for name, layer in low_layers.items()}
    preferences = _check_preferences(preferences or {}, list(low_layers), low_options)

    # Phase 1 (Fig. 5a): each low layer on random emotions.
    low_curves = []
    for name, layer in low_layers.items():
        curve = []
        for _ in range(episodes):
            emotion, total = EMOTIONS[rng.integers(len(EMOTIONS))], 0.0
            for _ in range(steps_per_episode):
                d = layer.act({"emotion": emotion}, low_options[name])  # Eq. 3
                nxt = _next_emotion(emotion, {name: d.option}, preferences, rng)
                r = emotion_reward(nxt, r=layer.config["reward"])  # Eq. 1
                total += layer.learn(d, r, {"emotion": nxt})["reward"]  # Eq. 2
                emotion = nxt
            curve.append(total / steps_per_episode)
        low_curves.append(curve)

    # Phase 2 (Fig. 5b): the high layer over the trained low layers.
    high_curve = []
    for _ in range(episodes):
        emotion, total = EMOTIONS[rng.integers(len(EMOTIONS))], 0.0
        for _ in range(steps_per_episode):
            kind = high.act({"emotion": emotion}, list(low_layers))  # Eq. 3, high layer
            low = low_layers[kind.option]
            how = low.act({"emotion": emotion}, low_options[kind.option])  # Eq. 3, trained low layer
            nxt = _next_emotion(emotion, {"high": kind.option, kind.option: how.option}, preferences, rng)
            r = emotion_reward(nxt, r=low.config["reward"])  # Eq. 1: the low layer's reward
            total += high.learn(kind, r, {"emotion": nxt})["reward"]  # Eqs. 5, 4, 2
            emotion = nxt
        high_curve.append(total / steps_per_episode)

    low_curve = np.mean(low_curves, axis=0)
    return {
        "low": low_curve.tolist(),
        "high": high_curve,
        "low_running": _running_mean(low_curve),
        "high_running": _running_mean(high_curve),
    }


def _next_emotion(
    emotion: str,
    chosen: Mapping[str, str],
    preferences: Mapping[str, Mapping[str, str]],
    rng: np.random.Generator,
) -> str:
    """The simulated person's answer to the robot's choices ``chosen`` (layer -> option); see pretrain."""
    wanted = {layer: preferences[layer][emotion] for layer in chosen if emotion in preferences.get(layer, {})}
    if wanted and all(chosen[layer] == option for layer, option in wanted.items()):
        return PLEASANT[rng.integers(len(PLEASANT))]
    return EMOTIONS[rng.integers(len(EMOTIONS))]


def _pretrain_options(
    name: str, layer: EraoLayer, options: Mapping[str, Sequence[str]] | None
) -> tuple[str, ...]:
    if options is not None and name in options:
        return tuple(options[name])
    if layer.options:
        return layer.options
    if name in PAPER_ACTIONS:
        return PAPER_ACTIONS[name]
    raise PolicyError(f"low layer {name!r} has no options yet; pass options={{{name!r}: [...]}}")


def _check_preferences(
    preferences: Mapping[str, Mapping[str, str]],
    types: list[str],
    low_options: Mapping[str, Sequence[str]],
) -> Mapping[str, Mapping[str, str]]:
    choices = {"high": types, **low_options}
    for layer, table in preferences.items():
        if layer not in choices:
            raise PolicyError(f"preferences name layer {layer!r}; expected 'high' or one of {types}")
        for emotion, option in table.items():
            if emotion not in EMOTIONS:
                raise PolicyError(f"preferences[{layer!r}] names unknown emotion {emotion!r}")
            if option not in choices[layer]:
                raise PolicyError(
                    f"preferences[{layer!r}][{emotion!r}] = {option!r} is not one of {list(choices[layer])}"
                )
    return preferences


def _running_mean(values: Sequence[float]) -> list[float]:
    array = np.asarray(values, dtype=float)
    return list((np.cumsum(array) / np.arange(1, len(array) + 1)).tolist())
