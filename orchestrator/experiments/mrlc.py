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
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import UsageError
from hrc.orchestrator.experiments import (
    ParticipantFile,
    clipped,
    copy_state,
    drive,
    figure,
    policy_variant,
    save_figure,
    scene_world,
    stats,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.mrlc_participant import MrlcParticipant, bayes_ceiling, questionnaire
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import policy_specs, run_policies
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.treefile import load_tree
from hrc.policies.ddqn import INTENTIONS, Ddqn, without_memory
from hrc.policies.naive_bayes import NaiveBayes

TREE = "jenga_tower"
POLICY = "intent"  # the tree's choose policy
MODEL = "mrlc"
PROFILES = tuple(f"mrlc_{k:02d}" for k in range(1, 11))
SEEDS = {"quick": 2, "full": 5}
#: The paper's figures (Sec. 4.4): Fig. 9 / Table 4 at 850 and 1000 (mean of its two users'
#: failures out of 100), Table 5 at 800, Fig. 11's user #2 at 700.
PAPER = {
    "success_rate_at_850": 0.92,
    "success_rate_at_1000": 0.815,
    "new_user_success_rate_at_800": 0.93,
    "ddqn_accuracy_at_700": 0.907,
    "naive_bayes_accuracy_at_700": 0.643,
}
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
LEARNERS = ("ddqn", "naive_bayes")


# -- one learning run, one test phase ------------------------------------------------------------


def variant(tree: TreeSpec, kind: str | None = None, frozen: bool = False, **params: Any) -> TreeSpec:
    """The tree with its policy of ``kind`` (the tree's own when None), learning or frozen, with
    ``params`` over the tree's own."""
    return policy_variant(tree, POLICY, kind, **({"frozen": True} if frozen else {}), **params)


def _runner(tree: TreeSpec, person: ParticipantFile, physics: str, period_s: float) -> Runner:
    participant = person.open()
    if not isinstance(participant, MrlcParticipant):
        raise UsageError(f"the mrlc experiment needs mrlc participants, got {type(participant).__name__}")
    return Runner(
        tree,
        world=scene_world(tree, physics, period_s),
        provide={PARTICIPANT: participant},
        time_limit_s=3600.0,
    )


def learn(
    tree: TreeSpec,
    person: ParticipantFile,
    seed: int,
    budgets: Sequence[int],
    start: Mapping[str, Any] | None = None,
    period_s: float = 0.1,
    memory: str = "kept",
) -> dict[str, Any]:
    """Towers with ``person`` until the policy has learned ``max(budgets)`` steps (from ``start``,
    a policy state, or from scratch; ``memory="emptied"``: a ddqn ``start`` without its replay
    memory, a new run of Algorithm 1); returns its state at each budget (``snapshots``) and what
    the learning run saw."""
    if start is not None and memory == "emptied" and "memory_s" in start:
        start = without_memory(start)
    runner = _runner(tree, person, "kinematic", period_s)
    snapshots: dict[int, dict[str, Any]] = {}
    steps = [0]
    rounds: list[dict[str, Any]] = []

    def hook() -> None:
        policy = run_policies(runner)[POLICY].policy
        if start:
            policy.load(start)
        if 0 in budgets:
            snapshots[0] = copy_state(policy.state())
        original = policy.learn

        def counted(decision: Any, reward: float, next_observation: Any = None) -> dict[str, Any]:
            info = original(decision, reward, next_observation)
            steps[0] += 1
            if steps[0] in budgets:
                snapshots[steps[0]] = copy_state(policy.state())
            return info

        policy.learn = counted  # type: ignore[method-assign]

    def go_on(result: EpisodeResult) -> bool:
        rounds.extend(result.record.get("feedback", []))
        return steps[0] < max(budgets)

    drive(runner, seed, go_on, start=hook)
    return {"snapshots": snapshots, "steps": steps[0], "learning_success": _rate(rounds, "right")}


def test(
    tree: TreeSpec,
    person: ParticipantFile,
    seed: int,
    state: Mapping[str, Any],
    tests: int,
    physics: str = "kinematic",
    period_s: float = 0.1,
) -> dict[str, Any]:
    """``tests`` rounds with the policy frozen at ``state``; success = it acted on what the person meant."""
    runner = _runner(variant(tree, frozen=True), person, physics, period_s)
    rounds: list[dict[str, Any]] = []

    def hook() -> None:
        if state:
            run_policies(runner)[POLICY].policy.load(state)

    def go_on(result: EpisodeResult) -> bool:
        rounds.extend(result.record.get("feedback", []))
        return len(rounds) < tests

    drive(runner, seed, go_on, start=hook)
    rounds = rounds[:tests]
    return {
        "tests": len(rounds),
        "success": _rate(rounds, "right"),
        "feedback_positive": float(np.mean([r["reward"] > 0 for r in rounds])),
        "meant": _counts(r["meant"] for r in rounds),
        "wrong": _counts(f"{r['meant']}->{r['done']}" for r in rounds if not r["right"]),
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


def fitted_naive_bayes(tree: TreeSpec, people: Sequence[ParticipantFile]) -> dict[str, Any]:
    """The state of the tree's naive Bayes fitted to ``people``'s questionnaires (one answer per
    intention each, :func:`~hrc.orchestrator.hri.mrlc_participant.questionnaire`), with the tree's
    keyword table and the policy's own parameters."""
    keywords = tree.blackboard.get("keywords") or {}
    examples = []
    for person in people:
        participant = person.open()
        if not isinstance(participant, MrlcParticipant):
            raise UsageError(f"the mrlc experiment needs mrlc participants, got {type(participant).__name__}")
        examples += questionnaire(participant.profile, keywords)
    spec = policy_specs(tree)[POLICY]
    params = {k: v for k, v in spec.params.items() if k in {p.name for p in NaiveBayes.params}}
    nb = NaiveBayes(np.random.default_rng(0), **params)
    nb.fit(examples, INTENTIONS)
    return nb.state()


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


# -- helpers -------------------------------------------------------------------------------------


def _test_seed(seed: int, k: int) -> int:
    return 10_000 + 1000 * seed + k  # a test's seeds are apart from every learning run's


def _rate(rounds: Sequence[Mapping[str, Any]], key: str) -> float | None:
    return float(np.mean([bool(r[key]) for r in rounds])) if rounds else None


def _counts(items: Any) -> dict[str, int]:
    out: dict[str, int] = {}
    for item in items:
        out[item] = out.get(item, 0) + 1
    return dict(sorted(out.items()))


def _short(kind: str) -> str:
    return "ddqn" if kind == "ddqn" else "naive_bayes"


def _without_state(run: Mapping[str, Any]) -> dict[str, Any]:
    return {k: v for k, v in run.items() if k != "last_state"}


def _ablations(settings: Mapping[str, Any]) -> tuple[tuple[str, str], ...]:
    """(c)'s ablations: the ddqn with the other memory reading, naive Bayes trained the other way."""
    return (
        ("ddqn", settings["memory_ablation"]),
        *(("naive_bayes", h) for h in settings["naive_bayes_ablation"]),
    )


def _ceilings(
    tree: TreeSpec, people: Sequence[ParticipantFile], runs: Sequence[Mapping[str, Any]], budget: int
) -> dict[str, dict[str, Any]]:
    """Per person, the Bayes ceiling (:func:`~hrc.orchestrator.hri.mrlc_participant.bayes_ceiling`)
    of each seed's test at ``budget``, with the intentions they meant in it, over the seeds."""
    keywords = tree.blackboard.get("keywords") or {}
    by_name = {p.name: p for p in people}
    out: dict[str, list[float]] = {}
    for r in runs:
        participant = by_name[r["person"]].open()
        assert isinstance(participant, MrlcParticipant)
        meant = r["tests"][str(budget)]["meant"]
        out.setdefault(r["person"], []).append(bayes_ceiling(participant.profile, keywords, meant))
    return {name: stats(values) for name, values in out.items()}


def _per_participant(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for name in dict.fromkeys(r["person"] for r in runs):
        mine = [r for r in runs if r["person"] == name]
        out[name] = {
            "success": {str(b): stats([r["tests"][str(b)]["success"] for r in mine]) for b in budgets},
            "feedback_positive": {
                str(b): stats([r["tests"][str(b)]["feedback_positive"] for r in mine]) for b in budgets
            },
            "learning_success": stats([r["learning_success"] for r in mine]),
        }
    return out


def _pooled_budgets(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    """Over people: each seed's mean over the people, then mean and sd over the seeds."""
    out = {}
    seeds = sorted({r["seed"] for r in runs})
    for b in budgets:
        per_seed = [np.mean([r["tests"][str(b)]["success"] for r in runs if r["seed"] == s]) for s in seeds]
        out[str(b)] = stats([float(v) for v in per_seed])
    return out


def _new_user(runs: Sequence[Mapping[str, Any]], budgets: Sequence[int]) -> dict[str, Any]:
    per_person: dict[str, dict[str, list[float]]] = {}
    for r in runs:
        for name, tests in r["new_users"].items():
            for b in budgets:
                per_person.setdefault(name, {}).setdefault(str(b), []).append(tests[str(b)]["success"])
    pooled = {}
    for b in budgets:
        per_seed = [np.mean([t[str(b)]["success"] for t in r["new_users"].values()]) for r in runs]
        pooled[str(b)] = stats([float(v) for v in per_seed])
    return {
        "memory": next((r["memory"] for r in runs), None),
        "budgets": list(budgets),
        "pooled": pooled,
        "per_participant": {
            name: {b: stats(v) for b, v in cells.items()} for name, cells in per_person.items()
        },
        "first_users": {str(r["seed"]): r["first"] for r in runs},
    }


def _comparison(
    runs: Sequence[Mapping[str, Any]], budgets: Sequence[int], kinds: Sequence[str] = LEARNERS
) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for kind in kinds:
        mine = [r for r in runs if r["kind"] == kind]
        out[kind] = {}
        for u in (0, 1):
            cells = {}
            for b in budgets:
                seeds = sorted({r["seed"] for r in mine})
                per_seed = [
                    float(np.mean([r["tests"][u][str(b)]["success"] for r in mine if r["seed"] == s]))
                    for s in seeds
                ]
                cells[str(b)] = stats(per_seed)
            out[kind][f"user_{u + 1}"] = cells
    out["pairs"] = sorted({tuple(r["users"]) for r in runs})
    out["how"] = {kind: next((r["how"] for r in runs if r["kind"] == kind), None) for kind in kinds}
    return out


def _hyperparameters(tree: TreeSpec, settings: Mapping[str, Any]) -> dict[str, Any]:
    spec = policy_specs(tree)[POLICY]
    learners = {}
    for cls in (Ddqn, NaiveBayes):
        given = spec.params if cls.kind == spec.kind else {}
        learners[cls.kind] = {p.name: given.get(p.name, p.default) for p in cls.params}
    return {
        "tree": TREE,
        "policy": POLICY,
        "learners": learners,
        "protocol": {k: list(v) if isinstance(v, tuple) else v for k, v in settings.items()},
        "physics": "kinematic (learning and tests); dynamic for the dynamic_check sample, period 0.02 s",
        "eq2_reward": 10.0,
        "eq2_neutral": "positive (spoken_feedback's 'neutral': Fig. 7 reads 'That is it', VADER 0.5, "
        "as positive)",
    }


def _plot_fig9(path: Path, figures: Mapping[str, Any], budgets: Sequence[int]) -> None:
    fig, ax = figure(6, 4)
    for _name, p in figures["per_participant"].items():
        ax.plot(budgets, [p["success"][str(b)]["mean"] for b in budgets], color="0.8", lw=1)
    pooled = figures["success_rate"]
    mean = [pooled[str(b)]["mean"] for b in budgets]
    sd = [pooled[str(b)]["sd"] for b in budgets]
    n = pooled[str(budgets[0])]["n"]
    ax.errorbar(
        budgets,
        mean,
        yerr=clipped(mean, sd),
        color="C0",
        marker="o",
        capsize=3,
        label="DDQN, s = [m1, m2, m3]",
    )
    for k, (encoding, other) in enumerate(figures["encodings"].items()):
        cells = [other["success_rate"][str(b)] for b in budgets]
        ax.errorbar(
            budgets, [c["mean"] for c in cells],
            yerr=clipped([c["mean"] for c in cells], [c["sd"] for c in cells]),
            color=f"C{k + 2}", marker="s", capsize=3, label=f"DDQN, {encoding} state",
        )  # fmt: skip
    ax.plot([850, 1000], [PAPER["success_rate_at_850"], PAPER["success_rate_at_1000"]], "k^",
            label="paper's Fig. 9 / Table 4")  # fmt: skip
    ax.set(
        xlabel="learning steps (interactions)",
        ylabel="test success rate (share of test rounds)",
        ylim=(0, 1), title="Fig. 9: success vs learning",
    )  # fmt: skip
    ax.legend(loc="lower right")
    save_figure(
        fig, path, f"n = {n} (participants x seeds) per point; error bars: ± 1 sd, clipped to [0, 1]; "
        "grey: each participant's mean",
    )  # fmt: skip


def _plot_fig10(path: Path, new_user: Mapping[str, Any], ablations: Mapping[str, Any]) -> None:
    fig, ax = figure(6, 4)
    budgets = new_user["budgets"]
    mean = [new_user["pooled"][str(b)]["mean"] for b in budgets]
    sd = [new_user["pooled"][str(b)]["sd"] for b in budgets]
    n = new_user["pooled"][str(budgets[0])]["n"]
    ax.errorbar(
        budgets, mean, yerr=clipped(mean, sd), color="C1", marker="o", capsize=3,
        label=f"DDQN, new user (replay memory {new_user['memory']})",
    )  # fmt: skip
    for memory, other in ablations.items():
        cells = [other["pooled"][str(b)] for b in budgets]
        means = [c["mean"] for c in cells]
        ax.errorbar(
            budgets, means, yerr=clipped(means, [c["sd"] for c in cells]), color="0.5", ls="--",
            marker="s", capsize=3, label=f"ablation: replay memory {memory}",
        )  # fmt: skip
    ax.plot([800], [PAPER["new_user_success_rate_at_800"]], "k^", label="paper's Table 5")
    ax.set(
        xlabel="learning steps with the new user (interactions)",
        ylabel="test success rate (share of test rounds)", ylim=(0, 1), title="Fig. 10: a new user",
    )  # fmt: skip
    ax.legend(loc="lower right")
    save_figure(fig, path, f"n = {n} (new users x seeds) per point; error bars: ± 1 sd, clipped to [0, 1]")


def _plot_fig11(
    path: Path, comparison: Mapping[str, Any], budgets: Sequence[int], ablations: Mapping[str, Any]
) -> None:
    fig, ax = figure(9, 4)
    xs = list(range(2 * len(budgets)))
    labels = [f"#{u} {b}" for u in (1, 2) for b in budgets]
    for kind, colour in zip(LEARNERS, ("C0", "C3"), strict=True):
        cells = [comparison[kind][f"user_{u}"][str(b)] for u in (1, 2) for b in budgets]
        means = [c["mean"] for c in cells]
        ax.errorbar(
            xs, means, yerr=clipped(means, [c["sd"] for c in cells]), marker="o", capsize=3,
            color=colour, label=f"{kind} ({comparison['how'][kind]})",
        )  # fmt: skip
    for k, (name, other) in enumerate(ablations.items()):
        means = [other[f"user_{u}"][str(b)]["mean"] for u in (1, 2) for b in budgets]
        colour = "C0" if name.startswith("ddqn") else ("C3", "C1", "C5")[k % 3]
        ax.plot(xs, means, color=colour, ls=":", marker=".", alpha=0.7, label=f"ablation: {name}")
    ax.plot([xs[-1]], [PAPER["ddqn_accuracy_at_700"]], "C0^", label="paper: DDQN, user #2, 700 steps")
    ax.plot(
        [xs[-1]],
        [PAPER["naive_bayes_accuracy_at_700"]],
        "C3v",
        label="paper: naive Bayes, user #2, 700 steps",
    )
    n = comparison[LEARNERS[0]]["user_2"][str(budgets[0])]["n"]
    ax.set_xticks(xs, labels)
    ax.set(
        xlabel="user (#1 then #2) and learning steps",
        ylabel="test accuracy (share of test rounds)",
        ylim=(0, 1), title="Fig. 11: DDQN against naive Bayes",
    )  # fmt: skip
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=8)  # beside: the bars reach 0 and 1
    save_figure(fig, path, f"n = {n} (seeds, one pair each) per point; error bars: ± 1 sd, clipped to [0, 1]")
