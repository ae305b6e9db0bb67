"""TLPC: a deep Q-network learned from demonstrations predicts the next part (DQfD).

From "Teaching, Learning, and Prediction-Collaboration" with deep Q-learning (TLPC,
papers/001_cbd8fd6eb62a2964, Section IV.B), in the style of DQfD (Hester et al. 2018, the
paper's ref. [20]). The person demonstrates orderings of parts; each ordering becomes
transitions in a demonstration buffer kept apart from the robot's own experience; the network is
pre-trained on them with four losses; the robot then fetches the part it predicts comes next,
and the person's accept (+) or reject (-) is learned from online, with a brief re-training after
each::

    dqfd = Dqfd(np.random.default_rng(0), max_length=6)
    parts = ["R", "O", "B", "M", "T"]
    dqfd.demonstrate(["R", "O", "B", "O", "T"], parts)     # Eq. 5-6: transitions into β
    dqfd.demonstrate(["R", "O", "M", "O", "T"], parts)
    dqfd.pretrain(500)                                      # Eqs. 7-8 + L2 on β
    d = dqfd.act({"sequence": ["R", "O"]}, parts)           # B or M: the larger Q
    dqfd.learn(d, -1.0, {"sequence": ["R", "O"]})           # rejected: the state stays

The state (Eq. 3-4) is the (LT x NA) matrix whose i-th row is the one-hot vector of the i-th part
of the sequence so far (rows past its end are zero); the network sees it flattened. The actions
are the options of the ``choose`` node, one per part: the option's index is the one-hot
position. ``trees/letter_assembly.yaml`` has the paper's action space of 14 for the
``lettered_blocks`` scene's 15 parts: one option per letter, the two O parts one action (its
``fetch`` branch takes whichever O is free).

Readings where the paper is silent (each at its line below):

- Eq. 5's reward ``r`` of a demonstration transition is ``demo_reward`` (+1), ``d`` is set on the
  ordering's last part; the paper's "positive rewards for actions that align with the
  demonstration data, and negative ones for those that do not" is ``simulate()``: every action
  in every demonstrated state, +``demo_reward`` if some demonstration continues the sequence with
  it and -``demo_reward`` if none does, into the robot's own buffer.
- The losses are DQfD's: J = J_DQ + λ1 J_n + λ2 J_E + λ3 J_L2, with λ1 = λ2 = 1, λ3 = 1e-5, the
  margin 0.8, n = 10 and gamma = 0.99 of Hester et al.; J_E (Eq. 8) only on demonstration samples;
  the double-Q targets (action by the main network, value by the target network, the paper's ref.
  [18]) for the 1-step and the n-step return (computed along the demonstration; cut at its end).
- "Physical experience weighted differently": an accept or reject is stored with its reward
  times ``physical_weight`` (2: a person's verdict counts twice a simulated one; the paper gives no
  value). After a rejection the next state is the same sequence (the part went back).
- The robot fetches only a part that lies in the secondary workspace (the observation's
  ``available``, read from the scene) and, with ``avoid_rejected``, not one the person rejected
  in the same state already: the paper's robot fetches again after a rejection and does not say
  whether it may bring the same part twice. This is a mask on the greedy choice, not learning;
  it is forgotten when the state changes.
- Mini-batches draw ``demo_fraction`` of their samples from β and the rest from the robot's own
  buffer (DQfD samples both by priority; uniform here): 0.5 in the pre-training. In the
  re-training between fetches ``online_demo_fraction`` is 0: the TLPC paper says the
  demonstration data "serves only as a starting point for the model" (papers/001 line 95), and
  the re-training samples "the replay buffer for acquired experiences" (same line). DQfD keeps
  its demonstrations for good (0.5), the reading before issue 26, kept as the ablation.
- The robot's own transitions are stored with their n-step returns (``own_n_step``), as DQfD
  does for its own experience and as the paper's "one and n-step double Q-learning losses"
  (line 76) apply to every sample: each accept or reject extends the n-step return of the last
  n - 1 transitions of the same collaboration, which ends where a transition does not start
  from the state the one before led to, or at the last part. Adam with learning rate
  ``learning_rate`` (1e-3, Adam's default, Kingma and Ba 2015), the target network replaced
  every ``target_update`` learning steps.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .nets import Adam, Mlp
from .policy import Decision, Param, Policy, PolicyError, first_options

Array = NDArray[np.float64]


def encode(sequence: Sequence[str], options: Sequence[str], max_length: int) -> Array:
    """Eq. 3-4: the (LT x NA) matrix of ``sequence``, row i the one-hot vector of its i-th part.

    >>> encode(["R", "O"], ["R", "O", "B"], 3).tolist()
    [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 0.0]]
    """
    if len(sequence) > max_length:
        raise PolicyError(f"a sequence of {len(sequence)} parts is longer than max_length {max_length}")
    s = np.zeros((max_length, len(options)))
    for i, part in enumerate(sequence):
        if part not in options:
            raise PolicyError(f"part {part!r} of the sequence is not an option ({', '.join(options)})")
        s[i, list(options).index(part)] = 1.0  # Eq. 4: s_i = [0, ..., 1, ..., 0]
    return s


def margin_loss(q: Array, expert: int, margin: float) -> float:
    """Eq. 8: J(Q) = max_a [Q(s, a) + l(a_E, a)] - Q(s, a_E), l = ``margin`` where a != a_E, else 0.

    >>> margin_loss(np.array([1.0, 2.0, 0.5]), 0, 0.8)   # max(1, 2.8, 1.3) - 1
    1.8
    """
    lifted = np.asarray(q, float) + margin
    lifted[expert] = q[expert]
    return float(np.max(lifted) - q[expert])


def n_step_return(rewards: Sequence[float], gamma: float) -> float:
    """sum_k gamma^k r_{t+k} over the rewards given (the n-step return's discounted rewards).

    >>> n_step_return([1.0, 1.0, 1.0], 0.5)
    1.75
    """
    return float(sum(gamma**k * r for k, r in enumerate(rewards)))


class Dqfd(Policy):
    """TLPC's DQN from demonstrations: the sequence so far -> the next part."""

    kind = "dqfd"
    state_version = 1
    params = (
        Param("max_length", int, 15, "LT: the longest sequence (Eq. 3's rows)", minimum=1),
        Param("hidden", int, 64, "neurons of the hidden layer", minimum=1),
        Param("learning_rate", float, 1e-3, "Adam's learning rate (Adam's default)", minimum=0.0),
        Param("gamma", float, 0.99, "discount of future reward (DQfD's 0.99)", minimum=0.0),
        Param("n_step", int, 10, "n of the n-step return (DQfD's 10)", minimum=1),
        Param("lambda_n", float, 1.0, "weight of the n-step TD loss (DQfD's λ1 = 1)", minimum=0.0),
        Param("lambda_e", float, 1.0, "weight of Eq. 8's margin loss (DQfD's λ2 = 1)", minimum=0.0),
        Param("lambda_l2", float, 1e-5, "weight of the L2 loss (DQfD's λ3 = 1e-5)", minimum=0.0),
        Param("margin", float, 0.8, "Eq. 8's l(a_E, a) for a != a_E (DQfD's 0.8)", minimum=0.0),
        Param("huber_delta", float, 1.0, "Eq. 7's δ", minimum=0.0),
        Param("demo_reward", float, 1.0, "Eq. 5's r of a demonstrated transition", minimum=0.0),
        Param(
            "physical_weight",
            float,
            2.0,
            "factor on the reward of an accept or reject (physical experience; the paper gives none)",
            minimum=0.0,
        ),
        Param("batch_size", int, 32, "transitions per learning step", minimum=1),
        Param("demo_fraction", float, 0.5, "share of each batch drawn from the demonstrations", minimum=0.0),
        Param(
            "online_demo_fraction",
            float,
            0.0,
            "the same in the re-training between fetches (0: the demonstrations only a starting point)",
            minimum=0.0,
        ),
        Param(
            "own_n_step",
            bool,
            True,
            "store the robot's own transitions with their n-step returns along its collaboration "
            "(false: 1-step only, as before issue 26)",
        ),
        Param("target_update", int, 100, "learning steps between target <- main", minimum=1),
        Param("retrain_steps", int, 20, "learning steps after each accept or reject", minimum=0),
        Param("epsilon", float, 0.0, "chance of fetching a random part", minimum=0.0),
        Param("memory_size", int, 5000, "transitions the robot's own buffer keeps", minimum=1),
        Param(
            "avoid_rejected",
            bool,
            True,
            "never fetch again a part rejected in the same state, until the state changes",
        ),
        Param("frozen", bool, False, "test mode: greedy, learns nothing"),
    )

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        c = self.config
        for name in ("gamma", "demo_fraction", "online_demo_fraction", "epsilon"):
            if c[name] > 1:
                raise PolicyError(f"parameter '{name}' of policy kind 'dqfd' must be <= 1")
        self.options: tuple[str, ...] = ()
        self.demos: list[list[str]] = []  # the demonstrated orderings (for simulate())
        self.learn_steps = 0
        self._trail: list[int] = []  # the last own transitions of this collaboration (their count ids)
        self._own_added = 0  # own transitions ever stored: an id is its count, a position id - dropped
        self._at: tuple[str, ...] | None = None  # the state the parts below were rejected in
        self._rejected: set[str] = set()

    # -- the buffers ---------------------------------------------------------------------------

    def _setup(self, options: Sequence[str]) -> None:
        if not first_options(self.kind, self.options, options, "parts"):
            return
        options = tuple(options)
        self.options = options
        inputs = self.config["max_length"] * len(options)
        self.q = Mlp([inputs, self.config["hidden"], len(options)], self.rng, init="he")
        self.q_target = self.q.clone()
        self.optimiser = Adam(self.q, lr=self.config["learning_rate"])
        # β (Eq. 6): s, a, r, s', done, the n-step return and its bootstrap state, n-step done
        self.beta: list[tuple[Array, int, float, Array, bool, float, Array, bool, int]] = []
        self.own: list[tuple[Array, int, float, Array, bool, float, Array, bool, int]] = []

    def _flat(self, sequence: Sequence[str]) -> Array:
        return encode(sequence, self.options, self.config["max_length"]).reshape(-1)

    def demonstrate(self, sequence: Sequence[str], options: Sequence[str]) -> int:
        """Eq. 5-6: the transitions of one demonstrated ordering into β; returns how many."""
        self._setup(options)
        seq = list(sequence)
        if not seq:
            raise PolicyError("a demonstration needs at least one part")
        self._flat(seq)  # checks every part and the length
        self.demos.append(seq)
        r, gamma, n = self.config["demo_reward"], self.config["gamma"], self.config["n_step"]
        for j in range(len(seq)):
            s, s_next = self._flat(seq[:j]), self._flat(seq[: j + 1])
            done = j + 1 == len(seq)  # Eq. 5's d: the ordering ends here
            k = min(n, len(seq) - j)  # the n-step return, cut at the ordering's end
            ret = n_step_return([r] * k, gamma)
            s_n, done_n = self._flat(seq[: j + k]), j + k == len(seq)
            a = self.options.index(seq[j])  # v(mu_{j+1}): the demonstrated next part
            self.beta.append((s, a, r, s_next, done, ret, s_n, done_n, k))  # Eq. 6: beta = beta U {tau_j}
        return len(seq)

    def demonstrations(self) -> int:
        """How many orderings it has been shown."""
        return len(self.demos)

    def simulate(self) -> int:
        """The "simulated environment": every part in every demonstrated state, +demo_reward where a
        demonstration goes on with it, -demo_reward where none does, into the robot's own buffer."""
        if not self.demos:
            raise PolicyError("dqfd has no demonstrations to simulate from")
        r = self.config["demo_reward"]
        added = 0
        prefixes = {tuple(d[:j]) for d in self.demos for j in range(len(d))}
        for prefix in sorted(prefixes):
            nexts = {
                d[len(prefix)]
                for d in self.demos
                if tuple(d[: len(prefix)]) == prefix and len(d) > len(prefix)
            }
            ends = {
                d[len(prefix)]
                for d in self.demos
                if tuple(d[: len(prefix)]) == prefix and len(d) == len(prefix) + 1
            }
            s = self._flat(list(prefix))
            for a, part in enumerate(self.options):
                if part in nexts:
                    nxt = [*prefix, part]
                    done = part in ends and not any(
                        len(d) > len(nxt) and tuple(d[: len(nxt)]) == tuple(nxt) for d in self.demos
                    )
                    self._own((s, a, r, self._flat(nxt), done, r, self._flat(nxt), done, 1))
                elif len(prefix) < self.config["max_length"]:
                    self._own((s, a, -r, s, False, -r, s, False, 1))  # not demonstrated: the state stays
                added += 1
        return added

    def _own(self, t: tuple[Array, int, float, Array, bool, float, Array, bool, int]) -> None:
        self.own.append(t)
        self._own_added += 1
        if len(self.own) > self.config["memory_size"]:
            self.own.pop(0)

    def _own_step(self, s: Array, a: int, r: float, s_next: Array, done: bool) -> None:
        """Store one of the robot's own transitions; with ``own_n_step``, extend the n-step
        returns of the transitions of the same collaboration before it (the last n - 1)."""
        if not self.config["own_n_step"]:
            self._own((s, a, r, s_next, done, r, s_next, done, 1))
            return
        gamma, n = self.config["gamma"], self.config["n_step"]
        dropped = self._own_added - len(self.own)
        trail = [i for i in self._trail if i - dropped >= 0]
        if trail and not np.array_equal(self.own[trail[-1] - dropped][3], s):
            trail = []  # a new collaboration (or a state the last one did not lead to)
        self._own((s, a, r, s_next, done, r, s_next, done, 1))
        dropped = self._own_added - len(self.own)
        trail.append(self._own_added - 1)
        for i in trail[:-1]:
            t = self.own[i - dropped]
            k = t[8] + 1  # this transition is the k-th of the return of t
            if k > n:
                continue
            ret = t[5] + gamma ** (k - 1) * r
            self.own[i - dropped] = (t[0], t[1], t[2], t[3], t[4], ret, s_next, done, k)
        kept = [i for i in trail if i - dropped >= 0][-(n - 1) :] if n > 1 else []
        self._trail = [] if done else kept

    # -- choosing ----------------------------------------------------------------------------------

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        """The part with the largest Q for the sequence so far, among the parts the observation's
        ``available`` lists (when given: the letters that lie in the secondary workspace) and,
        with ``avoid_rejected``, not rejected in this state already."""
        self._setup(options)
        sequence = _sequence(observation)
        q = self.q.forward(self._flat(sequence))[0]
        if tuple(sequence) != self._at:
            self._at, self._rejected = tuple(sequence), set()
        allowed = _allowed(self.options, observation.get("available"))
        if self.config["avoid_rejected"]:
            allowed &= np.array([o not in self._rejected for o in self.options])
        if not allowed.any():  # everything was rejected or is gone: any part again
            allowed = _allowed(self.options, observation.get("available"))
        explored = not self.config["frozen"] and bool(self.rng.random() < self.config["epsilon"])
        choices = np.flatnonzero(allowed)
        if explored:
            a = int(self.rng.choice(choices))
        else:
            a = int(choices[np.argmax(q[choices])])
        return Decision(
            option=self.options[a],
            options=self.options,
            observation={"sequence": list(sequence)},
            values={o: float(v) for o, v in zip(self.options, q, strict=True)},
            explored=explored,
        )

    # -- learning ----------------------------------------------------------------------------------

    def pretrain(self, steps: int) -> list[float]:
        """``steps`` learning steps on β (and the robot's own buffer, if any): the losses."""
        if not self.beta:
            raise PolicyError("dqfd has no demonstrations to pre-train on")
        return [self.train_step() for _ in range(int(steps))]

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        if not self.options or decision.option not in self.options:
            raise PolicyError(f"dqfd asked to learn a decision {decision.option!r} it cannot have made")
        if not isinstance(reward, int | float | np.number) or not math.isfinite(reward):
            raise PolicyError(f"reward must be a finite number, got {reward!r}")
        sequence = _sequence(decision.observation)
        same = next_observation is not None and _sequence(next_observation) == sequence
        if reward < 0 and same and tuple(sequence) == self._at:
            self._rejected.add(decision.option)  # not learning: which parts not to fetch again here
        if self.config["frozen"]:
            return {"frozen": True}
        s = self._flat(sequence)
        done = next_observation is None
        s_next = s if done else self._flat(_sequence(next_observation))
        r = float(reward) * self.config["physical_weight"]  # physical experience weighted differently
        a = self.options.index(decision.option)
        self._own_step(s, a, r, s_next, done)
        share = self.config["online_demo_fraction"]
        losses = [self.train_step(share) for _ in range(self.config["retrain_steps"])]  # brief re-training
        return {"loss": float(np.mean(losses)) if losses else None, "learn_steps": self.learn_steps}

    def train_step(self, demo_fraction: float | None = None) -> float:
        """One mini-batch step of J = J_DQ + λ1 J_n + λ2 J_E + λ3 J_L2 with ``demo_fraction`` of
        the batch from β (the parameter's by default); returns J before the step."""
        c = self.config
        size = c["batch_size"]
        share = c["demo_fraction"] if demo_fraction is None else demo_fraction
        n_demo = size if not self.own else min(size, round(size * share))
        if not self.beta:
            n_demo = 0
        batch = [self.beta[i] for i in self.rng.integers(len(self.beta), size=n_demo)] if n_demo else []
        if size - n_demo and self.own:
            batch += [self.own[i] for i in self.rng.integers(len(self.own), size=size - n_demo)]
        if not batch:
            raise PolicyError("dqfd has nothing to learn from yet")
        is_demo = np.array([k < n_demo for k in range(len(batch))])
        s = np.stack([t[0] for t in batch])
        a = np.array([t[1] for t in batch])
        r = np.array([t[2] for t in batch])
        s1 = np.stack([t[3] for t in batch])
        d1 = np.array([t[4] for t in batch])
        ret = np.array([t[5] for t in batch])
        sn = np.stack([t[6] for t in batch])
        dn = np.array([t[7] for t in batch])
        k = np.array([t[8] for t in batch])
        rows = np.arange(len(batch))
        y1 = r + np.where(d1, 0.0, c["gamma"] * self._double_q(s1))  # 1-step double-Q target
        yn = ret + np.where(dn, 0.0, c["gamma"] ** k * self._double_q(sn))  # n-step double-Q target
        q, cache = self.q.forward_cached(s)
        qa = q[rows, a]
        grad = np.zeros_like(q)
        j_dq, g1 = huber_loss(qa, y1, c["huber_delta"])  # Eq. 7
        j_n, gn = huber_loss(qa, yn, c["huber_delta"])  # Eq. 7 on the n-step return
        grad[rows, a] += (g1 + c["lambda_n"] * gn) / len(batch)
        j_e = 0.0
        for i in np.flatnonzero(is_demo):  # Eq. 8 on the demonstrations only
            lifted = q[i] + c["margin"]
            lifted[a[i]] = q[i, a[i]]
            best = int(np.argmax(lifted))
            j_e += float(lifted[best] - q[i, a[i]])
            grad[i, best] += c["lambda_e"] / len(batch)
            grad[i, a[i]] -= c["lambda_e"] / len(batch)
        j_e /= len(batch)
        l2, g_l2 = self.q.l2()
        grads = self.q.backward(cache, grad).plus(g_l2.scaled(c["lambda_l2"]))
        self.optimiser.step(grads)
        self.learn_steps += 1
        if self.learn_steps % c["target_update"] == 0:
            self.q_target.copy_from(self.q)
        return float((j_dq + c["lambda_n"] * j_n) / len(batch) + c["lambda_e"] * j_e + c["lambda_l2"] * l2)

    def _double_q(self, s: Array) -> Array:
        """Q_target(s, argmax_a Q(s, a)): the action by the main network, its value by the target."""
        best = np.argmax(self.q.forward(s), axis=1)
        return self.q_target.forward(s)[np.arange(len(best)), best]

    # -- state -------------------------------------------------------------------------------------

    def state(self) -> dict[str, Any]:
        if not self.options:
            return {"options": []}
        out: dict[str, Any] = {
            "options": list(self.options),
            "learn_steps": self.learn_steps,
            "demos": [" ".join(d) for d in self.demos],
            **self.q.state("q."),
            **self.q_target.state("q_target."),
            **self.optimiser.state("adam."),
        }
        for name, buffer in (("beta", self.beta), ("own", self.own)):
            out.update(_pack(name, buffer, self.q.sizes[0]))
        return out

    def load(self, state: Mapping[str, Any]) -> None:
        options = list(state.get("options", []))
        if not options:
            return
        if not all(isinstance(o, str) and " " not in o for o in options):
            raise PolicyError(f"dqfd state's options must be part names without spaces, got {options}")
        self.options = ()
        self._setup(options)
        self.q.load(state, "q.")
        self.q_target.load(state, "q_target.")
        self.optimiser.load(state, "adam.")
        steps = state.get("learn_steps")
        if isinstance(steps, bool) or not isinstance(steps, int | np.integer) or steps < 0:
            raise PolicyError(f"dqfd state's 'learn_steps' must be a whole number >= 0, got {steps!r}")
        self.learn_steps = int(steps)
        demos = [str(d).split() for d in state.get("demos", [])]
        for d in demos:
            self._flat(d)
        self.demos = demos
        self.beta = _unpack("beta", state, self.q.sizes[0], len(options))
        self.own = _unpack("own", state, self.q.sizes[0], len(options))
        self._own_added, self._trail = len(self.own), []  # a loaded learner starts a new collaboration


def _allowed(options: Sequence[str], available: Any) -> NDArray[np.bool_]:
    """Which options may be chosen: those in ``available`` (a list of names), all when it is None
    or names none of them."""
    if available is None:
        return np.ones(len(options), dtype=bool)
    if not isinstance(available, list | tuple) or not all(isinstance(p, str) for p in available):
        raise PolicyError(f"the observation's 'available' must be a list of parts, got {available!r}")
    mask = np.array([o in available for o in options])
    return mask if mask.any() else np.ones(len(options), dtype=bool)


def _sequence(observation: Mapping[str, Any] | None) -> list[str]:
    seq = None if observation is None else observation.get("sequence")
    if not isinstance(seq, list | tuple) or not all(isinstance(p, str) for p in seq):
        raise PolicyError(f"dqfd needs an observation 'sequence': the parts so far, got {seq!r}")
    return list(seq)


def huber_loss(prediction: Array, target: Array, delta: float) -> tuple[float, Array]:
    """Eq. 7 summed over the batch, and its gradient wrt the prediction f(x).

    >>> huber_loss(np.array([0.5, 3.0]), np.array([0.0, 0.0]), 1.0)[0]   # 0.125 + (3 - 0.5)
    2.625
    """
    diff = prediction - target
    small = np.abs(diff) <= delta
    loss = np.where(small, 0.5 * diff * diff, delta * np.abs(diff) - 0.5 * delta * delta)
    return float(np.sum(loss)), np.where(small, diff, delta * np.sign(diff))


_FIELDS = ("s", "a", "r", "s1", "d1", "ret", "sn", "dn", "k")


def _pack(name: str, buffer: Sequence[tuple[Any, ...]], width: int) -> dict[str, Any]:
    n = len(buffer)
    cols = list(zip(*buffer, strict=True)) if buffer else [()] * len(_FIELDS)
    out: dict[str, Any] = {}
    for field, col in zip(_FIELDS, cols, strict=True):
        if field in ("s", "s1", "sn"):
            out[f"{name}.{field}"] = np.array(col, dtype=np.float64).reshape(n, width)
        elif field in ("d1", "dn"):
            out[f"{name}.{field}"] = np.array(col, dtype=bool).reshape(n)
        elif field in ("a", "k"):
            out[f"{name}.{field}"] = np.array(col, dtype=np.int64).reshape(n)
        else:
            out[f"{name}.{field}"] = np.array(col, dtype=np.float64).reshape(n)
    return out


def _unpack(
    name: str, state: Mapping[str, Any], width: int, actions: int
) -> list[tuple[Array, int, float, Array, bool, float, Array, bool, int]]:
    cols = {}
    for field in _FIELDS:
        key = f"{name}.{field}"
        if key not in state:
            raise PolicyError(f"dqfd state lacks '{key}'")
        cols[field] = np.asarray(state[key])
    n = len(cols["a"])
    for field, col in cols.items():
        wide = field in ("s", "s1", "sn")
        if col.shape != ((n, width) if wide else (n,)):
            raise PolicyError(f"dqfd state's '{name}.{field}' has shape {col.shape}")
        if col.dtype.kind == "f" and not np.all(np.isfinite(col)):
            raise PolicyError(f"dqfd state's '{name}.{field}' has values that are not finite")
    if n and (cols["a"].min() < 0 or cols["a"].max() >= actions):
        raise PolicyError(f"dqfd state's '{name}.a' names parts that are not options")
    return [
        (
            cols["s"][i].astype(np.float64), int(cols["a"][i]), float(cols["r"][i]),
            cols["s1"][i].astype(np.float64), bool(cols["d1"][i]), float(cols["ret"][i]),
            cols["sn"][i].astype(np.float64), bool(cols["dn"][i]), int(cols["k"][i]),
        )
        for i in range(n)
    ]  # fmt: skip
