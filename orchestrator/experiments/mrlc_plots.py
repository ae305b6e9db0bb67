"""The MRLC experiment's plots (:mod:`hrc.orchestrator.experiments.mrlc` draws them from its
figures): Fig. 9 (success against learning), Fig. 10 (a new user) and Fig. 11 (DDQN against
naive Bayes), each beside the paper's points, a PNG and an SVG through
:func:`~hrc.orchestrator.experiments.save_figure`::

    _plot_fig9(out / "fig9_success.png", figures, settings["budgets"])
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from hrc.orchestrator.experiments import clipped, figure, save_figure

from .mrlc_figures import LEARNERS, PAPER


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
