"""The eIRL experiment's plots (:mod:`hrc.orchestrator.experiments.eirl` draws them from its
figures): the learned profiles (Fig. 6b, a table), the handling times (Fig. 6a) and the test's
questions and matches, each a PNG and an SVG through
:func:`~hrc.orchestrator.experiments.save_figure`::

    _plot_test(out / "test.png", figures["per_participant"])
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import clipped, figure, save_figure

from .eirl_phases import STEPS


def _plot_profiles(path: Path, per_seed: dict[str, list[dict[str, Any]]]) -> None:
    names = list(per_seed)
    fig, ax = figure(2.2 * len(names) + 1.5, 3.0)
    ax.axis("off")
    cells = [[str(per_seed[n][0]["learning"]["learned_profile"].get(s) or "-") for n in names] for s in STEPS]
    table = ax.table(
        cellText=cells,
        rowLabels=[f"step {i + 2}: {s}" for i, s in enumerate(STEPS)],
        colLabels=names,
        loc="center",
        cellLoc="center",
    )
    table.auto_set_font_size(False)
    table.set_fontsize(8)
    table.scale(1, 2.5)
    ax.set_title(
        f"Fig. 6b: learned handling at the optimal sequence's states, seed {per_seed[names[0]][0]['seed']}"
    )
    save_figure(
        fig, path, "One seed's learned profile per participant (the first seed); '-': no handling learned"
    )


def _plot_times(path: Path, per_participant: dict[str, Any]) -> None:
    fig, ax = figure(6.5, 3.8)
    x = np.arange(len(STEPS))
    names = list(per_participant)

    def pooled(mode: str, s: str) -> tuple[float, float]:
        means = [per_participant[n]["handling_by_step"][s][mode]["mean"] for n in names]
        return float(np.mean(means)), float(np.std(means))

    for dx, mode, label in (
        (-0.2, "assisted_s", "with the user's help (eIRL)"),
        (0.2, "exploration_s", "exploring (no cards)"),
    ):
        stats = [pooled(mode, s) for s in STEPS]
        means = [m for m, _ in stats]
        bars = clipped(means, [sd for _, sd in stats], 0.0, np.inf)
        ax.bar(x + dx, means, 0.4, yerr=bars, capsize=3, label=label)
    actions = [per_participant[names[0]]["handling_by_step"][s]["actions"] for s in STEPS]
    ax.set_xticks(x, [f"step {i + 2}: {s}\n({actions[i]:.0f} actions)" for i, s in enumerate(STEPS)])
    ax.set(
        ylabel="time until a liked handling (simulated s)", title="Fig. 6a: time to handle a slipped grasp"
    )
    ax.legend(fontsize=8)
    save_figure(
        fig, path, f"n = {len(names)} participants (each the mean over its seeds and trials); "
        "error bars: ± 1 sd across participants, clipped at 0",
    )  # fmt: skip


def _plot_test(path: Path, per_participant: dict[str, Any]) -> None:
    fig, axes = figure(8, 3.4, ncols=2)
    names = list(per_participant)
    x = np.arange(len(names))
    for ax, key, label, line in (
        (axes[0], "test_queries_per_situation", "test questions per taught situation", 1.0),
        (axes[1], "match_rate", "match with the file's preference", 0.9),
    ):
        means = [per_participant[n][key]["mean"] for n in names]
        high = 1.0 if key == "match_rate" else np.inf
        ax.bar(
            x,
            means,
            yerr=clipped(means, [per_participant[n][key]["sd"] for n in names], 0.0, high),
            capsize=3,
        )
        ax.axhline(line, color="k", lw=0.8, ls="--", label=f"target {line:g}")
        ax.set_xticks(x, names)
        ax.set(
            title=label, ylabel="questions per situation" if high == np.inf else "share of test situations"
        )
        ax.legend(fontsize=8)
    seeds = len(per_participant[names[0]]["match_rate"]["seeds"])
    save_figure(
        fig, path, f"n = {seeds} seeds per participant; error bars: ± 1 sd over seeds, clipped to the range"
    )
