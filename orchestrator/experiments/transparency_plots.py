"""The transparency experiment's plots (:mod:`hrc.orchestrator.experiments.transparency`
draws them from its figures): Fig. 5's feedback over the action and the greedy accuracy by
epoch, each a PNG and an SVG through :func:`~hrc.orchestrator.experiments.save_figure`::

    _plot_accuracy(out / "accuracy_by_epoch.png", figures["greedy_accuracy_by_epoch"])
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from hrc.orchestrator.experiments import figure, save_figure

from .transparency_feedback import BIN_S


def _plot_fig5(path: Path, over_time: Mapping[str, Any], conditions: tuple[str, str]) -> None:
    fig, axes = figure(13.0, 3.6, ncols=3)
    panels = [(conditions[0], "mechanical"), (conditions[1], "certain"), (conditions[1], "uncertain")]
    for ax, (condition, kind) in zip(axes, panels, strict=True):
        entry = over_time.get(condition, {}).get(kind)
        ax.set_title(f"{condition}: {kind}" if kind != "mechanical" else "mechanical")
        ax.set_xlabel("time from the action's start (s)")
        ax.set_ylim(-100, 100)
        if entry is None:
            continue
        for verdict, colour in (("right", "tab:blue"), ("wrong", "tab:red")):
            means = entry[verdict]["mean"]
            xs = [k * BIN_S for k, m in enumerate(means) if m is not None]
            ms = np.array([m for m in means if m is not None])
            ss = np.array([s for s, m in zip(entry[verdict]["sd"], means, strict=True) if m is not None])
            if xs:
                ax.plot(xs, ms, color=colour, label=f"{verdict} (n = {entry[verdict]['actions']} actions)")
                ax.fill_between(
                    xs, np.clip(ms - ss, -100, 100), np.clip(ms + ss, -100, 100), color=colour, alpha=0.12
                )
        for key, style in (("hesitate_s", ":"), ("gaze_s", "-."), ("point_s", "--")):
            if entry.get(key) is not None and (kind != "mechanical" or key == "point_s"):
                label = f"{key.removesuffix('_s')} starts (mean)"
                ax.axvline(entry[key], color="grey", linestyle=style, linewidth=0.8, label=label)
        ax.axhline(0.0, color="black", linewidth=0.5)
        ax.legend(loc="lower right", fontsize=7)
    axes[0].set_ylabel("joystick feedback (-100 to 100)")
    save_figure(
        fig,
        path,
        f"Fig. 5. Shaded: ± 1 sd over the actions, clipped to the joystick's range; bins of {BIN_S:g} s",
    )


def _plot_accuracy(path: Path, by_epoch: Mapping[str, Any]) -> None:
    fig, ax = figure(7.0, 4.0)
    for condition, points in by_epoch.items():
        xs = np.arange(1, len(points) + 1)
        ms = np.array([p["mean"] for p in points])
        ss = np.array([p["sd"] for p in points])
        ax.plot(xs, ms, marker="o", label=condition)
        ax.fill_between(xs, np.clip(ms - ss, 0, 1), np.clip(ms + ss, 0, 1), alpha=0.12)
    n = next(iter(by_epoch.values()))[0]["n"] if by_epoch else 0
    ax.set_xlabel("epoch (one pass of the task)")
    ax.set_ylabel("greedy accuracy (share of the teacher's sequence)")
    ax.set_ylim(-0.05, 1.05)
    ax.set_title("Accuracy by epoch (the measure behind Table II's epochs to the highest accuracy)")
    ax.legend(loc="lower right")
    save_figure(
        fig, path, f"n = {n} sessions (teachers x seeds) per condition; shaded: ± 1 sd, clipped to [0, 1]"
    )
