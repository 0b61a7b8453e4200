"""``report.png`` of a replay: forces per wheel, mu with +-2 sigma and the truth, excitation, slips.

Drawn from the bounded series (:mod:`.series`): each bin as its min-max band
and its mean, so spikes stay visible however long the bag.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.axes import Axes

from tire_eucb.replay.series import BinnedSeries
from tire_eucb.vehicle.wheels import WHEEL_NAMES

REPORT_PNG = "report.png"

_COLOURS = ("tab:blue", "tab:orange", "tab:green", "tab:red")

MARGINS = {"left": 0.08, "right": 0.985, "bottom": 0.035, "top": 0.965, "hspace": 0.08}
"""Fixed margins of the 11 x 16 inch figure, room for the y labels and the x label; a third of
the drawing time went to ``tight_layout`` measuring them (it draws the figure once more)."""


def _band(ax: Axes, series: BinnedSeries, name: str, label: str, colour: str, scale: float = 1.0) -> None:
    t, lo, hi, mean = series.arrays()
    if not len(t):
        return
    k = series.channel(name)
    t = t - series.t0
    ax.fill_between(t, scale * lo[:, k], scale * hi[:, k], color=colour, alpha=0.2, linewidth=0)
    ax.plot(t, scale * mean[:, k], color=colour, linewidth=0.8, label=label)


def _friction(ax: Axes, friction: BinnedSeries, truth: BinnedSeries, axis: str, colour: str) -> None:
    t, _, _, mean = friction.arrays()
    if len(t):
        mu, std = mean[:, friction.channel(f"mu_{axis}")], mean[:, friction.channel(f"std_{axis}")]
        t = t - friction.t0
        ax.fill_between(t, mu - 2 * std, mu + 2 * std, color=colour, alpha=0.2, linewidth=0)
        ax.plot(t, mu, color=colour, linewidth=1.0, label=f"mu_{axis} +- 2 sigma")
    tt, _, _, tmean = truth.arrays()
    if len(tt):
        ax.plot(tt - truth.t0, tmean[:, truth.channel(f"mu_{axis}")], color=colour, linestyle="--", linewidth=1.0,
                label=f"true mu_{axis}")  # fmt: skip


def draw_report(path: Path, series: Mapping[str, BinnedSeries], title: str) -> None:
    """Draw the report into ``path`` (PNG).

    Parameters
    ----------
    path : Path
        Destination.
    series : mapping
        ``"forces"``, ``"friction"``, ``"truth"`` series of the replay (:mod:`.run`);
        empty when nothing was processed.
    title : str
        Figure title (the bag's name).
    """
    fig, axes = plt.subplots(7, 1, figsize=(11, 16), sharex=True)
    fig.suptitle(f"tire-eucb replay: {title}")
    if series:
        forces, friction, truth = series["forces"], series["friction"], series["truth"]
        for ax, q, label in zip(axes[:3], ("fx", "fy", "fz"), ("F_x [N]", "F_y [N]", "F_z [N]"), strict=True):
            for w, colour in zip(WHEEL_NAMES, _COLOURS, strict=True):
                _band(ax, forces, f"{q}_{w}", w.upper(), colour)
            ax.set_ylabel(label)
        _friction(axes[3], friction, truth, "x", "tab:blue")
        _friction(axes[3], friction, truth, "y", "tab:red")
        axes[3].set_ylabel("mu [-]")
        _band(axes[4], friction, "excitation_x", "x", "tab:blue")
        _band(axes[4], friction, "excitation_y", "y", "tab:red")
        axes[4].set_ylabel("excitation [-]")
        for w, colour in zip(WHEEL_NAMES, _COLOURS, strict=True):
            _band(axes[5], forces, f"kappa_{w}", w.upper(), colour)
            _band(axes[6], forces, f"alpha_{w}", w.upper(), colour, scale=float(np.degrees(1.0)))
        axes[5].set_ylabel("kappa [-]")
        axes[6].set_ylabel("alpha [deg]")
    for ax in axes:
        ax.grid(True, linewidth=0.3)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(loc="upper right", fontsize=7, ncol=4)
    axes[-1].set_xlabel("time since the first input stamp [s]")
    fig.subplots_adjust(**MARGINS)
    fig.savefig(path, dpi=90)
    plt.close(fig)
