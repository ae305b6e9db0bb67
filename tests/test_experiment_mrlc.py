"""``hrc experiment mrlc``: the MRLC paper's three protocols end to end through the CLI (on a
budget small enough for CI), judged against what the person meant."""

from __future__ import annotations

import pytest
from cli_run import tiny_experiment
from golden import same_as_saved

from hrc.orchestrator.experiments import ParticipantFile, mrlc
from hrc.orchestrator.hri.participant import profiles_dir
from hrc.orchestrator.treefile import load_tree

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
TINY = {
    "budgets": (8, 16),
    "tests": 6,
    "new_user_pretrain": 8,
    "new_user_budgets": (8,),
    "new_users": 1,
    "compare_budgets": (8,),
    "compare_pairs": 1,
    "dynamic_tests": 1,
    "other_encodings": ("one_hot",),
    "period_s": 0.1,
    "new_user_memory": "emptied",
    "memory_ablation": "kept",
    "naive_bayes_fit": "questionnaire",
    "naive_bayes_ablation": ("online", "questionnaire_others"),
}


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    out, folder = tmp_path_factory.mktemp("mrlc"), tmp_path_factory.mktemp("people")
    files = []
    for name in ("mrlc_01", "mrlc_03"):
        files.append(folder / f"{name}.yaml")
        files[-1].write_text((profiles_dir() / f"{name}.yaml").read_text())
    return tiny_experiment(mrlc, TINY, out, files)


def test_the_three_protocols_write_their_figures_per_participant_and_seed(tiny_run):
    code, out, figures = tiny_run
    assert code == 0 and figures["seeds"] == [0, 1]
    assert set(figures["per_participant"]) == {"mrlc_01", "mrlc_03"}
    for p in figures["per_participant"].values():
        for b in ("8", "16"):
            cell = p["success"][b]
            assert cell["n"] == 2 and 0.0 <= cell["mean"] <= 1.0 and cell["sd"] >= 0.0
    assert set(figures["encodings"]) == {"one_hot"}
    assert set(figures["new_user"]["pooled"]) == {"0", "8"}
    assert set(figures["comparison"]) >= {"ddqn", "naive_bayes"}
    assert {"success_rate_at_16", "new_user_success_rate_at_8", "ddqn_accuracy_at_8"} <= set(figures)
    assert figures["hyperparameters"]["learners"]["ddqn"]["hidden"] == 50
    for name in figures["figures"]:
        assert (out / name).read_bytes().startswith(PNG_MAGIC)
    for check in figures["dynamic_check"].values():
        assert check["dynamic_tests"] == 1 and check["kinematic_tests"] == 6


def test_every_test_is_judged_by_what_the_person_meant(tiny_run):
    _, _, figures = tiny_run
    for run in figures["sessions"]["budgets"]:
        for t in run["tests"].values():
            wrong = sum(t["wrong"].values())
            assert t["tests"] == 6 and sum(t["meant"].values()) == 6
            assert t["success"] == pytest.approx(1 - wrong / 6)  # right = acted on the meant intention


def test_learning_snapshots_at_exactly_the_budgets():
    tree = load_tree("jenga_tower")
    person = ParticipantFile("mrlc_02", profiles_dir() / "mrlc_02.yaml", "")
    learned = mrlc.learn(tree, person, 4, (5, 12))
    assert learned["steps"] >= 12  # the tower in progress at step 12 is finished
    assert [learned["snapshots"][b]["learn_steps"] for b in (5, 12)] == [5, 12]
    assert [learned["snapshots"][b]["stored"] for b in (5, 12)] == [5, 12]


def test_the_papers_silent_choices_and_their_ablations_are_both_run(tiny_run):
    """Issue 26: the new user's memory emptied (kept: the ablation), naive Bayes fitted to the
    questionnaires and tested frozen (online, others' questionnaires: ablations), the Bayes ceiling."""
    figures = tiny_run[2]
    assert figures["new_user"]["memory"] == "emptied"
    assert set(figures["ablations"]["new_user_memory"]) == {"kept"}
    assert figures["comparison"]["how"] == {"ddqn": "emptied", "naive_bayes": "questionnaire"}
    assert set(figures["ablations"]["comparison"]) == {
        "ddqn_kept", "naive_bayes_online", "naive_bayes_questionnaire_others",
    }  # fmt: skip
    runs = {
        (r["kind"], r["how"]): r
        for r in figures["sessions"]["compare"] + figures["sessions"]["compare_ablation"]
    }
    assert runs[("naive_bayes", "questionnaire")]["questionnaires"] == ["mrlc_01", "mrlc_03"]
    assert runs[("naive_bayes", "questionnaire_others")]["questionnaires"] == []  # the pair is everyone
    for name in ("mrlc_01", "mrlc_03"):
        ceiling = figures["per_participant"][name]["bayes_ceiling"]
        assert ceiling["n"] == 2 and 0.5 < ceiling["mean"] <= 1.0
    assert figures["bayes_ceiling"]["n"] == 2
    assert all(p["calibration"] == [] for p in figures["participants"])


def test_the_figures_are_the_ones_saved_before_the_runner_changed(tiny_run):
    """The same seeds give the same figures as the code before the experiment runner (issue 25)."""
    assert same_as_saved("mrlc", tiny_run[2]) == []
