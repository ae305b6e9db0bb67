"""ERAO: two-layer hierarchical tabular Q-learning over the person's emotion.

From "Emotion-based Robotic Action Optimization System for Human-Robot Collaboration"
(papers/000_a1a9b0566a55517e). The robot reads the person's emotion, one of seven, and chooses
how to hand the next part over. A *high* layer picks the type of adjustment (movement speed,
drop-off distance, reaction time, success rate); one *low* layer per type picks the sub-action
(stop / slow / default speed, ...). Every layer is a Q-table with the emotions as rows and its
options as columns. The outcome of an action — reward, neutral or penalty — and a per-pair
magnitude R[s, a] make the reward (Eq. 1); each table learns by Q-learning (Eq. 2) and chooses
epsilon-greedily with a decaying epsilon (Eq. 3); the high layer learns from the low layer's
reward, weighted so that no type wins merely by being chosen often (Eqs. 4-5). Before meeting a
person the tables are pre-trained on random emotions against a designer's declared prior, the
low layers first, then the high layer on top of them (:func:`pretrain`)::

    high = EraoLayer(rng, layer="high")
    speed = EraoLayer(rng, layer="low", prior={"fear": "stop"})
    kind = high.act({"emotion": "fear"}, ["movement_speed", "drop_off_distance"])
    how = speed.act({"emotion": "fear"}, ["stop", "slow", "default"])
    case = OUTCOME["neutral"]                               # Eq. 1's case: 0, neutral
    speed.learn(how, case, {"emotion": "neutral"})          # Eq. 1 (x R[s, a]), Eq. 2
    high.learn(kind, case, {"emotion": "neutral"})          # Eqs. 1, 5, 4, then 2

Where the paper leaves a choice open, this file reads it as follows:

- Eq. 1, the outcome. "R_t = +R[s,a] Reward, 0 Neutral, -R[s,a] Penalty". The case comes from
  the emotion the person shows after the action, through :data:`OUTCOME` (the shipped tree's
  ``reward`` table is the same mapping, so a tree can declare another): happiness is the
  Reward case; neutral is Eq. 1's literal "0 Neutral" case — the paper aims at "promoting
  neutral or positive emotional states" and measures success "by increased neutral and happy
  responses", so neutral must not be penalised, but only happiness is the positive state the
  robot is rewarded for; anger, disgust, fear and sadness ("particularly negative ones") are the
  Penalty case; surprise is a Penalty too: it is not among the "neutral and happy responses" the
  paper counts as satisfaction, and after a robot action it says the action was not the one the
  person expected (with surprise = 0 a person who feels a wrong part as surprise costs nothing,
  and ERAO learns to hand them wrong parts).
- Eq. 1, the magnitude. "R[s,a] is a reward value for a state and action pair [s, a]": a table
  per layer, ``reward_table: {emotion: {option: R}}``, every pair not named worth ``reward``
  (R = 1: the paper gives no values). :meth:`EraoLayer.learn` takes the case (+1, 0, -1, or
  any multiplier) and returns ``case * R[s, a]``.
- Eq. 1 in pre-training. "Positive when the system is rewarded for a preferred action and
  negative when penalized for an unpreferred one": which action is preferred in which state is
  the designer's ``prior: {emotion: option}`` of each low layer (declared in the tree file, not
  read from any person); in an emotion with a declared preference the preferred option is the
  Reward case and every other option the Penalty case; an emotion with none is the Neutral case.
- Eq. 2: a' is the best action in s' (the paper calls it Q-learning, and the next action is not
  known when the reward arrives); no next emotion means a terminal update (target r).
- Eq. 3: epsilon is the probability of exploring, as the text says ("epsilon value
  representing the probability of exploring other actions"). The printed conditions (random
  when epsilon < x) would explore with probability 1 - epsilon, so that a decaying epsilon
  explored more and more; they are read as swapped. "Decaying" is not specified: here epsilon
  decays per visit of the state, epsilon(s) = max(epsilon_min, epsilon_start *
  epsilon_decay^n(s)), n(s) the updates made in state s since the current phase began — a state
  the person rarely shows is still explored when it comes. Pre-training and personalisation are
  two phases, each with its own schedule: :func:`pretrain` runs on the layers' schedule (the
  caller builds them with the pre-training one) and ends with :meth:`EraoLayer.new_phase`, so
  that the personalisation phase starts at its own epsilon_start.
- Eq. 4: R_lower is the reward of Eq. 1 the low layer's sub-action earned. A tree's ``reward``
  node hands the same case to both layers; the high layer turns it into ``case * R[s, type]``
  from its own table. The two agree (R_high = R_lower * w, literally) when the high layer's R for
  the pair equals the low layer's for the chosen sub-action — true for the shipped tree, where
  R = 1 everywhere.
- Eq. 5: alpha is the layer's learning rate (the paper: "alpha represents the learning rate"); the
  counts are this emotion's row before the current choice is counted (the table "from the
  previous training iteration"), and the weight is recomputed at every update; with no choice
  yet in an emotion there is nothing to balance and the weight is 1.
- alpha, gamma, epsilon and R have no values in the paper for its own learner: alpha 0.1 and
  gamma 0.9 (the defaults here) are textbook values. The only values the paper names are in its
  related work (Sec. II-B): Švaco et al.'s robot Q-learning "achieved optimal performance with a
  learning rate of 0.4 and a discount factor of 0.6"; the shipped birdhouse tree declares those.
  The personalisation schedule (the defaults here) starts at epsilon 0.3, decays by
  x0.95 per visit and keeps a floor of 0.05 (about 14 visits of a state halve it, i.e. a few
  minutes of assembly in a state the person shows often).
- ``frozen: true`` is the test phase: greedy choices (Eq. 3 with epsilon 0), no update.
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
#: The paper's negative emotions ("particularly negative ones", Sec. V-A): what the experiments count.
NEGATIVE: frozenset[str] = frozenset({"anger", "disgust", "fear", "sadness"})
#: Eq. 1's case of each next emotion: +1 Reward, 0 Neutral, -1 Penalty (see the module doc).
OUTCOME: dict[str, int] = {
    "anger": -1,
    "disgust": -1,
    "fear": -1,
    "happiness": 1,
    "neutral": 0,
    "sadness": -1,
    "surprise": -1,
}

#: The readings of what pre-training's "randomly generated emotions" reward (:func:`pretrain`).
PRETRAIN_REWARDS: tuple[str, ...] = ("prior", "random_emotion")

# The paper's adjustment types (the high layer's options) and their sub-actions (Sec. IV-A),
# used by :func:`pretrain` for a low layer that has no options yet.
PAPER_ACTIONS: dict[str, tuple[str, ...]] = {
    "movement_speed": ("stop", "slow", "default"),
    "drop_off_distance": ("close", "middle", "far"),
    "reaction_time": ("no_delay", "slight_delay", "heavy_delay"),
    "success_rate": ("correct", "incorrect"),
}


def emotion_reward(emotion: str, r: float = 1.0, outcome: Mapping[str, float] = OUTCOME) -> float:
    """Eq. 1 for a next emotion and a magnitude R[s, a] = ``r``: the case of ``outcome`` times R.

    >>> emotion_reward("happiness"), emotion_reward("neutral"), emotion_reward("surprise", r=2.0)
    (1.0, 0.0, -2.0)
    """
    if emotion not in EMOTIONS:
        raise PolicyError(f"unknown emotion {emotion!r}; expected one of: {', '.join(EMOTIONS)}")
    return float(outcome[emotion]) * float(r)  # Eq. 1: +R Reward, 0 Neutral, -R Penalty


def prior_case(prior: Mapping[str, str], emotion: str, option: str) -> int:
    """Eq. 1's case in pre-training: +1 for the preferred option, -1 for another, 0 when the
    designer's ``prior`` prefers nothing in ``emotion``.

    >>> prior_case({"fear": "stop"}, "fear", "stop"), prior_case({"fear": "stop"}, "fear", "slow")
    (1, -1)
    >>> prior_case({"fear": "stop"}, "anger", "slow")
    0
    """
    if emotion not in prior:
        return 0  # Eq. 1: Neutral
    return 1 if prior[emotion] == option else -1  # Eq. 1: Reward / Penalty


class EraoLayer(Policy):
    """One layer of ERAO: a 7 x N Q-table over the person's emotion, epsilon-greedy with decay.

    The observation is ``{"emotion": one of EMOTIONS}``; the options are the branch names of the
    ``choose`` node, fixed by the first :meth:`act`. The reward given to :meth:`learn` is Eq. 1's
    case (+1, 0, -1); the layer multiplies it by R[s, a]. ``layer: high`` then weights it by
    Eqs. 4-5 before the Q update; ``layer: low`` learns from it as it is.
    """

    kind = "erao"
    state_version = 2  # 2: per-state visit counts (Eq. 3's per-visit decay)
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
        Param(
            "epsilon_start",
            float,
            0.3,
            "Eq. 3: the chance of a random option at a state's first visit",
            minimum=0.0,
        ),
        Param(
            "epsilon_decay",
            float,
            0.95,
            "Eq. 3: epsilon(s) is multiplied by this per visit of s",
            minimum=0.0,
        ),
        Param("epsilon_min", float, 0.05, "Eq. 3: epsilon never decays below this", minimum=0.0),
        Param(
            "reward",
            float,
            1.0,
            "R of Eq. 1 for every (emotion, option) pair reward_table does not name",
            minimum=0.0,
        ),
        Param(
            "reward_table",
            dict,
            {},
            "Eq. 1's R[s, a]: {emotion: {option: R}}; pairs not named are worth 'reward'",
        ),
        Param(
            "prior",
            dict,
            {},
            "the designer's preferred option per emotion, {emotion: option}: pre-training's Eq. 1 case",
        ),
        Param("frozen", bool, False, "the test phase: greedy choices (epsilon 0) and no update"),
    )

    options: tuple[str, ...]  # the columns, fixed by the first act (or load)
    q: NDArray[np.float64]  # Q[s, a] of Eq. 2: rows EMOTIONS, columns options
    choices: NDArray[np.int64]  # choices[s, a] of Eq. 5: updates per pair
    visits: NDArray[np.int64]  # n(s) of Eq. 3: updates per state in the current phase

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
        self.prior: dict[str, str] = _check_prior(c["prior"])
        self.reward_table: dict[str, dict[str, float]] = _check_reward_table(c["reward_table"])
        self._empty()
        self.steps = 0  # updates so far, over every phase
        self.visits = np.zeros(len(EMOTIONS), dtype=np.int64)

    def epsilon(self, emotion: str) -> float:
        """Eq. 3's epsilon in ``emotion`` now: epsilon_start * decay^n(s), never below epsilon_min
        (0 when frozen)."""
        c = self.config
        if c["frozen"]:
            return 0.0
        n = int(self.visits[EMOTIONS.index(emotion)])
        return max(c["epsilon_min"], c["epsilon_start"] * c["epsilon_decay"] ** n)

    def r(self, emotion: str, option: str) -> float:
        """Eq. 1's R[s, a]."""
        return float(self.reward_table.get(emotion, {}).get(option, self.config["reward"]))

    def new_phase(self) -> None:
        """A new phase begins (pre-training is over, a person arrives): Eq. 3's visit counts
        restart, so epsilon(s) restarts at epsilon_start; Q and Eq. 5's counts are kept."""
        self.visits = np.zeros(len(EMOTIONS), dtype=np.int64)

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        s = _emotion_index(observation, "the observation")
        self._table(options)
        row = self.q[s]
        epsilon = self.epsilon(EMOTIONS[s])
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
        r = float(reward) * self.r(EMOTIONS[s], decision.option)  # Eq. 1: case * R[s, a]
        out: dict[str, Any] = {}
        if self.config["frozen"]:
            return {"reward": r, "frozen": True}  # the test phase: nothing is learned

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
        self.visits[s] += 1  # Eq. 3: epsilon(s) decays once per visit of s
        self.steps += 1

        return {"td_error": float(td_error), "reward": r, **out}

    def state(self) -> dict[str, Any]:
        options, q, choices = list(self.options), self.q.copy(), self.choices.copy()
        return {
            "layer": self.config["layer"],
            "emotions": list(EMOTIONS),
            "options": options,
            "q": q,
            "choices": choices,
            "visits": self.visits.copy(),
            "steps": self.steps,
        }

    def load(self, state: Mapping[str, Any]) -> None:
        missing = [k for k in ("layer", "options", "q", "choices", "visits", "steps") if k not in state]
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
        visits = np.asarray(state["visits"])
        for name, array, expected in (("q", q, shape), ("choices", choices, shape), ("visits", visits, (7,))):
            if array.shape != expected:
                raise PolicyError(f"erao state's '{name}' has shape {array.shape}, expected {expected}")
        if not np.all(np.isfinite(q)):
            raise PolicyError("erao state's 'q' has values that are not finite")
        for name, array in (("choices", choices), ("visits", visits)):
            if not np.all(array >= 0) or not np.all(array == np.round(array)):
                raise PolicyError(f"erao state's '{name}' must be counts (whole numbers >= 0)")
        steps = state["steps"]
        if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 0:
            raise PolicyError(f"erao state's 'steps' must be a whole number >= 0, got {steps!r}")
        if options:
            self.check_options(options)
            self.options, self.q, self.choices = options, q.copy(), choices.astype(np.int64)
        else:
            self._empty()
        self.visits = visits.astype(np.int64)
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
            self.check_options(options)
            self.options = options
            self.q = np.zeros((len(EMOTIONS), len(options)))  # zeroed Q-values until learned
            self.choices = np.zeros((len(EMOTIONS), len(options)), dtype=np.int64)
        elif options != self.options:
            raise PolicyError(
                f"erao layer was created for options {list(self.options)}, now asked to choose among "
                f"{list(options)}; a layer's options cannot change"
            )

    def check_options(self, options: Sequence[str]) -> None:
        """The prior and the reward table may name only the layer's options."""
        for emotion, option in self.prior.items():
            if option not in options:
                raise PolicyError(
                    f"parameter 'prior' of policy kind 'erao': {emotion}: {option!r} is not one of "
                    f"this layer's options {list(options)}"
                )
        for emotion, row in self.reward_table.items():
            for option in row:
                if option not in options:
                    raise PolicyError(
                        f"parameter 'reward_table' of policy kind 'erao': {emotion}.{option} is not one "
                        f"of this layer's options {list(options)}"
                    )


def _check_prior(prior: Mapping[str, Any]) -> dict[str, str]:
    out = {}
    for emotion, option in prior.items():
        if emotion not in EMOTIONS:
            raise PolicyError(
                f"parameter 'prior' of policy kind 'erao' names {emotion!r}; expected emotions among "
                f"{', '.join(EMOTIONS)}"
            )
        if not isinstance(option, str):
            raise PolicyError(
                f"parameter 'prior' of policy kind 'erao': {emotion}: expected an option name, got {option!r}"
            )
        out[str(emotion)] = option
    return out


def _check_reward_table(table: Mapping[str, Any]) -> dict[str, dict[str, float]]:
    out: dict[str, dict[str, float]] = {}
    for emotion, row in table.items():
        if emotion not in EMOTIONS:
            raise PolicyError(
                f"parameter 'reward_table' of policy kind 'erao' names {emotion!r}; expected emotions "
                f"among {', '.join(EMOTIONS)}"
            )
        if not isinstance(row, Mapping):
            raise PolicyError(
                f"parameter 'reward_table' of policy kind 'erao': {emotion} must map options to R, "
                f"got {row!r}"
            )
        out[str(emotion)] = {}
        for option, value in row.items():
            if (
                isinstance(value, bool)
                or not isinstance(value, int | float)
                or not math.isfinite(value)
                or value < 0
            ):
                raise PolicyError(
                    f"parameter 'reward_table' of policy kind 'erao': {emotion}.{option} must be a "
                    f"number >= 0, got {value!r}"
                )
            out[str(emotion)][str(option)] = float(value)
    return out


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
    *,
    options: Mapping[str, Sequence[str]] | None = None,
    steps_per_episode: int = 1,
    reward_from: str = "prior",
) -> dict[str, list[float]]:
    """The paper's pre-training on random emotions: the low layers first, then the high layer.

    "A brief simulated run using randomly selected emotions to establish a baseline for
    action-reward associations" (Sec. V-B); "training begins with the lower layer of action
    choices, followed by the higher layer using prior results". The random emotions are the
    *states*: each handover starts from an emotion drawn uniformly from EMOTIONS, the layer
    chooses (Eq. 3, on the layers' own schedule: build them with the pre-training one), and the
    reward depends on the action: Eq. 1's case from the low layer's declared ``prior``
    (:func:`prior_case`) times its R[s, a]. The next state s' of Eq. 2 is the next random emotion.
    An episode is ``steps_per_episode`` handovers (default 1).

    ``reward_from`` is the reading of what the "randomly generated emotions" reward:
    ``"prior"`` (the default, above) draws them as the states and rewards the action by the
    prior; ``"random_emotion"`` draws the person's *reaction* at random too and rewards Eq. 1's
    case of that random next emotion (:data:`OUTCOME`) times R[s, a], whatever the robot did —
    the other reading of the text, which leaves no "action-reward association" to learn (its
    expected reward is the mean case of :data:`OUTCOME`, -4/7, for every action).

    Phase 1 trains each low layer in turn for ``episodes`` episodes. Phase 2 trains the high
    layer for ``episodes`` episodes: its choice names the low layer, which chooses as trained
    (Eq. 3 at its decayed epsilon) without learning; the high layer learns from the case of that
    sub-action through Eqs. 1, 5, 4 and 2, as a tree's ``reward`` node hands it over (the module
    docstring's reading of Eq. 4). Low layers without options take them from
    ``options`` or PAPER_ACTIONS. At the end every layer begins a new phase
    (:meth:`EraoLayer.new_phase`): the person's phase explores on its own schedule.

    Returns per phase the average reward of each episode ("low": averaged over the low layers,
    "high": the weighted reward of Eq. 4 the high layer learned from) and the running mean of
    those over the episodes so far ("low_running", "high_running"): Fig. 5's curves.
    """
    if not low_layers:
        raise PolicyError("pretrain needs at least one low layer")
    if isinstance(episodes, bool) or not isinstance(episodes, int) or episodes < 1:
        raise PolicyError(f"episodes must be a whole number >= 1, got {episodes!r}")
    if isinstance(steps_per_episode, bool) or not isinstance(steps_per_episode, int) or steps_per_episode < 1:
        raise PolicyError(f"steps_per_episode must be a whole number >= 1, got {steps_per_episode!r}")
    if reward_from not in PRETRAIN_REWARDS:
        raise PolicyError(f"reward_from must be one of {', '.join(PRETRAIN_REWARDS)}, got {reward_from!r}")
    if high.config["layer"] != "high":
        raise PolicyError("pretrain's 'high' layer must be declared with layer: high")
    for name, layer in low_layers.items():
        if name == "high" or layer.config["layer"] != "low":
            raise PolicyError(f"low layer {name!r} must be declared with layer: low and not be named 'high'")
    low_options = {name: _pretrain_options(name, layer, options) for name, layer in low_layers.items()}
    for name, layer in low_layers.items():
        layer.check_options(low_options[name])

    def random_emotion() -> str:
        return EMOTIONS[rng.integers(len(EMOTIONS))]

    def case(prior: Mapping[str, str], emotion: str, option: str, nxt: str) -> float:
        if reward_from == "random_emotion":
            return float(OUTCOME[nxt])  # Eq. 1's case of the random reaction, whatever was done
        return float(prior_case(prior, emotion, option))  # Eq. 1: preferred or not

    # Phase 1 (Fig. 5a): each low layer on random emotion states.
    low_curves = []
    for name, layer in low_layers.items():
        curve = []
        emotion = random_emotion()
        for _ in range(episodes):
            total = 0.0
            for _ in range(steps_per_episode):
                d = layer.act({"emotion": emotion}, low_options[name])  # Eq. 3
                nxt = random_emotion()  # the next random state s'
                r = case(layer.prior, emotion, d.option, nxt)  # Eq. 1's case
                total += layer.learn(d, r, {"emotion": nxt})["reward"]  # Eq. 1 (x R[s, a]), Eq. 2
                emotion = nxt
            curve.append(total / steps_per_episode)
        low_curves.append(curve)

    # Phase 2 (Fig. 5b): the high layer over the trained low layers.
    high_curve = []
    types = list(low_layers)
    emotion = random_emotion()
    for _ in range(episodes):
        total = 0.0
        for _ in range(steps_per_episode):
            kind = high.act({"emotion": emotion}, types)  # Eq. 3, high layer
            low = low_layers[kind.option]
            how = low.act({"emotion": emotion}, low_options[kind.option])  # Eq. 3, trained low layer
            nxt = random_emotion()
            r = case(low.prior, emotion, how.option, nxt)  # Eq. 1's case of the sub-action
            total += high.learn(kind, r, {"emotion": nxt})["reward"]  # Eqs. 1, 5, 4, 2
            emotion = nxt
        high_curve.append(total / steps_per_episode)

    for layer in (*low_layers.values(), high):
        layer.new_phase()  # Eq. 3: the person's phase starts at its own epsilon_start
    low_curve = np.mean(low_curves, axis=0)
    return {
        "low": low_curve.tolist(),
        "high": high_curve,
        "low_running": _running_mean(low_curve),
        "high_running": _running_mean(high_curve),
    }


def settled_at(running: Sequence[float], band: tuple[float, float] = (0.3, 0.4)) -> int | None:
    """The first episode (1-based) from which a running average stays inside ``band`` to the
    end — where Fig. 5's curve "stabilizes between 0.3 and 0.4" — or None if it ends outside.

    >>> settled_at([0.9, 0.35, 0.5, 0.38, 0.33])
    4
    >>> settled_at([0.35, 0.36]), settled_at([0.35, 0.2]) is None
    (1, True)
    """
    low, high = band
    at = None
    for k, value in enumerate(running, start=1):
        inside = low <= value <= high
        if inside and at is None:
            at = k
        elif not inside:
            at = None
    return at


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


def _running_mean(values: Sequence[float]) -> list[float]:
    array = np.asarray(values, dtype=float)
    return list((np.cumsum(array) / np.arange(1, len(array) + 1)).tolist())
