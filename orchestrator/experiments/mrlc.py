"""The MRLC paper's protocols (papers/004, Sec. 4.3): the Double DQN learning a person's habits,
facing a new person, and against naive Bayes.

``hrc experiment mrlc --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs
``trees/jenga_tower.yaml`` headless: every learning step and every test is a round of the tree
— the person means an intention and expresses it, the policy chooses a branch, the robot's
share runs as real skills in the kinematic MuJoCo world, the person answers (Eq. 2) — tower
after tower until the protocol has the steps it needs. A learning step is one decision and its
reward (Algorithm 1's loop); a test is one round with the learned parameters frozen
(``frozen: true``: greedy, no learning), judged by whether the robot acted on the intention the
person *meant* — which the person model keeps and the learner never reads (``success``); the
paper's own measure, positive feedback (Eq. 5; silence counts as approval), is reported beside
it (``feedback_positive``).

(a) **Learning budgets** (Table 4, Fig. 9): per participant and seed, one learner learns from
    scratch; at each budget of ``budgets`` (full: 400, 550, 700, 850, 1000 steps) its
    parameters are copied and tested ``tests`` times (full: 100) with learning frozen. The
    paper had one group of two people per budget; here every person is tested at every budget
    (the budgets are nested in one learning run, the tests never feed it). The same runs again
    with each of ``other_encodings`` as the state (``one_hot``: one block per modality instead of
    the paper's s = [m1, m2, m3]), to show what the state's form costs (``encodings``).
(b) **A new user** (Table 5, Fig. 10): per seed, the learner learns one person (B) for
    ``new_user_pretrain`` steps (full: 800); then, for each of ``new_users`` other people (C),
    from that same learner, it is tested at once (0) and after each of ``new_user_budgets``
    steps with the new person (full: 400, 600, 800, 1000).
(c) **DDQN against naive Bayes** (Fig. 11): per seed, one pair of people (seed k: the k-th of
    ``compare_pairs`` pairs, the paper's groups D1-D5), each learner (the tree's ``ddqn`` and
    ``naive_bayes``, Eq. 6) learns user #1 from scratch, is tested at ``compare_budgets`` (full:
    300, 500, 700), then goes on with user #2, tested at the same counts of user #2's steps.

The learning and test runs use kinematic physics with a control period of ``period_s``; in each
protocol one test phase is run again in dynamic physics (``dynamic_tests`` rounds) from the same
learned parameters, and the figures give both success rates.

``figures.json``: ``per_participant`` (a), ``new_user`` (b), ``comparison`` (c) — each with
mean and sd over seeds; the headline figures ``success_rate_at_850``, ``success_rate_at_1000``,
``new_user_success_rate_at_800``, ``ddqn_accuracy_at_700``, ``naive_bayes_accuracy_at_700``
beside the paper's (``paper``); ``seeds``, ``participants``, ``hyperparameters`` (the tree's
policy parameters, the protocol's settings); plots ``fig9_success.png``, ``fig10_new_user.png``,
``fig11_ddqn_vs_naive_bayes.png``.

The experiment is this module (its settings, ``run``, ``summary`` and the units it runs) and three
beside it, whose names it re-exports: :mod:`~hrc.orchestrator.experiments.mrlc_learning` (a
learning run and a test phase of the tree), :mod:`~hrc.orchestrator.experiments.mrlc_figures`
(the figures over seeds, the paper's) and :mod:`~hrc.orchestrator.experiments.mrlc_plots`. From
Python::

    from hrc.orchestrator.experiments import run_experiment
    figures = run_experiment("mrlc", Path("out"), quick=True)
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from hrc.errors import UsageError
from hrc.orchestrator.experiments import ParticipantFile, stats
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.policyset import policy_specs
from hrc.orchestrator.treefile import load_tree

from .mrlc_figures import (
    LEARNERS,
    PAPER,
    _ablations,
    _ceilings,
    _comparison,
    _hyperparameters,
    _new_user,
    _per_participant,
    _pooled_budgets,
    _short,
    _without_state,
)
from .mrlc_learning import POLICY, TREE, _test_seed, fitted_naive_bayes, learn, test, variant
from .mrlc_plots import _plot_fig9, _plot_fig10, _plot_fig11

__all__ = [
    "LEARNERS",
    "MODEL",
    "PAPER",
    "POLICY",
    "PROFILES",
    "SEEDS",
    "SETTINGS",
    "TREE",
    "fitted_naive_bayes",
    "learn",
    "run",
    "summary",
    "test",
    "variant",
]


MODEL = "mrlc"
PROFILES = tuple(f"mrlc_{k:02d}" for k in range(1, 11))
SEEDS = {"quick": 2, "full": 5}
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {
        "budgets": (50, 100),
        "tests": 20,
        "new_user_pretrain": 50,
        "new_user_budgets": (50, 100),
        "new_users": 1,
        "compare_budgets": (50, 100),
        "compare_pairs": 1,
        "dynamic_tests": 2,
        "other_encodings": ("one_hot",),
        "period_s": 0.1,
        **{
            "new_user_memory": "emptied",
            "memory_ablation": "kept",
            "naive_bayes_fit": "questionnaire",
            "naive_bayes_ablation": ("online", "questionnaire_others"),
        },
    },
    "full": {
        "budgets": (400, 550, 700, 850, 1000),
        "tests": 100,
        "new_user_pretrain": 800,
        "new_user_budgets": (400, 600, 800, 1000),
        "new_users": 4,
        "compare_budgets": (300, 500, 700),
        "compare_pairs": 5,
        "dynamic_tests": 100,
        "other_encodings": ("one_hot",),
        "period_s": 0.1,
        # What happens to the replay memory when the user changes (b, c): Algorithm 1
        # (papers/004 line 160) starts with "Initialize: ... memory M, ... load θ" — a new user
        # starts a new run of it, with the learned θ and an empty memory. The run before issue 26
        # kept the memory; that is the ablation.
        "new_user_memory": "emptied",
        "memory_ablation": "kept",
        # How naive Bayes (c) is trained: the paper says nothing of it learning; its Fig. 11 curve
        # is near 70 % from the first test (line 308, 72.4 % at 300; line 325, 69.7 % for user #2),
        # and "a questionnaire was distributed to the experimenters before the formal experiment"
        # (line 191, Table 3: each one's keyword, body and hand gesture per intention). So it is
        # fitted before the test on the questionnaires of every participant of the run, and
        # tested frozen. Learning online from approvals (the run before issue 26) is an ablation;
        # so is fitting on the questionnaires of the others only (the pair tested left out).
        "naive_bayes_fit": "questionnaire",
        "naive_bayes_ablation": ("online", "questionnaire_others"),
    },
}


# -- the protocols, one job each (run in worker processes) --------------------------------------


def _budgets_job(
    person: ParticipantFile, seed: int, settings: Mapping[str, Any], encoding: str | None = None
) -> dict[str, Any]:
    """(a): one person, one seed: learn to every budget, test each (``encoding``: the ddqn's state
    encoding instead of the tree's)."""
    tree = load_tree(TREE)
    if encoding is not None:
        tree = variant(tree, encoding=encoding)
    period = settings["period_s"]
    learned = learn(tree, person, seed, settings["budgets"], period_s=period)
    tests = {
        b: test(
            tree, person, _test_seed(seed, k), learned["snapshots"][b], settings["tests"], period_s=period
        )
        for k, b in enumerate(settings["budgets"])
    }
    last = max(settings["budgets"])
    return {
        "person": person.name,
        "seed": seed,
        "encoding": encoding or policy_specs(tree)[POLICY].params.get("encoding", "numbers"),
        "learning_success": learned["learning_success"],
        "tests": {str(b): t for b, t in tests.items()},
        "last_state": learned["snapshots"][last],
    }


def _new_user_job(
    first: ParticipantFile,
    others: Sequence[ParticipantFile],
    seed: int,
    settings: Mapping[str, Any],
    memory: str | None = None,
) -> dict[str, Any]:
    """(b): learn ``first`` (B), then each of ``others`` (C) from that learner (its replay memory
    ``memory``: emptied or kept; default the protocol's ``new_user_memory``)."""
    memory = memory or settings["new_user_memory"]
    tree = load_tree(TREE)
    period = settings["period_s"]
    b_steps = settings["new_user_pretrain"]
    base = learn(tree, first, seed, (b_steps,), period_s=period)["snapshots"][b_steps]
    budgets = (0, *settings["new_user_budgets"])
    out: dict[str, Any] = {"first": first.name, "seed": seed, "memory": memory, "new_users": {}}
    for j, person in enumerate(others):
        learned = learn(
            tree, person, seed + 100 * (j + 1), budgets, start=base, period_s=period, memory=memory
        )
        out["new_users"][person.name] = {
            str(b): test(
                tree, person, _test_seed(seed, 10 * (j + 1) + k), learned["snapshots"][b],
                settings["tests"], period_s=period,
            )
            for k, b in enumerate(budgets)
        }  # fmt: skip
        if j == 0:
            out["last_state"] = learned["snapshots"][max(budgets)]
            out["last_person"] = person.name
    return out


def _compare_job(
    pair: tuple[ParticipantFile, ParticipantFile],
    kind: str,
    seed: int,
    settings: Mapping[str, Any],
    how: str | None = None,
    everyone: Sequence[ParticipantFile] = (),
) -> dict[str, Any]:
    """(c): one learner kind, user #1, then user #2 from where it got. ``how``: for ``ddqn``, its
    memory at the switch (``emptied`` or ``kept``; default ``new_user_memory``), learning user #1
    from scratch; for ``naive_bayes``, ``questionnaire`` (fitted before the test on the
    questionnaires of ``everyone``, then tested frozen) or ``online`` (learning from approvals as
    the ddqn learns from feedback; default ``naive_bayes_fit``)."""
    tree = variant(load_tree(TREE), kind)
    period = settings["period_s"]
    budgets = settings["compare_budgets"]
    how = how or (settings["new_user_memory"] if kind == "ddqn" else settings["naive_bayes_fit"])
    out: dict[str, Any] = {
        "kind": kind, "how": how, "seed": seed, "users": [p.name for p in pair], "tests": [],
    }  # fmt: skip
    if how in ("questionnaire", "questionnaire_others"):
        answered = [p for p in everyone if how == "questionnaire" or p not in pair]
        fitted = fitted_naive_bayes(tree, answered)
        for u, person in enumerate(pair):
            out["tests"].append(
                {
                    str(b): test(
                        tree, person, _test_seed(seed, 50 + 10 * u + k), fitted, settings["tests"],
                        period_s=period,
                    )
                    for k, b in enumerate(budgets)
                }
            )  # fmt: skip
        out["last_state"] = fitted
        out["questionnaires"] = [p.name for p in answered]
        return out
    start: Mapping[str, Any] | None = None
    for u, person in enumerate(pair):
        learned = learn(
            tree, person, seed + 500 * u, budgets, start=start, period_s=period,
            memory=how if kind == "ddqn" else "kept",
        )  # fmt: skip
        out["tests"].append(
            {
                str(b): test(
                    tree, person, _test_seed(seed, 50 + 10 * u + k), learned["snapshots"][b],
                    settings["tests"], period_s=period,
                )
                for k, b in enumerate(budgets)
            }
        )  # fmt: skip
        start = learned["snapshots"][max(budgets)]
    out["last_state"] = start
    return out


def _dynamic_job(
    kind: str | None, person: ParticipantFile, seed: int, state: Mapping[str, Any], tests: int
) -> dict[str, Any]:
    """The same frozen parameters tested in dynamic (contact) physics."""
    tree = variant(load_tree(TREE), kind)
    return test(tree, person, seed, state, tests, physics="dynamic", period_s=0.02)


# -- the experiment ------------------------------------------------------------------------------


def run(ctx: ExperimentRun) -> dict[str, Any]:
    """Run the three protocols (a unit per person and seed, per new-user chain, per learner and
    pair) into ``ctx.out``, then the dynamic check; returns the figures."""
    setup, out = ctx.setup, ctx.out
    settings = SETTINGS[setup.mode]
    seeds = list(setup.seeds)
    people = list(setup.participants)
    if len(people) < 2:
        raise UsageError("the mrlc experiment needs at least two participants (a new user; pairs)")
    tree = load_tree(TREE)
    units: list[Unit] = []
    for person in people:
        for s in seeds:
            units.append(
                Unit(f"budgets-{person.name}-seed{s}", _budgets_job, (person, s, settings), person.name, s)
            )
            for encoding in settings["other_encodings"]:
                units.append(
                    Unit(
                        f"encoding-{encoding}-{person.name}-seed{s}",
                        _budgets_job,
                        (person, s, settings, encoding),
                        person.name,
                        s,
                    )
                )
    for i, s in enumerate(seeds):
        first = people[i % len(people)]
        others = [
            people[(i + 1 + k) % len(people)] for k in range(min(settings["new_users"], len(people) - 1))
        ]
        units.append(Unit(f"new_user-seed{s}", _new_user_job, (first, others, s, settings), first.name, s))
        ablation = settings["memory_ablation"]
        units.append(
            Unit(
                f"new_user_{ablation}-seed{s}", _new_user_job, (first, others, s, settings, ablation),
                first.name, s,
            )
        )  # fmt: skip
    pairs = [
        (people[2 * k % len(people)], people[(2 * k + 1) % len(people)])
        for k in range(settings["compare_pairs"])
    ]
    for i, s in enumerate(seeds):  # seed k compares the learners on pair k (the paper's group D_k)
        pair = pairs[i % len(pairs)]
        for kind in LEARNERS:
            units.append(
                Unit(
                    f"compare-{kind}-seed{s}", _compare_job, (pair, kind, s, settings, None, people),
                    pair[0].name, s,
                )
            )  # fmt: skip
        for kind, how in _ablations(settings):
            units.append(
                Unit(
                    f"compare_ablation-{kind}_{how}-seed{s}", _compare_job,
                    (pair, kind, s, settings, how, people), pair[0].name, s,
                )
            )  # fmt: skip
    results = list(zip([u.key.split("-", 1)[0] for u in units], ctx.run_units(units, 0.0, 0.9), strict=True))

    budgets_runs = [r for name, r in results if name == "budgets"]
    encoding_runs = [r for name, r in results if name == "encoding"]
    new_user_runs = [r for name, r in results if name == "new_user"]
    new_user_ablation = [r for name, r in results if name == f"new_user_{settings['memory_ablation']}"]
    compare_runs = [r for name, r in results if name == "compare"]
    compare_ablation = [r for name, r in results if name == "compare_ablation"]

    # The dynamic sample: one test phase per protocol again in contact physics.
    n_dyn = settings["dynamic_tests"]
    a0, b0 = budgets_runs[0], new_user_runs[0]
    c0 = next(r for r in compare_runs if r["kind"] == "ddqn")
    by_name = {p.name: p for p in people}
    dyn_jobs = [
        (
            "budgets",
            _dynamic_job,
            (None, by_name[a0["person"]], _test_seed(a0["seed"], 90), a0["last_state"]),
        ),
        (
            "new_user",
            _dynamic_job,
            (None, by_name[b0["last_person"]], _test_seed(b0["seed"], 91), b0["last_state"]),
        ),
        (
            "compare",
            _dynamic_job,
            ("ddqn", by_name[c0["users"][1]], _test_seed(c0["seed"], 92), c0["last_state"]),
        ),
    ]
    dyn_units = [Unit(f"dynamic-{name}", fn, (*args, n_dyn), args[1].name) for name, fn, args in dyn_jobs]
    dynamic = {
        u.key.split("-", 1)[1]: r for u, r in zip(dyn_units, ctx.run_units(dyn_units, 0.9, 1.0), strict=True)
    }
    last_a, last_b, last_c = (
        max(settings["budgets"]), max(settings["new_user_budgets"]), max(settings["compare_budgets"])
    )  # fmt: skip
    kinematic = {
        "budgets": a0["tests"][str(last_a)],
        "new_user": b0["new_users"][b0["last_person"]][str(last_b)],
        "compare": c0["tests"][1][str(last_c)],
    }
    dynamic_check = {
        name: {
            "what": what,
            "kinematic_success": kinematic[name]["success"],
            "kinematic_tests": kinematic[name]["tests"],
            "dynamic_success": dynamic[name]["success"],
            "dynamic_tests": dynamic[name]["tests"],
        }
        for name, what in (
            ("budgets", f"{a0['person']}, seed {a0['seed']}, after {last_a} steps"),
            ("new_user", f"{b0['last_person']} after {b0['first']}, seed {b0['seed']}, {last_b} steps"),
            ("compare", f"ddqn, {c0['users'][1]} (user #2), seed {c0['seed']}, {last_c} steps"),
        )
    }

    per_participant = _per_participant(budgets_runs, settings["budgets"])
    ceilings = _ceilings(tree, people, budgets_runs, max(settings["budgets"]))
    for name, ceiling in ceilings.items():
        per_participant[name]["bayes_ceiling"] = ceiling
    new_user = _new_user(new_user_runs, (0, *settings["new_user_budgets"]))
    comparison = _comparison(compare_runs, settings["compare_budgets"])
    ablation_comparison = {
        f"{kind}_{how}": _comparison(
            [r for r in compare_ablation if r["how"] == how], settings["compare_budgets"], (kind,)
        )[kind]
        for kind, how in _ablations(settings)
    }
    figures: dict[str, Any] = {
        "hyperparameters": _hyperparameters(tree, settings),
        "per_participant": per_participant,
        "success_rate": _pooled_budgets(budgets_runs, settings["budgets"]),
        "encodings": {
            encoding: {
                "success_rate": _pooled_budgets(mine, settings["budgets"]),
                "per_participant": _per_participant(mine, settings["budgets"]),
            }
            for encoding in settings["other_encodings"]
            if (mine := [r for r in encoding_runs if r["encoding"] == encoding])
        },
        "bayes_ceiling": stats([c["mean"] for c in ceilings.values()]),
        "below_paper_ceiling": sorted(
            name for name, c in ceilings.items() if c["mean"] < PAPER["success_rate_at_850"]
        ),
        "new_user": new_user,
        "comparison": comparison,
        "ablations": {
            "new_user_memory": {
                settings["memory_ablation"]: _new_user(new_user_ablation, (0, *settings["new_user_budgets"]))
            },
            "comparison": ablation_comparison,
        },
        "dynamic_check": dynamic_check,
        "paper": PAPER,
        "sessions": {
            "budgets": [_without_state(r) for r in budgets_runs],
            "encoding": [_without_state(r) for r in encoding_runs],
            "new_user": [_without_state(r) for r in new_user_runs],
            "new_user_ablation": [_without_state(r) for r in new_user_ablation],
            "compare": [_without_state(r) for r in compare_runs],
            "compare_ablation": [_without_state(r) for r in compare_ablation],
        },
        "figures": ["fig9_success.png", "fig10_new_user.png", "fig11_ddqn_vs_naive_bayes.png"],
    }
    for b in settings["budgets"]:
        figures[f"success_rate_at_{b}"] = figures["success_rate"][str(b)]["mean"]
    for b in new_user["budgets"]:
        figures[f"new_user_success_rate_at_{b}"] = new_user["pooled"][str(b)]["mean"]
    for kind in LEARNERS:
        for b in settings["compare_budgets"]:
            figures[f"{_short(kind)}_accuracy_at_{b}"] = comparison[kind]["user_2"][str(b)]["mean"]
    reached = [
        b for b in settings["budgets"] if figures[f"success_rate_at_{b}"] >= PAPER["success_rate_at_850"]
    ]
    figures["first_budget_at_paper_accuracy"] = reached[0] if reached else None
    _plot_fig9(out / "fig9_success.png", figures, settings["budgets"])
    _plot_fig10(out / "fig10_new_user.png", new_user, figures["ablations"]["new_user_memory"])
    _plot_fig11(
        out / "fig11_ddqn_vs_naive_bayes.png", comparison, settings["compare_budgets"], ablation_comparison
    )
    return figures


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures beside the paper's."""
    lines = []
    for key, paper in PAPER.items():
        if key in figures:
            lines.append(f"  {key}: {figures[key]:.3f} (paper {paper:.3f})")
    for encoding, other in figures.get("encodings", {}).items():
        cells = ", ".join(f"{b}: {v['mean']:.2f}" for b, v in other["success_rate"].items())
        lines.append(f"  success rate with a {encoding} state: {cells}")
    for name, p in figures.get("per_participant", {}).items():
        cells = ", ".join(f"{b}: {v['mean']:.2f} ± {v['sd']:.2f}" for b, v in p["success"].items())
        ceiling = p.get("bayes_ceiling", {}).get("mean")
        lines.append(f"  {name}: {cells}" + ("" if ceiling is None else f" (Bayes ceiling {ceiling:.2f})"))
    if figures.get("below_paper_ceiling"):
        lines.append(
            f"  Bayes ceiling below the paper's {PAPER['success_rate_at_850']}: "
            + ", ".join(figures["below_paper_ceiling"])
        )
    return lines
