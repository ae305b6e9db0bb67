"""The TLPC paper's task measured in simulation (papers/001, Sections IV-VI): a DQN learned from
demonstrations predicts the next lettered part, against the same network without the
demonstrations and against the state machine of the authors' earlier work.

``hrc experiment tlpc --out DIR [--quick] [--seeds N] [--participants FILE...]`` runs
``trees/letter_assembly.yaml`` headless in kinematic physics (control period ``period_s``):
every demonstration, fetch, handover, accept and reject is the tree running in the
``lettered_blocks`` scene, the state read from the person's workspace each step. Per
participant, seed and learner (``dqfd``: the tree's DQfD, taught and pre-trained;
``no_demonstrations``: the same network, not taught, learning from accepts and rejects alone;
``state_machine``: the fixed transitions of the demonstrations):

1. **Learning phase**: the teaching and learning phases of the tree (the person demonstrates
   their three orderings, the robot pre-trains), then ``switch_after + after_switch``
   collaborations, each one of the person's orderings drawn by its weight, with the profile's
   head start and changes of mind; every accept and reject is learned from. After
   ``switch_after`` collaborations (the profile's ``switch.after``) the person builds a new
   ordering instead (``switch.orderings``).
2. **Test phases**, with the policy frozen (``frozen: true``: greedy; the state machine never
   learns) at two points — right after the pre-training alone (``after_pretraining``: before
   any collaboration; for ``no_demonstrations`` the untrained network) and after the
   collaborations before the switch (``after_learning``): ``tests`` collaborations from the
   start and ``partial_starts`` from a random partial state (the person first lays down 1 to
   len - 1 of its parts themselves: the robot "jumps in"), each on one of the person's
   orderings drawn by its weight.

Every verdict is judged by the letter the simulated person wants next — which the person model
keeps and the learner never reads. The figures:

- ``first_fetch_accept_rate``: of the states the robot fetched in (test from the start), the
  share whose first fetch was accepted; ``jump_in_accept_rate``: the same from partial starts;
  ``rejections_per_sequence``: rejections per collaboration of the learning phase before the
  switch; ``assembly_time_s``: simulated seconds from the person's first move to the complete
  word, in the same collaborations; each keyed ``dqfd``, ``no_demonstrations``,
  ``state_machine`` (mean over participants and seeds) with ``per_participant`` beside it (mean
  and sd over seeds), and the same for the ``after_learning`` test;
- ``first_fetch_ceiling``, ``jump_in_ceiling``: the accept rate of the first fetches that a
  predictor knowing the person's weights exactly would get in the same tests (at each state the
  next letter of the largest weight; at a state two orderings share, e.g. RO of ROBOT and ROMOT,
  it is right for one of them only) — the ground truth's limit for any fixed prediction, not a
  learner's (a learner can pass it on a sample by luck);
- ``adaptation_collaborations``: after the switch, the collaborations until one whose first
  fetches are accepted above 0.9 (null: not within ``after_switch``);
- ``learning_curve``: the accept rate of the first fetches per collaboration (mean and sd),
  plotted in ``learning_curves.png``;
- ``test_rejections_per_sequence``: rejections per collaboration in the test from the start;
  ``never_adapted``: the sessions per learner that did not adapt after the switch;
- ``failed_fetches``: fetches that did not reach the person's hand (a pick or handover that
  failed physically).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.errors import UsageError
from hrc.orchestrator.experiments import (
    ParticipantFile,
    copy_state,
    drive,
    figure,
    keyed_stats,
    policy_config,
    policy_variant,
    save_figure,
    scene_world,
    stats,
)
from hrc.orchestrator.experiments.units import ExperimentRun, Unit
from hrc.orchestrator.hri.participant import PARTICIPANT
from hrc.orchestrator.hri.policyset import run_policies
from hrc.orchestrator.hri.tlpc_teacher import TlpcTeacher
from hrc.orchestrator.runner import EpisodeResult, Runner
from hrc.orchestrator.spec import TreeSpec
from hrc.orchestrator.treefile import load_tree

TREE = "letter_assembly"
POLICY = "next_part"  # the tree's choose policy
MODEL = "tlpc"
PROFILES = tuple(f"tlpc_{k:02d}" for k in range(1, 6))
SEEDS = {"quick": 2, "full": 5}
LEARNERS = ("dqfd", "no_demonstrations", "state_machine", "dqfd_before_26")
#: The DQfD learner as it was before issue 26 (the ablation): the demonstrations replayed in
#: half of every re-training batch, the robot's own transitions with 1-step returns only.
BEFORE_26 = {"online_demo_fraction": 0.5, "own_n_step": False}

#: The protocol's settings (every one is written to ``figures.json``'s ``hyperparameters``).
SETTINGS: dict[str, dict[str, Any]] = {
    "quick": {"after_switch": 3, "tests": 4, "partial_starts": 4, "period_s": 0.1, "pretrain_steps": 1000},
    "full": {"after_switch": 8, "tests": 10, "partial_starts": 10, "period_s": 0.1, "pretrain_steps": 1000},
}
#: The accept rate a collaboration must pass to count as adapted (the issue's 0.9).
ADAPTED = 0.9


def variant(
    tree: TreeSpec, learner: str, frozen: bool = False, dqfd: Mapping[str, Any] | None = None
) -> tuple[TreeSpec, dict[str, Any]]:
    """The tree for ``learner`` and the blackboard values it runs with (``dqfd``: parameters of
    the DQfD learners over the tree's)."""
    kind = "state_machine" if learner == "state_machine" else "dqfd"
    params: dict[str, Any] = dict(dqfd or {}) if kind == "dqfd" else {}
    if learner == "dqfd_before_26":
        params.update(BEFORE_26)
    if frozen and kind == "dqfd":
        params["frozen"] = True
    return policy_variant(tree, POLICY, kind, **params), {"teach": learner != "no_demonstrations"}


def _runner(
    tree: TreeSpec,
    blackboard: dict[str, Any],
    teacher: TlpcTeacher,
    period_s: float,
    physics: str = "kinematic",
) -> Runner:
    return Runner(
        tree,
        world=scene_world(tree, physics, period_s),
        blackboard=blackboard,
        provide={PARTICIPANT: teacher},
        time_limit_s=3600.0,
    )


def _teacher(person: ParticipantFile) -> TlpcTeacher:
    teacher = person.open()
    if not isinstance(teacher, TlpcTeacher):
        raise UsageError(f"the tlpc experiment needs tlpc participants, got {type(teacher).__name__}")
    return teacher


def collaboration(result: EpisodeResult) -> dict[str, Any]:
    """What one episode (a collaboration) shows: its fetches judged against the person's wish."""
    verdicts = result.record.get("verdicts", [])
    firsts = [v for v in verdicts if v["first"]]
    begun = result.record.get("head_starts", [{}])[-1]
    done = result.record.get("completed", [])
    return {
        "complete": result.status == "SUCCESS",
        "word": done[0]["sequence"] if done else None,
        "head_start": begun.get("letters", ""),
        "fetch_states": len(firsts),
        "first_accepted": sum(1 for v in firsts if v["accepted"]),
        "rejections": sum(1 for v in verdicts if not v["accepted"]),
        "failed_fetches": sum(1 for v in verdicts if v.get("failed")),
        "assembly_time_s": round(done[0]["t"] - begun["t"], 3) if done and "t" in begun else None,
        "accept_rate": sum(1 for v in firsts if v["accepted"]) / len(firsts) if firsts else None,
    }


def learn(
    tree: TreeSpec, person: ParticipantFile, learner: str, seed: int, settings: Mapping[str, Any]
) -> dict[str, Any]:
    """The learning phase: teaching (unless ``no_demonstrations``), then the collaborations;
    returns them and the policy's state after the pre-training and before the switch."""
    teacher = _teacher(person)
    spec, blackboard = variant(tree, learner, dqfd=settings.get("dqfd"))
    blackboard["pretrain_steps"] = settings["pretrain_steps"]
    runner = _runner(spec, blackboard, teacher, settings["period_s"])
    switch = teacher.profile.switch_after
    total = (switch or 0) + settings["after_switch"]
    snapshots: dict[str, dict[str, Any]] = {}
    collaborations: list[dict[str, Any]] = []

    def hook() -> None:
        policy = run_policies(runner)[POLICY].policy
        snapshots["after_pretraining"] = copy_state(policy.state())
        original = getattr(policy, "pretrain", None)
        if original is None:
            return

        def pretrain(steps: int) -> list[float]:
            losses: list[float] = original(steps)
            snapshots["after_pretraining"] = copy_state(policy.state())
            return losses

        policy.pretrain = pretrain  # type: ignore[attr-defined]

    def go_on(result: EpisodeResult) -> bool:
        collaborations.append(collaboration(result))
        if len(collaborations) == (switch or total):
            snapshots["after_learning"] = copy_state(run_policies(runner)[POLICY].policy.state())
        return len(collaborations) < total

    drive(runner, seed, go_on, start=hook)
    return {"collaborations": collaborations, "snapshots": snapshots, "switch_after": switch}


def test(
    tree: TreeSpec,
    person: ParticipantFile,
    learner: str,
    seed: int,
    state: Mapping[str, Any],
    settings: Mapping[str, Any],
    physics: str = "kinematic",
    period_s: float | None = None,
) -> dict[str, Any]:
    """The test phase: ``tests`` collaborations from the start, then ``partial_starts`` from a
    random partial state, each on one of the person's orderings drawn by its weight, with the
    policy frozen at ``state`` (in ``physics``, at ``period_s``: the settings' by default)."""
    teacher = _teacher(person)
    weights = teacher.profile.orderings
    rng = np.random.default_rng(np.random.SeedSequence([seed, 29]))
    words = list(weights)
    p = np.array([weights[w] for w in words])
    draw = [
        words[int(i)]
        for i in rng.choice(len(words), size=settings["tests"] + settings["partial_starts"], p=p / p.sum())
    ]
    teacher.script = [(w, None) for w in draw[: settings["tests"]]] + [
        (w, -1) for w in draw[settings["tests"] :]
    ]  # from the start: after the person's own head start, as the paper instructs them
    spec, blackboard = variant(tree, learner, frozen=True, dqfd=settings.get("dqfd"))
    blackboard["teach"] = False  # a frozen test is never taught
    runner = _runner(spec, blackboard, teacher, period_s or settings["period_s"], physics)
    runs: list[dict[str, Any]] = []

    def hook() -> None:
        if state:
            run_policies(runner)[POLICY].policy.load(state)

    def go_on(result: EpisodeResult) -> bool:
        runs.append(collaboration(result))
        return len(runs) < len(draw)

    drive(runner, seed, go_on, start=hook)
    full, partial = runs[: settings["tests"]], runs[settings["tests"] :]
    shown = demonstrated(teacher.profile.demonstrate)
    return {
        "from_start": {
            **_pooled(full), "ceiling": ceiling(full, weights), "bound_demonstrations": ceiling(full, shown),
        },
        "jump_in": {
            **_pooled(partial), "ceiling": ceiling(partial, weights),
            "bound_demonstrations": ceiling(partial, shown),
        },
        "runs": runs,
    }  # fmt: skip


def demonstrated(orderings: Sequence[str]) -> dict[str, float]:
    """The weights of a predictor that knows only the demonstrations: each demonstrated ordering
    counts once (the majority of them at each state), a tie going to the one shown first.

    >>> demonstrated(["ROBOT", "ROMOT", "BOAT"])
    {'ROBOT': 1.0002, 'ROMOT': 1.0001, 'BOAT': 1.0}
    >>> runs = [{"word": w, "head_start": "R"} for w in ("ROBOT", "ROMOT")]
    >>> ceiling(runs, demonstrated(["ROBOT", "ROMOT", "BOAT"]))   # O, then B at RO: right for ROBOT only
    0.875
    """
    n = len(orderings)
    out: dict[str, float] = {}
    for k, word in enumerate(orderings):
        out[word] = out.get(word, 0.0) + 1.0 + 1e-4 * (n - 1 - k)  # the first shown wins a tie
    return out


def ceiling(runs: Sequence[Mapping[str, Any]], weights: Mapping[str, float]) -> float | None:
    """The share of the runs' first fetches that the best fixed prediction for the person gets
    right: at each state, the next letter of the largest weight among their orderings that begin
    with it (what a learner that knew their habits exactly would fetch). The runs' words and head
    starts are the ones built; a state no ordering begins with counts as missed.

    >>> runs = [{"word": w, "head_start": ""} for w in ("ROBOT", "ROMOT", "BOAT")]
    >>> round(ceiling(runs, {"ROBOT": 0.5, "ROMOT": 0.3, "BOAT": 0.2}), 4)   # B at the start, M at RO
    0.8571
    """
    right = total = 0
    for run in runs:
        word = run["word"]
        if word is None:
            continue
        for k in range(len(run["head_start"]), len(word)):
            votes: dict[str, float] = {}
            for w, weight in weights.items():
                if w.startswith(word[:k]) and len(w) > k:
                    votes[w[k]] = votes.get(w[k], 0.0) + weight
            total += 1
            right += bool(votes) and max(votes, key=lambda x: (votes[x], x)) == word[k]
    return right / total if total else None


def _pooled(runs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    states = sum(r["fetch_states"] for r in runs)
    return {
        "accept_rate": sum(r["first_accepted"] for r in runs) / states if states else None,
        "rejections_per_sequence": float(np.mean([r["rejections"] for r in runs])) if runs else None,
        "collaborations": len(runs),
        "complete": sum(1 for r in runs if r["complete"]),
    }


def _job(person: ParticipantFile, learner: str, seed: int, settings: Mapping[str, Any]) -> dict[str, Any]:
    """One participant, one learner, one seed: the learning phase and both test phases."""
    tree = load_tree(TREE)
    learned = learn(tree, person, learner, seed, settings)
    tests = {
        name: test(tree, person, learner, _test_seed(seed, k), learned["snapshots"][name], settings)
        for k, name in enumerate(("after_pretraining", "after_learning"))
        if name in learned["snapshots"]
    }
    collabs = learned["collaborations"]
    switch = learned["switch_after"]
    before = collabs[:switch] if switch else collabs
    after = collabs[switch:] if switch else []
    adapted = next(
        (k + 1 for k, c in enumerate(after) if c["accept_rate"] is not None and c["accept_rate"] > ADAPTED),
        None,
    )
    return {
        "person": person.name,
        "learner": learner,
        "seed": seed,
        "collaborations": collabs,
        "tests": tests,
        "rejections_per_sequence": float(np.mean([c["rejections"] for c in before])),
        "assembly_time_s": float(np.mean([c["assembly_time_s"] for c in before if c["assembly_time_s"]])),
        "adaptation_collaborations": adapted if switch else None,
        "failed_fetches": sum(c["failed_fetches"] for c in collabs),
        "switch_after": switch,
    }


def _test_seed(seed: int, k: int) -> int:
    return 10_000 + 1000 * seed + k  # a test's seeds are apart from every learning run's


# -- the experiment ------------------------------------------------------------------------------


def run(ctx: ExperimentRun) -> dict[str, Any]:
    """Run every participant, seed and learner (a unit each) into ``ctx.out``; returns the figures."""
    setup, out = ctx.setup, ctx.out
    settings = SETTINGS[setup.mode]
    tree = load_tree(TREE)
    units = [
        Unit(f"{person.name}-seed{s}-{learner}", _job, (person, learner, s, settings), person.name, s)
        for person in setup.participants
        for s in setup.seeds
        for learner in LEARNERS
    ]
    runs = ctx.run_units(units)
    people = [p.name for p in setup.participants]
    figures: dict[str, Any] = {
        "hyperparameters": {
            "protocol": {
                **settings,
                "adapted_above": ADAPTED,
                "tests_from_start": "after the person's head start, drawn from their profile",
            },
            "learners": {
                learner: policy_config(variant(tree, learner, dqfd=settings.get("dqfd"))[0], POLICY)
                for learner in LEARNERS
            },
        },
    }
    measures: dict[str, Callable[[Mapping[str, Any]], float | None]] = {
        "first_fetch_accept_rate": lambda r: _at(r, "after_pretraining", "from_start", "accept_rate"),
        "jump_in_accept_rate": lambda r: _at(r, "after_pretraining", "jump_in", "accept_rate"),
        "test_rejections_per_sequence": lambda r: _at(
            r, "after_pretraining", "from_start", "rejections_per_sequence"
        ),
        "rejections_per_sequence": lambda r: r["rejections_per_sequence"],
        "assembly_time_s": lambda r: r["assembly_time_s"],
        "adaptation_collaborations": lambda r: r["adaptation_collaborations"],
        "failed_fetches": lambda r: r["failed_fetches"],
    }
    for name, measure in measures.items():
        figures[name] = _keyed(runs, people, measure)
    figures["after_learning"] = {
        name: _keyed(runs, people, _measure("after_learning", part, key))
        for name, part, key in (
            ("first_fetch_accept_rate", "from_start", "accept_rate"),
            ("jump_in_accept_rate", "jump_in", "accept_rate"),
            ("test_rejections_per_sequence", "from_start", "rejections_per_sequence"),
        )
    }
    figures["first_fetch_ceiling"] = _keyed(
        runs, people, _measure("after_pretraining", "from_start", "ceiling")
    )
    figures["jump_in_ceiling"] = _keyed(runs, people, _measure("after_pretraining", "jump_in", "ceiling"))
    # What the demonstrations can teach, and what knowing the person's habits could: issue 26
    figures["first_fetch_bound_demonstrations"] = _keyed(
        runs, people, _measure("after_pretraining", "from_start", "bound_demonstrations")
    )
    figures["first_fetch_bound_habits"] = figures["first_fetch_ceiling"]
    figures["adaptation_collaborations"]["dqfd"]["adapted_within_5"] = sum(
        1
        for r in runs
        if r["learner"] == "dqfd"
        and r["adaptation_collaborations"] is not None
        and r["adaptation_collaborations"] <= 5
    )
    figures["adaptation_collaborations"]["dqfd"]["sessions"] = sum(1 for r in runs if r["learner"] == "dqfd")
    figures["never_adapted"] = {
        learner: sum(1 for r in runs if r["learner"] == learner and r["adaptation_collaborations"] is None)
        for learner in LEARNERS
    }
    figures["learning_curve"] = _curves(runs)
    figures["sessions"] = runs
    figures["figures"] = ["learning_curves.png"]
    _plot_curves(out / "learning_curves.png", figures["learning_curve"], runs)
    return figures


def summary(figures: dict[str, Any]) -> list[str]:
    """The headline figures, one line per measure and learner."""
    lines = []
    names = (
        "first_fetch_accept_rate",
        "jump_in_accept_rate",
        "rejections_per_sequence",
        "assembly_time_s",
        "adaptation_collaborations",
    )
    for name in names:
        cells = []
        for learner in LEARNERS:
            v = figures.get(name, {}).get(learner)
            ok = v and v["mean"] is not None
            cells.append(f"{learner} {v['mean']:.2f} ± {v['sd']:.2f}" if ok else f"{learner} -")
        lines.append(f"  {name}: " + ", ".join(cells))
    bounds = [
        f"{label} {figures[key]['dqfd']['mean']:.2f}"
        for key, label in (
            ("first_fetch_bound_demonstrations", "the demonstrations' majority"),
            ("first_fetch_bound_habits", "the habits"),
        )
        if figures.get(key, {}).get("dqfd", {}).get("mean") is not None
    ]
    if bounds:
        lines.append("  first fetches a fixed predictor from " + ", from ".join(bounds) + " gets right")
    adapted = figures.get("adaptation_collaborations", {}).get("dqfd", {})
    if "adapted_within_5" in adapted:
        lines.append(
            f"  dqfd adapted within 5 collaborations in {adapted['adapted_within_5']} of "
            f"{adapted['sessions']} sessions"
        )
    return lines


# -- helpers -------------------------------------------------------------------------------------


def _measure(phase: str, part: str, key: str) -> Callable[[Mapping[str, Any]], float | None]:
    return lambda run: _at(run, phase, part, key)


def _at(run: Mapping[str, Any], phase: str, part: str, key: str) -> float | None:
    test_ = run["tests"].get(phase)
    return None if test_ is None else test_[part][key]


def _keyed(
    runs: Sequence[Mapping[str, Any]], people: Sequence[str], measure: Callable[[Mapping[str, Any]], Any]
) -> dict[str, Any]:
    """{learner: mean and sd over participants and seeds, per_participant: {name: {learner: ...}}}."""
    return keyed_stats(runs, people, measure, "learner", LEARNERS)


def _curves(runs: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for learner in LEARNERS:
        mine = [r["collaborations"] for r in runs if r["learner"] == learner]
        length = max((len(c) for c in mine), default=0)
        points = []
        for k in range(length):
            rates = [c[k]["accept_rate"] for c in mine if k < len(c) and c[k]["accept_rate"] is not None]
            points.append(stats(rates) if rates else {"mean": None, "sd": None, "n": 0})
        out[learner] = points
    return out


def _plot_curves(path: Path, curves: Mapping[str, Any], runs: Sequence[Mapping[str, Any]]) -> None:
    fig, ax = figure(7.0, 4.0)
    for learner in LEARNERS:
        points = curves[learner]
        xs = [k + 1 for k, p in enumerate(points) if p["mean"] is not None]
        ms = np.array([p["mean"] for p in points if p["mean"] is not None])
        sds = np.array([p["sd"] for p in points if p["mean"] is not None])
        if not xs:
            continue
        ax.plot(xs, ms, marker="o", label=learner)
        ax.fill_between(xs, np.clip(ms - sds, 0, 1), np.clip(ms + sds, 0, 1), alpha=0.15)
    switch = next((r["switch_after"] for r in runs if r["switch_after"]), None)
    if switch:
        ax.axvline(switch + 0.5, color="grey", linestyle="--", label="the person switches ordering")
    n = max((p["n"] for points in curves.values() for p in points if p["mean"] is not None), default=0)
    ax.set_xlabel("collaboration (one assembly)")
    ax.set_ylabel("first fetches accepted (share per state)")
    ax.set_ylim(-0.05, 1.05)
    ax.legend(loc="center left")
    ax.set_title("Accept rate of the robot's first fetch per state, during learning")
    save_figure(
        fig, path, f"n = {n} runs (participants x seeds) per learner; shaded: ± 1 sd, clipped to [0, 1]"
    )
