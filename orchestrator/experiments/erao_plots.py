"""The ERAO experiment's plots (:mod:`hrc.orchestrator.experiments.erao` draws them from its
figures): pre-training (Fig. 5), the online negative-emotion rates per window, the fair test,
and the high layer's Q-table (Fig. 6); each a PNG and an SVG through
:func:`~hrc.orchestrator.experiments.save_figure`::

    _plot_q(out / "fig6_q.png", q, types, "Fig. 6: cautious, high layer after 15 min")
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import clipped, figure, save_figure
from hrc.policies.erao import EMOTIONS, PRETRAIN_REWARDS

from .erao_figures import DEFAULT_SUITS_BELOW, PAPER_BAND
from .erao_phases import PRETRAIN_READING


def _plot_pretrain(path: Path, readings: Mapping[str, Mapping[str, list[float]]]) -> None:
    fig, axes = figure(10, 3.8, 2)
    curves = readings[PRETRAIN_READING]
    other = next(r for r in PRETRAIN_REWARDS if r != PRETRAIN_READING)
    for ax, phase, title in zip(axes, ("low", "high"), ("(a) lower layers", "(b) higher layer"), strict=True):
        x = np.arange(1, len(curves[phase]) + 1)
        ax.plot(x, curves[phase], color="0.8", lw=0.6, label="episode reward")
        ax.plot(
            x, curves[f"{phase}_running"], color="C0", lw=1.8, label=f"running average ({PRETRAIN_READING})"
        )
        ax.plot(
            x,
            readings[other][f"{phase}_running"],
            color="C1",
            lw=1.2,
            ls="--",
            label=f"running average ({other})",
        )
        ax.axhspan(*PAPER_BAND, color="C2", alpha=0.2, label="paper: settles in 0.3-0.4")
        ax.set(
            title=f"Fig. 5: pre-training, {title}", xlabel="episode", ylabel="average reward (per handover)",
            ylim=(-1.1, 1.1),
        )  # fmt: skip
        ax.legend(loc="lower right", fontsize=7)
    save_figure(fig, path, "One seed's curves (the first); the running averages are the paper's measure")


def _plot_online(path: Path, per_participant: dict[str, Any], minutes: Sequence[float], seeds: int) -> None:
    fig, ax = figure(max(5.0, 2.6 * len(per_participant)), 3.8)
    names = list(per_participant)
    x = np.arange(len(names))
    a, b = f"0-{minutes[0]:g}", f"{minutes[0]:g}-{minutes[1]:g}"
    bars = (
        ("erao", "0_15", f"ERAO, {a} min", "C0", ""),
        ("erao", "15_30", f"ERAO, {b} min", "C0", "//"),
        ("default", "0_15", f"default, {a} min", "C3", ""),
        ("default", "15_30", f"default, {b} min", "C3", "//"),
    )
    width = 0.2
    for k, (policy, window, label, color, hatch) in enumerate(bars):
        cells = [per_participant[n][f"online_negative_rate_{policy}_{window}"] for n in names]
        means = [c["mean"] or 0.0 for c in cells]
        sds = [c["sd"] or 0.0 for c in cells]
        ax.bar(
            x + (k - 1.5) * width,
            means,
            width,
            yerr=clipped(means, sds),
            color=color,
            alpha=1.0 if policy == "erao" else 0.75,
            hatch=hatch,
            edgecolor="white",
            label=label,
            capsize=3,
        )
    ax.axhline(
        DEFAULT_SUITS_BELOW, color="0.4", lw=0.8, ls=":", label=f"default suits below {DEFAULT_SUITS_BELOW}"
    )
    ax.set_xticks(x, names)
    ax.set(
        ylabel="true negative emotions (share of handovers)",
        ylim=(0, 1.05),
        title="Online, learning on: negative emotions in each window",
    )
    ax.legend(fontsize=7, ncols=2)
    save_figure(fig, path, f"n = {seeds} seeds per bar; error bars: ± 1 sd over seeds, clipped to [0, 1]")


def _plot_test(path: Path, per_participant: dict[str, Any], seeds: int) -> None:
    fig, ax = figure(max(4.0, 2.2 * len(per_participant)), 3.6)
    names = list(per_participant)
    x = np.arange(len(names))
    for k, (policy, color) in enumerate((("erao", "C0"), ("default", "C3"))):
        means = [per_participant[n][f"test_negative_rate_{policy}_mean"] for n in names]
        sds = [per_participant[n][f"test_negative_rate_{policy}_sd"] for n in names]
        ax.bar(
            x + (k - 0.5) * 0.38, means, 0.38, yerr=clipped(means, sds), color=color, label=policy, capsize=3
        )
    ax.set_xticks(x, names)
    ax.set(
        ylabel="negative emotions (share of test handovers)",
        ylim=(0, 1.05),
        title="Fair test, from the same settings",
    )
    ax.legend(fontsize=8)
    save_figure(fig, path, f"n = {seeds} seeds per bar; error bars: ± 1 sd over seeds, clipped to [0, 1]")


def _plot_q(path: Path, q: np.ndarray, types: list[str], title: str) -> None:
    fig, ax = figure(6.5, 5)
    limit = max(float(np.abs(q).max()), 1e-6)
    image = ax.imshow(q, cmap="RdYlGn", vmin=-limit, vmax=limit, aspect="auto")
    ax.set_xticks(range(len(types)), [t.replace("_", "\n") for t in types], fontsize=8)
    ax.set_yticks(range(len(EMOTIONS)), EMOTIONS)
    for (i, j), v in np.ndenumerate(q):
        ax.text(j, i, f"{v:.2f}", ha="center", va="center", fontsize=8)
    ax.set(title=title, xlabel="adjustment type", ylabel="emotion")
    fig.colorbar(image, ax=ax, label="Q (expected reward)")
    save_figure(fig, path, "One seed's table (the first), as the paper shows one person's")
