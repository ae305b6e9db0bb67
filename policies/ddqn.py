"""MRLC: Double-DQN intention understanding from three perceived modalities.

From "A Multimodal Reinforcement Learning Human-Robot Collaboration framework" (MRLC,
papers/004_4a5c9cc9d9f8b9ca), Sections 3.2-3.5 and Algorithm 1. The robot perceives the person's
speech (a keyword class, Table 1: 7), body gesture (Fig. 3: 4) and hand gesture (Fig. 4: 5); the
three sub-classifier results are the state s = [m1, m2, m3]. A network q_eval scores each of the
intentions (Table 2: 6) and the robot acts on the best one (Eq. 1), or on a random one with
probability epsilon (Algorithm 1). The person's spoken feedback is the reward (Eq. 2). Each
transition (s, i, r, s') goes into a replay memory; a random mini-batch of it is learned from by
the Double-DQN target (Eq. 3: the next intention chosen by q_eval, valued by q_target) and the
squared TD loss (Eq. 4); q_target takes q_eval's values every ``replace_iter`` learning steps::

    ddqn = Ddqn(np.random.default_rng(0))
    seen = {"speech": 4, "body": 2, "hand": 5}             # "hand me the block", pointing, ...
    d = ddqn.act(seen, INTENTIONS)                          # Eq. 1 (or a random one, epsilon)
    ddqn.learn(d, 10.0, {"speech": 0, "body": 1, "hand": 3})  # Eq. 2's +10: Eqs. 3-4 on a batch

Where the paper leaves a choice open, this file reads it as follows (and says so at the line):

- The state is the three class numbers as the paper writes s = [m1, m2, m3] (``encoding:
  numbers``); ``encoding: one_hot`` feeds one one-hot block per modality instead (0 = nothing
  recognised in that modality).
- "two fully connected layers l1 and l2. Among them, l1 consists of 50 neurons": 3 -> 50 (ReLU)
  -> 6 (linear), :class:`hrc.policies.nets.Mlp`.
- The paper gives no learning rate, discount, epsilon, memory size, batch size, replace_iter or
  optimiser. The names q_eval, q_target, replace_iter, memory and l1 are those of the Double-DQN
  tutorial of Morvan Zhou (github.com/MorvanZhou/Reinforcement-learning-with-tensorflow,
  ``5.1_Double_DQN/RL_brain.py``), and its values are the defaults here: RMSProp with learning
  rate 0.005, gamma 0.9, greedy with probability 0.9 (epsilon 0.1), memory 3000, batch 32,
  replace_iter 200, weights normal(0, 0.3), biases 0.1.
- Eq. 3 as printed nests a max inside Q's argument; it is the Double-DQN target of its ref. [21]
  (van Hasselt et al. 2016): i* = argmax_i Q(s', i; θ), y' = R + gamma Q(s', i*; θ⁻). When s'
  ends the collaboration (``next_observation`` None), y' = R (Algorithm 1: "If s means the end of
  collaboration").
- Eq. 4 is averaged over the mini-batch; only the chosen intention's output is moved.
- The mini-batch is drawn uniformly with replacement from the transitions stored so far (the
  tutorial draws from the whole memory once full); learning starts with the first transition.
- "If (episode > replace_iter): θ⁻ <- θ" is read, as the tutorial does it and as the issue asks,
  as a replacement every ``replace_iter`` learning steps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .nets import Mlp, RmsProp
from .policy import Decision, Param, Policy, PolicyError, first_options

#: The paper's modalities and their number of classes (Table 1, Fig. 3, Fig. 4).
FEATURES: tuple[str, ...] = ("speech", "body", "hand")
CLASSES: tuple[int, ...] = (7, 4, 5)
#: The intentions of Table 2, in its order (the tree's branch names may differ; any six work).
INTENTIONS: tuple[str, ...] = (
    "stop",
    "give_block",
    "pick_block",
    "take_from_user",
    "put_aside",
    "put_on_tower",
)


def modalities(kind: str, features: Any, classes: Any) -> tuple[tuple[str, ...], tuple[int, ...]]:
    """A policy's ``features`` (distinct names) and ``classes`` (a count >= 1 each), checked."""
    features, classes = list(features), list(classes)
    if not features or not all(isinstance(f, str) for f in features) or len(set(features)) != len(features):
        raise PolicyError(f"parameter 'features' of policy kind '{kind}': distinct names, got {features}")
    if len(classes) != len(features) or not all(
        isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in classes
    ):
        raise PolicyError(
            f"parameter 'classes' of policy kind '{kind}': one whole number >= 1 per feature "
            f"({len(features)}), got {classes}"
        )
    return tuple(features), tuple(classes)


def class_numbers(
    observation: Mapping[str, Any], features: Sequence[str], classes: Sequence[int]
) -> list[int]:
    """The class number of each feature in ``observation`` (1..n; 0: nothing recognised), checked."""
    values = []
    for name, n in zip(features, classes, strict=True):
        m = observation.get(name)
        if isinstance(m, bool) or not isinstance(m, int | np.integer) or not 0 <= m <= n:
            raise PolicyError(
                f"observation '{name}' must be a class number 1..{n} (0: nothing recognised), got {m!r}"
            )
        values.append(int(m))
    return values


class Ddqn(Policy):
    """MRLC's Double-DQN: the person's three perceived modalities -> their intention."""

    kind = "ddqn"
    state_version = 1
    params = (
        Param("hidden", int, 50, "l1's neurons (the paper: 50)", minimum=1),
        Param("learning_rate", float, 0.005, "RMSProp's learning rate (the tutorial's 0.005)", minimum=0.0),
        Param("gamma", float, 0.9, "Eq. 3's decay of future reward (the tutorial's 0.9)", minimum=0.0),
        Param(
            "epsilon",
            float,
            0.1,
            "Algorithm 1: the chance of a random intention (tutorial 1 - 0.9)",
            minimum=0.0,
        ),
        Param(
            "memory_size", int, 3000, "transitions the replay memory keeps (the tutorial's 3000)", minimum=1
        ),
        Param("batch_size", int, 32, "transitions per learning step (the tutorial's 32)", minimum=1),
        Param("replace_iter", int, 200, "learning steps between θ⁻ <- θ (the tutorial's 200)", minimum=1),
        Param(
            "encoding",
            str,
            "numbers",
            "'numbers': s = [m1, m2, m3] as the paper writes it; 'one_hot': one block per modality",
            choices=("numbers", "one_hot"),
        ),
        Param("features", list, list(FEATURES), "the observation's keys, in the state's order"),
        Param("classes", list, list(CLASSES), "each feature's number of classes (1..n; 0: none)"),
        Param("init_sd", float, 0.3, "sd of the initial weights (the tutorial's 0.3)", minimum=0.0),
        Param("init_bias", float, 0.1, "the initial biases (the tutorial's 0.1)"),
        Param(
            "frozen",
            bool,
            False,
            "test mode (the paper's tests 'using the learned parameters θ'): greedy, learns nothing",
        ),
    )

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        c = self.config
        if c["epsilon"] > 1 or c["gamma"] > 1:
            raise PolicyError("parameters 'epsilon' and 'gamma' of policy kind 'ddqn' must be <= 1")
        self.features, self.classes = modalities(self.kind, c["features"], c["classes"])
        numbers = c["encoding"] == "numbers"
        self.inputs = len(self.features) if numbers else sum(n + 1 for n in self.classes)
        self.options: tuple[str, ...] = ()
        self.learn_steps = 0  # learning steps so far: the clock of the replacement schedule
        self.stored = 0  # transitions ever stored (the memory keeps the last memory_size)

    # -- Eq. 1 and Algorithm 1's choice -----------------------------------------------------------

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        self._networks(options)
        s = self.encode(observation)
        q = self.q_eval.forward(s)[0]
        explored = not self.config["frozen"] and bool(
            self.rng.random() < self.config["epsilon"]
        )  # Algorithm 1: with probability epsilon
        if explored:
            i = int(self.rng.integers(len(self.options)))  # ... a random intention
        else:
            i = int(np.argmax(q))  # Eq. 1: i = argmax_I Q(s, I; θ)
        return Decision(
            option=self.options[i],
            options=self.options,
            observation={k: observation[k] for k in self.features},
            values={o: float(v) for o, v in zip(self.options, q, strict=True)},
            explored=explored,
        )

    # -- Algorithm 1's learning: memory, Eq. 3, Eq. 4, the replacement ------------------------------

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        if not self.options:
            raise PolicyError("ddqn asked to learn before it chose anything (no network yet)")
        if tuple(decision.options) != self.options or decision.option not in self.options:
            raise PolicyError(
                f"decision {decision.option!r} among {list(decision.options)}, not {list(self.options)}"
            )
        if not isinstance(reward, int | float | np.number) or not math.isfinite(reward):
            raise PolicyError(f"reward must be a finite number, got {reward!r}")
        if self.config["frozen"]:
            return {"frozen": True}  # a test: θ, θ⁻ and the memory stay as they are
        s = self.encode(decision.observation)[0]
        done = next_observation is None
        s_next = np.zeros(self.inputs) if done else self.encode(next_observation)[0]
        self._store(s, self.options.index(decision.option), float(reward), s_next, done)  # M <- (s, i, r, s')

        n = min(self.stored, self.config["memory_size"])
        batch = self.rng.integers(n, size=self.config["batch_size"])  # batch_memory <- random choice (M)
        loss = self.train_batch(
            self.memory_s[batch], self.memory_i[batch], self.memory_r[batch],
            self.memory_s_next[batch], self.memory_done[batch],
        )  # fmt: skip
        return {
            "loss": loss,
            "learn_steps": self.learn_steps,
            "replaced": self.learn_steps % self.config["replace_iter"] == 0,
        }

    def targets(
        self, r: NDArray[np.float64], s_next: NDArray[np.float64], done: NDArray[np.bool_]
    ) -> NDArray[np.float64]:
        """Eq. 3 for a batch: y' = R + gamma Q(s', argmax_i Q(s', i; θ); θ⁻), or R where s' is terminal."""
        best = np.argmax(self.q_eval.forward(s_next), axis=1)  # Eq. 3: the intention q_eval picks in s'
        value = self.q_target.forward(s_next)[np.arange(len(best)), best]  # Eq. 3: valued by q_target
        return np.where(
            done, r, r + self.config["gamma"] * value
        )  # Eq. 3; Algorithm 1: no bootstrap at the end

    def train_batch(
        self,
        s: NDArray[np.float64],
        i: NDArray[np.int64],
        r: NDArray[np.float64],
        s_next: NDArray[np.float64],
        done: NDArray[np.bool_],
    ) -> float:
        """One learning step on a batch: Eq. 3's targets, Eq. 4's loss minimised, and θ⁻ <- θ every
        ``replace_iter`` steps. Returns the loss before the step."""
        y = self.targets(r, s_next, done)
        q, cache = self.q_eval.forward_cached(s)
        rows = np.arange(len(i))
        td = y - q[rows, i]  # y' - Q(s, i; θ)
        loss = float(np.mean(td * td))  # Eq. 4: (y' - Q(s, i; θ))^2, averaged over the batch
        grad = np.zeros_like(q)
        grad[rows, i] = -2.0 * td / len(i)  # dLoss/dQ(s, i; θ); the other intentions' outputs stay
        self.optimiser.step(self.q_eval.backward(cache, grad))  # minimise loss
        self.learn_steps += 1
        if self.learn_steps % self.config["replace_iter"] == 0:
            self.q_target.copy_from(self.q_eval)  # θ⁻ <- θ
        return loss

    def encode(self, observation: Mapping[str, Any] | None) -> NDArray[np.float64]:
        """The state s of an observation: shape (1, inputs)."""
        if observation is None:
            raise PolicyError("ddqn needs an observation of the person's modalities")
        values = class_numbers(observation, self.features, self.classes)
        if self.config["encoding"] == "numbers":
            return np.array([values], dtype=np.float64)  # s = [m1, m2, m3]
        s = np.zeros((1, self.inputs))
        offset = 0
        for m, n in zip(values, self.classes, strict=True):
            s[0, offset + m] = 1.0
            offset += n + 1
        return s

    # -- state --------------------------------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        if not self.options:
            return {"options": [], "learn_steps": 0, "stored": 0}
        return {
            "options": list(self.options),
            "learn_steps": self.learn_steps,
            "stored": self.stored,
            **self.q_eval.state("q_eval."),
            **self.q_target.state("q_target."),
            **self.optimiser.state("rmsprop."),
            "memory_s": self.memory_s.copy(),
            "memory_i": self.memory_i.copy(),
            "memory_r": self.memory_r.copy(),
            "memory_s_next": self.memory_s_next.copy(),
            "memory_done": self.memory_done.copy(),
        }

    def load(self, state: Mapping[str, Any]) -> None:
        options = list(state.get("options", []))
        if not all(isinstance(o, str) for o in options) or len(set(options)) != len(options):
            raise PolicyError(f"ddqn state's options must be distinct names, got {options}")
        if not options:
            return
        if self.options and tuple(options) != self.options:
            raise PolicyError(
                f"ddqn state is for options {options}, this policy chooses among {list(self.options)}"
            )
        for key in ("learn_steps", "stored"):
            value = state.get(key)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < 0:
                raise PolicyError(f"ddqn state's '{key}' must be a whole number >= 0, got {value!r}")
        self.options = ()
        self._networks(options)
        self.q_eval.load(state, "q_eval.")
        self.q_target.load(state, "q_target.")
        self.optimiser.load(state, "rmsprop.")
        size = self.config["memory_size"]
        shapes = {
            "memory_s": (size, self.inputs),
            "memory_i": (size,),
            "memory_r": (size,),
            "memory_s_next": (size, self.inputs),
            "memory_done": (size,),
        }
        for key, shape in shapes.items():
            array = np.asarray(state.get(key, np.empty(0)))
            if array.shape != shape:
                raise PolicyError(f"ddqn state's '{key}' has shape {array.shape}, expected {shape}")
        if not np.all(np.isfinite(state["memory_s"])) or not np.all(np.isfinite(state["memory_r"])):
            raise PolicyError("ddqn state's memory has values that are not finite")
        if not np.all((state["memory_i"] >= 0) & (state["memory_i"] < len(options))):
            raise PolicyError("ddqn state's 'memory_i' names intentions that are not options")
        self.memory_s = np.asarray(state["memory_s"], dtype=np.float64).copy()
        self.memory_i = np.asarray(state["memory_i"], dtype=np.int64).copy()
        self.memory_r = np.asarray(state["memory_r"], dtype=np.float64).copy()
        self.memory_s_next = np.asarray(state["memory_s_next"], dtype=np.float64).copy()
        self.memory_done = np.asarray(state["memory_done"], dtype=bool).copy()
        self.learn_steps, self.stored = int(state["learn_steps"]), int(state["stored"])

    # -- helpers ------------------------------------------------------------------------------------

    def _networks(self, options: Sequence[str]) -> None:
        """q_eval and q_target for the first options (same structure, same start); afterwards,
        insist on the same options."""
        if not first_options(self.kind, self.options, options, "intentions"):
            return
        options = tuple(options)
        c = self.config
        self.options = options
        self.q_eval = Mlp(
            [self.inputs, c["hidden"], len(options)], self.rng, init="normal",
            init_sd=c["init_sd"], init_bias=c["init_bias"],
        )  # fmt: skip
        self.q_target = self.q_eval.clone()  # the same structure; θ⁻ = θ at the start
        self.optimiser = RmsProp(self.q_eval, lr=c["learning_rate"])
        size = c["memory_size"]
        self.memory_s = np.zeros((size, self.inputs))
        self.memory_i = np.zeros(size, dtype=np.int64)
        self.memory_r = np.zeros(size)
        self.memory_s_next = np.zeros((size, self.inputs))
        self.memory_done = np.zeros(size, dtype=bool)

    def _store(
        self, s: NDArray[np.float64], i: int, r: float, s_next: NDArray[np.float64], done: bool
    ) -> None:
        k = self.stored % self.config["memory_size"]  # the oldest transition makes room
        self.memory_s[k], self.memory_i[k], self.memory_r[k] = s, i, r
        self.memory_s_next[k], self.memory_done[k] = s_next, done
        self.stored += 1


def without_memory(state: Mapping[str, Any]) -> dict[str, Any]:
    """A copy of a ddqn ``state`` with its replay memory emptied (networks, optimiser and step
    counts kept): Algorithm 1 initialises the memory M and loads θ when it starts, which is how
    MRLC meets a new user (see :mod:`hrc.orchestrator.experiments.mrlc`).

    >>> s = {"options": ["a"], "stored": 7, "memory_r": np.ones(3), "learn_steps": 7}
    >>> out = without_memory(s)
    >>> out["stored"], out["memory_r"].tolist(), out["learn_steps"], s["stored"]
    (0, [0.0, 0.0, 0.0], 7, 7)
    """
    out = dict(state)
    for key, value in state.items():
        if key.startswith("memory_"):
            out[key] = np.zeros_like(np.asarray(value))
    out["stored"] = 0
    return out


def feedback_reward(sentiment: float | None, reward: float = 10.0, neutral: str = "positive") -> float:
    """Eq. 2: +reward when the feedback's sentiment is above 0.5 or there is none, -reward when it
    is below; ``neutral`` says what a sentiment of exactly 0.5 is.

    The printed Eq. 2 shows 10 in both cases; the text says the behaviour is judged correct when
    the evaluation is positive and the robot is "rewarded or penalised", so the second case is
    read as -10. Eq. 2 has "> 0.5" and "< 0.5" and leaves exactly 0.5 open. Fig. 7 (c) quotes the
    feedback "That is it", which "NLP evaluates [...] to be positive"; the shipped analyser, VADER,
    scores it exactly 0.5 (it has no sentiment word), so the paper's reading of such a sentence is
    positive: ``neutral="positive"`` (the default since issue 26). ``neutral="negative"`` is the
    reading of "higher than 0.5" alone, kept as the ablation.

    >>> feedback_reward(0.9), feedback_reward(None), feedback_reward(0.1), feedback_reward(0.5)
    (10.0, 10.0, -10.0, 10.0)
    >>> feedback_reward(0.5, neutral="negative")
    -10.0
    """
    if sentiment is None:
        return float(reward)  # Eq. 2: "or nonexistent"
    if not isinstance(sentiment, int | float) or not 0.0 <= sentiment <= 1.0:
        raise PolicyError(f"a feedback sentiment must be a number in [0, 1] or None, got {sentiment!r}")
    if neutral not in NEUTRAL_READINGS:
        raise PolicyError(f"Eq. 2's neutral reading: one of {NEUTRAL_READINGS}, not {neutral!r}")
    if sentiment == 0.5:  # Eq. 2 is silent; Fig. 7's "That is it" (0.5 for VADER) is positive
        return float(reward) if neutral == "positive" else -float(reward)
    return float(reward) if sentiment > 0.5 else -float(reward)  # Eq. 2: "> 0.5" / "< 0.5"


#: What Eq. 2 makes of a sentiment of exactly 0.5: ``positive`` (Fig. 7) or ``negative``.
NEUTRAL_READINGS = ("positive", "negative")
