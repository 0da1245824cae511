"""The learning-curve figure: test success against training trials, a panel per experiment,
a line per learner with its 95% band over seeds (the band of ``ilgm.baselines.table.curves``).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

from matplotlib.figure import Figure

from ilgm.baselines.names import LEARNERS
from ilgm.baselines.table import curves

__all__ = ["plot_curves"]


def plot_curves(records: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """Write the figure of ``records`` (the tasks' records) to ``path`` (PNG)."""
    data = curves(records)
    panels = sorted({e for e, _, _ in data})
    if not panels:
        raise ValueError("no records to plot")
    cols = min(3, len(panels))
    rows = -(-len(panels) // cols)
    fig = Figure(figsize=(4.2 * cols, 3.3 * rows), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False)
    order = {name: i for i, name in enumerate(LEARNERS)}
    for ax, exp in zip(axes.flat, panels, strict=False):
        mine = [(k, d) for k, d in data.items() if k[0] == exp]
        for (_, profile, learner), d in sorted(mine, key=lambda kd: order.get(kd[0][2], 99)):
            label = learner  # the ILGM learners' names say their task's profile
            if profile != "paper" and not learner.startswith("ilgm-"):
                label = f"{learner} ({profile} task)"
            color = f"C{order.get(learner, len(order)) % 10}"  # a learner's colour in every panel
            ax.plot(d["trials"], d["success"], marker=".", label=label, color=color)
            ax.fill_between(d["trials"], d["low"], d["high"], color=color, alpha=0.2)
        ax.set_title(exp.upper(), fontsize=10)
        ax.set_xlabel("training trials")
        ax.set_ylabel("test success")
        ax.set_ylim(bottom=0)
        ax.legend(fontsize=7)
    for ax in list(axes.flat)[len(panels) :]:
        ax.set_visible(False)
    path = Path(path)
    fig.savefig(path, dpi=110)
    return path
