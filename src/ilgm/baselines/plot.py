"""The learning-curve figure: test success against training trials, a panel per experiment,
a line per learner with its 95% band over seeds."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from ilgm.baselines.table import curves

__all__ = ["plot_curves"]


def plot_curves(records: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Write the figure of ``records`` (the tasks' records) to ``path`` (PNG)."""
    data = curves(records)
    panels = sorted({(e, p) for e, p, _ in data})
    if not panels:
        raise ValueError("no records to plot")
    cols = min(3, len(panels))
    rows = -(-len(panels) // cols)
    fig = Figure(figsize=(4.2 * cols, 3.3 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    for ax, (exp, profile) in zip(axes.flat, panels, strict=False):
        for (e, p, learner), d in sorted(data.items()):
            if (e, p) != (exp, profile):
                continue
            (line,) = ax.plot(d["trials"], d["success"], marker=".", label=learner)
            ax.fill_between(d["trials"], d["low"], d["high"], color=line.get_color(), alpha=0.2)
        ax.set_title(f"{exp.upper()} (task profile {profile})", fontsize=10)
        ax.set_xlabel("training trials")
        ax.set_ylabel("test success")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
