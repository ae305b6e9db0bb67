"""MRLC's participants calibrated to the paper (issue 26): the Bayes ceiling of a profile, the
questionnaire naive Bayes is fitted to, the replay memory a new user meets, Eq. 2 at 0.5."""

from __future__ import annotations

import doctest
from collections import Counter
from pathlib import Path

import numpy as np
import pytest

import hrc.orchestrator.hri.mrlc_participant as mrlc_participant
import hrc.policies.ddqn as ddqn
import hrc.policies.naive_bayes as naive_bayes
from hrc.orchestrator.experiments import make_setup
from hrc.orchestrator.hri.mrlc_participant import bayes_ceiling, modality_chances, questionnaire
from hrc.orchestrator.hri.participant import open_participant, profiles_dir
from hrc.orchestrator.hri.perception import keyword_class
from hrc.orchestrator.treefile import load_tree
from hrc.policies.ddqn import INTENTIONS, Ddqn, feedback_reward, without_memory
from hrc.policies.naive_bayes import NaiveBayes
from hrc.policies.policy import PolicyError

KEYWORDS = load_tree("jenga_tower").blackboard["keywords"]


def test_the_doctests_hold():
    """The worked examples: a two-intention ceiling of 0.8 and 0.9 by hand, the questionnaire's
    modes, Eq. 2 at 0.5, the memory emptied, naive Bayes fitted."""
    for module in (mrlc_participant, ddqn, naive_bayes):
        failed, tried = doctest.testmod(module)
        assert tried > 0 and failed == 0, module.__name__


def test_eq2_reads_a_neutral_sentence_as_fig7_does():
    assert feedback_reward(0.5) == 10.0  # "That is it" (VADER 0.5) is positive in Fig. 7
    assert feedback_reward(0.5, neutral="negative") == -10.0  # the ablation: only "> 0.5" approves
    assert feedback_reward(0.49) == -10.0 and feedback_reward(0.51) == 10.0
    with pytest.raises(PolicyError, match="neutral"):
        feedback_reward(0.5, neutral="maybe")


def test_what_the_robot_perceives_matches_the_participants_own_draws():
    """modality_chances against 20,000 draws of the participant: the same keyword classes and the
    same classifier reads (within 0.015)."""
    person = open_participant("mrlc_06")
    person.reset(seed=4)
    for intention in ("pick_block", "put_on_tower"):
        chances = modality_chances(person.profile, intention, KEYWORDS)
        draws = []
        for _ in range(20_000):
            shown = person.express(intention)
            draws.append(
                (
                    keyword_class(shown["utterance"], KEYWORDS),
                    person.recognised("body", shown["body"]),
                    person.recognised("hand", shown["hand"]),
                )
            )
        for k, modality in enumerate(("speech", "body", "hand")):
            seen = Counter(d[k] for d in draws)
            for c in set(seen) | set(chances[modality]):
                assert seen[c] / len(draws) == pytest.approx(chances[modality].get(c, 0.0), abs=0.015)


def test_the_bayes_ceiling_is_what_the_best_rule_on_s_scores():
    """The ceiling's rule — the most probable intention for each s — applied to draws of the
    person scores the ceiling; a rule that ignores the hand gesture scores less."""
    person = open_participant("mrlc_10")
    prior = {"give_block": 30, "pick_block": 30, "take_from_user": 30, "stop": 2, "put_on_tower": 8}
    ceiling = bayes_ceiling(person.profile, KEYWORDS, prior)
    table: dict[tuple[int, int, int], dict[str, float]] = {}
    for i, n in prior.items():
        ch = modality_chances(person.profile, i, KEYWORDS)
        for m1, p1 in ch["speech"].items():
            for m2, p2 in ch["body"].items():
                for m3, p3 in ch["hand"].items():
                    table.setdefault((m1, m2, m3), {})[i] = n * p1 * p2 * p3
    best = {s: max(cell, key=cell.__getitem__) for s, cell in table.items()}
    rng = np.random.default_rng(0)
    person.reset(seed=9)
    names = list(prior)
    weights = np.array([prior[i] for i in names], dtype=float) / sum(prior.values())
    right = 0
    n = 20_000
    for _ in range(n):
        meant = names[int(rng.choice(len(names), p=weights))]
        shown = person.express(meant)
        s = (
            keyword_class(shown["utterance"], KEYWORDS),
            person.recognised("body", shown["body"]),
            person.recognised("hand", shown["hand"]),
        )
        right += best[s] == meant
    assert right / n == pytest.approx(ceiling, abs=0.01)
    assert 0.5 < ceiling < 1.0


def test_naive_bayes_fitted_to_the_questionnaires_reads_their_answers():
    people = [open_participant(f"mrlc_{k:02d}") for k in range(1, 11)]
    answers = [a for p in people for a in questionnaire(p.profile, KEYWORDS)]
    assert len(answers) == 60 and Counter(i for _, i in answers) == dict.fromkeys(INTENTIONS, 10)
    first = questionnaire(people[0].profile, KEYWORDS)
    assert first[1] == ({"speech": 4, "body": 2, "hand": 1}, "give_block")  # mrlc_01's Table 3 row
    nb = NaiveBayes(np.random.default_rng(0), frozen=True)
    nb.fit(answers, INTENTIONS)
    assert nb.prior.tolist() == [10.0] * 6
    right = np.mean([nb.act(obs, INTENTIONS).option == i for obs, i in answers])
    assert 0.8 < right <= 1.0  # the answers it was fitted on; the people differ where Fig. 8 says
    with pytest.raises(PolicyError, match="names 'fly'"):
        nb.fit([({"speech": 0, "body": 0, "hand": 0}, "fly")], INTENTIONS)


def test_a_new_users_learner_keeps_its_networks_and_starts_an_empty_memory():
    learner = Ddqn(np.random.default_rng(1))
    rng = np.random.default_rng(2)
    for _ in range(40):
        seen = {"speech": int(rng.integers(8)), "body": int(rng.integers(5)), "hand": int(rng.integers(6))}
        d = learner.act(seen, INTENTIONS)
        learner.learn(d, 10.0, seen)
    state = learner.state()
    emptied = without_memory(state)
    assert emptied["stored"] == 0 and not emptied["memory_s"].any() and not emptied["memory_r"].any()
    assert emptied["learn_steps"] == state["learn_steps"] == 40
    assert all(np.array_equal(emptied[k], state[k]) for k in state if k.startswith("q_eval."))
    fresh = Ddqn(np.random.default_rng(1))
    fresh.load(emptied)
    assert fresh.stored == 0 and fresh.learn_steps == 40


def test_a_profile_that_departs_from_the_calibration_is_named_and_recorded(caplog):
    """--participants with the old mrlc_07: a warning at each misread sentence, in the log and in
    the run's participants (figures.json records them); a calibrated profile has none."""
    old = Path(__file__).parents[1] / "docs" / "ablations" / "profiles" / "mrlc_before_26" / "mrlc_07.yaml"
    with caplog.at_level("WARNING", logger="hrc.experiments"):
        setup = make_setup("mrlc", quick=True, participants=[old, profiles_dir() / "mrlc_01.yaml"])
    departures, calibrated = (p["calibration"] for p in setup.provenance())
    assert len(departures) == 2 and calibrated == []
    assert all(str(old) in d and ": warning: feedback.negative" in d for d in departures)
    assert [r.getMessage() for r in caplog.records if r.name == "hrc.experiments"] == departures
