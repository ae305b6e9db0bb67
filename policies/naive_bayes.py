"""The naive Bayes intention baseline of MRLC (papers/004, Sec. 4.3.3, Eq. 6).

The intention with the highest posterior given the perceived modalities X = (x_1, ..., x_M):
P(w_j | X) = prod_k P(x_k | w_j) P(w_j) / sum_n prod_k P(x_k | w_n) P(w_n) (Eq. 6). It learns
from the same feedback as the Double-DQN (:mod:`hrc.policies.ddqn`), so that the two compare on
the same people and seeds::

    nb = NaiveBayes(np.random.default_rng(0))
    d = nb.act({"speech": 4, "body": 2, "hand": 5}, ["stop", "give_block", ...])
    nb.learn(d, 10.0)        # approved: (X, the chosen intention) is one more labelled example

Readings where the paper is silent (it does not say how the baseline was trained):

- A positive reward (Eq. 2: approval or silence) makes (X, chosen intention) a labelled example;
  a negative one says only which intention it was *not* and teaches nothing (naive Bayes counts
  labelled examples; the paper's baseline has no other way to use a rejection).
- The probabilities are counts with Laplace smoothing ``smoothing`` (1: add-one, the textbook
  default), so that an unseen value does not zero a posterior; with no examples every posterior
  is equal and the choice is uniform among the ties.
- It explores like the Double-DQN, a random intention with probability ``epsilon``: without it
  an untaught baseline that is never approved would never collect an example.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .ddqn import CLASSES, FEATURES, class_numbers, modalities
from .policy import Decision, Param, Policy, PolicyError, first_options


class NaiveBayes(Policy):
    """Eq. 6 of MRLC: the most probable intention given the modalities, counts learned from approval."""

    kind = "naive_bayes"
    state_version = 1
    params = (
        Param("smoothing", float, 1.0, "Laplace smoothing of the counts (1: add-one)", minimum=0.0),
        Param("epsilon", float, 0.1, "the chance of a random intention, as the ddqn's", minimum=0.0),
        Param("features", list, list(FEATURES), "the observation's keys"),
        Param("classes", list, list(CLASSES), "each feature's number of classes (1..n; 0: none)"),
        Param("frozen", bool, False, "test mode: the most probable intention always, learns nothing"),
    )

    def __init__(self, rng: np.random.Generator | None = None, **config: Any):
        super().__init__(rng, **config)
        if self.config["epsilon"] > 1:
            raise PolicyError("parameter 'epsilon' of policy kind 'naive_bayes' must be <= 1")
        self.features, self.classes = modalities(self.kind, self.config["features"], self.config["classes"])
        self.options: tuple[str, ...] = ()
        self.prior = np.zeros(0)  # N(w_j): approved examples per intention
        self.counts: list[NDArray[np.float64]] = []  # per feature: N(x_k = v, w_j), shape (n + 1, J)

    def posterior(self, observation: Mapping[str, Any]) -> NDArray[np.float64]:
        """Eq. 6: P(w_j | X) for every intention j."""
        x = self._values(observation)
        a, total = self.config["smoothing"], self.prior.sum()
        joint = (self.prior + a) / (total + a * len(self.options))  # P(w_j)
        for k, v in enumerate(x):
            n_values = self.classes[k] + 1
            joint = joint * (self.counts[k][v] + a) / (self.prior + a * n_values)  # P(x_k | w_j)
        norm = joint.sum()
        if norm <= 0.0:  # smoothing 0 and nothing seen: no evidence for any intention
            return np.full(len(self.options), 1.0 / len(self.options))
        return joint / norm  # Eq. 6's denominator: sum_n prod_k P(x_k | w_n) P(w_n)

    def act(self, observation: Mapping[str, Any], options: Sequence[str]) -> Decision:
        self._tables(options)
        p = self.posterior(observation)
        explored = not self.config["frozen"] and bool(self.rng.random() < self.config["epsilon"])
        if explored:
            j = int(self.rng.integers(len(self.options)))
        else:
            best = np.flatnonzero(p == p.max())  # Eq. 6: the most probable; ties at random
            j = int(self.rng.choice(best))
        return Decision(
            option=self.options[j],
            options=self.options,
            observation={k: observation[k] for k in self.features},
            values={o: float(v) for o, v in zip(self.options, p, strict=True)},
            explored=explored,
        )

    def learn(
        self, decision: Decision, reward: float, next_observation: Mapping[str, Any] | None = None
    ) -> dict[str, Any]:
        if not self.options or decision.option not in self.options:
            raise PolicyError(
                f"naive_bayes asked to learn a decision {decision.option!r} it cannot have made"
            )
        if self.config["frozen"] or reward <= 0:
            return {"learned": False}  # a rejection names no intention: nothing to count
        j = self.options.index(decision.option)
        self.prior[j] += 1
        for k, v in enumerate(self._values(decision.observation)):
            self.counts[k][v, j] += 1
        return {"learned": True}

    def state(self) -> dict[str, Any]:
        out: dict[str, Any] = {"options": list(self.options), "prior": self.prior.copy()}
        for k, table in enumerate(self.counts):
            out[f"counts_{k}"] = table.copy()
        return out

    def load(self, state: Mapping[str, Any]) -> None:
        options = list(state.get("options", []))
        if not options:
            return
        self.options = ()
        self._tables(options)
        prior = np.asarray(state.get("prior", np.empty(0)), dtype=np.float64)
        if prior.shape != self.prior.shape or np.any(prior < 0) or not np.all(np.isfinite(prior)):
            raise PolicyError(f"naive_bayes state's 'prior' must be {len(options)} counts >= 0")
        counts = []
        for k, like in enumerate(self.counts):
            table = np.asarray(state.get(f"counts_{k}", np.empty(0)), dtype=np.float64)
            if table.shape != like.shape or np.any(table < 0) or not np.all(np.isfinite(table)):
                raise PolicyError(f"naive_bayes state's 'counts_{k}' must be counts of shape {like.shape}")
            counts.append(table)
        self.prior, self.counts = prior, counts

    def fit(self, examples: Sequence[tuple[Mapping[str, Any], str]], options: Sequence[str]) -> None:
        """Count labelled ``examples`` — (observation, intention) pairs, e.g. the questionnaire's
        answers (MRLC Sec. 4.3.1, Table 3) — into the tables, from empty: Eq. 6's P(w_j) and
        P(x_k | w_j) are their frequencies (with the smoothing).

        >>> nb = NaiveBayes(np.random.default_rng(0), frozen=True)
        >>> give, stop = {"speech": 4, "body": 2, "hand": 1}, {"speech": 1, "body": 1, "hand": 3}
        >>> answers = [(give, "give"), (stop, "stop")]
        >>> nb.fit(answers, ["stop", "give"])
        >>> nb.act({"speech": 4, "body": 2, "hand": 0}, ["stop", "give"]).option
        'give'
        """
        self.options = ()
        self._tables(options)
        for observation, intention in examples:
            if intention not in self.options:
                raise PolicyError(
                    f"naive_bayes: an example names {intention!r}, not one of {list(self.options)}"
                )
            j = self.options.index(intention)
            self.prior[j] += 1
            for k, v in enumerate(self._values(observation)):
                self.counts[k][v, j] += 1

    def _tables(self, options: Sequence[str]) -> None:
        if not first_options(self.kind, self.options, options, "intentions"):
            return
        options = tuple(options)
        self.options = options
        self.prior = np.zeros(len(options))
        self.counts = [np.zeros((n + 1, len(options))) for n in self.classes]

    def _values(self, observation: Mapping[str, Any]) -> list[int]:
        return class_numbers(observation, self.features, self.classes)
