"""The figure of ``ilgm diagnose`` (``ilgm.analysis.concentration``): over training, per layer,
the peak against uniform, the entropy against log2 n and the mass on plans that held, each
with the layer's own activation (solid) and the other one (dashed); the final Hand Position
peak per condition (SE4: a map of the grid, the nodes trained on marked) and the budget per
condition; the final weights of W_AH against their start and one trial's step."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from ilgm.analysis.concentration import summary_rows

__all__ = ["plot_report"]

_COLOUR = {"V": "#1b9e77", "H": "#d95f02", "R": "#7570b3"}


def plot_report(report: dict[str, Any], path: str | Path) -> Path:
    """Draw ``report`` (``diagnose``'s) to the PNG ``path``; returns the path."""
    from ilgm.viz.canvas import plt, save_figure

    plt.rcParams.update({"font.size": 11})
    fig, axes = plt.subplots(2, 3, figsize=(16, 9.5))
    rows = summary_rows(report)
    lr = report["learner"]
    own, other = lr["layerActivation"], lr["compared_with"]
    for layer in report["layers"]:
        mine = [r for r in rows if r["layer"] == layer]
        t = [r["trial"] for r in mine]
        col = _COLOUR[layer]
        ax = axes[0, 0]
        mean = [r["peak_x_n"][0] for r in mine]
        ax.plot(t, mean, "-o", color=col, label=f"{layer} ({own})")
        ax.fill_between(t, [r["peak_x_n"][1] for r in mine], [r["peak_x_n"][2] for r in mine],
                        color=col, alpha=0.15)  # fmt: skip
        ax.plot(t, [r["other_peak_x_n"] for r in mine], "--", color=col, label=f"{layer} ({other})")
        ax = axes[0, 1]
        ax.plot(t, [r["entropy_ratio"][0] for r in mine], "-o", color=col, label=f"{layer} ({own})")
        ax.plot(t, [r["other_entropy_ratio"] for r in mine], "--", color=col)
        ax = axes[0, 2]
        held = [r for r in mine if r.get("held_conditions")]
        if held:
            th = [r["trial"] for r in held]
            ratio = [r["held_mass"] / r["held_chance"] for r in held]
            ax.plot(th, ratio, "-o", color=col, label=f"{layer} ({own})")
            ax.plot(th, [r["other_held_mass"] / r["held_chance"] for r in held], "--", color=col)
    axes[0, 0].axhline(1.0, color="k", lw=0.8)
    axes[0, 0].set(xlabel="trial", ylabel="peak probability x n  (1 = uniform)",
                   title="Peak against uniform (band: range over conditions)")  # fmt: skip
    axes[0, 0].legend(fontsize=9, ncol=2)
    axes[0, 1].axhline(1.0, color="k", lw=0.8)
    axes[0, 1].set(xlabel="trial", ylabel="entropy / log2 n  (1 = uniform)", title="Entropy")
    axes[0, 1].legend(fontsize=9)
    axes[0, 2].axhline(1.0, color="k", lw=0.8)
    axes[0, 2].set(xlabel="trial", ylabel="mass on held units / their share",
                   title="Mass on the plans that held (1 = uniform)")  # fmt: skip
    if axes[0, 2].lines[1:]:
        axes[0, 2].legend(fontsize=9)
    _map_or_bars(axes[1, 0], axes[1, 1], report, fig)
    _weights(axes[1, 2], report)
    fig.suptitle(
        f"ilgm diagnose: {report['experiment']}, seed {report['seed']}, {report['profile']}, "
        f"{report['trials_done']} trials; {own} (solid) against {other} (dashed"
        + (f", T = {lr['softmaxTemperature']:g} x rate)" if other == "softmax" else ")"),
        fontsize=13,
    )
    fig.tight_layout()
    return save_figure(fig, path)


def _map_or_bars(ax_peak, ax_budget, report: dict[str, Any], fig) -> None:
    conds = report["conditions"]
    peak = np.array([c["snapshots"][-1]["H"]["peak_x_n"] for c in conds])
    trials = np.array([c["trials"] for c in conds])
    tried = np.array([c["distinct_tried"].get("H", 0) for c in conds])
    grid = report.get("grid")
    if grid and len(conds) == grid["PAR"] * grid["MER"] and len(conds) > 1:
        shape = (grid["PAR"], grid["MER"])
        im = ax_peak.imshow(peak.reshape(shape), origin="lower", cmap="viridis")
        fig.colorbar(im, ax=ax_peak, label="H peak x n (final)")
        ys, xs = np.nonzero(trials.reshape(shape))
        ax_peak.plot(xs, ys, "w.", ms=6, label="trained on")
        ax_peak.set(xlabel="MER node", ylabel="PAR node", title="H peak per grid node (final)")
        ax_peak.legend(fontsize=9, loc="upper right")
        im = ax_budget.imshow(tried.reshape(shape), origin="lower", cmap="magma")
        fig.colorbar(im, ax=ax_budget, label="distinct H units tried")
        title = f"Budget per node: H units tried (of {report['sizes']['H']})"
        ax_budget.set(xlabel="MER node", ylabel="PAR node", title=title)
        return
    x = np.arange(len(conds))
    labels = [c["label"][:18] for c in conds]
    ax_peak.bar(x, peak, color=_COLOUR["H"])
    ax_peak.axhline(1.0, color="k", lw=0.8)
    ax_peak.set(ylabel="H peak x n (final)", title="H peak per condition (final)")
    ax_peak.set_xticks(x, labels, rotation=30, ha="right", fontsize=9)
    ax_budget.bar(x - 0.2, trials, 0.4, label="trials")
    ax_budget.bar(x + 0.2, tried, 0.4, label=f"H units tried (of {report['sizes']['H']})")
    ax_budget.set(title="Budget per condition")
    ax_budget.set_xticks(x, labels, rotation=30, ha="right", fontsize=9)
    ax_budget.legend(fontsize=9)


def _weights(ax, report: dict[str, Any]) -> None:
    rows = {w["matrix"]: w for w in report["snapshots"][-1]["weights"]}
    w = rows.get("W_AH")
    if w is None:
        return
    series = [
        (s["trial"], {x["matrix"]: x for x in s["weights"]}["W_AH"]) for s in report["snapshots"]
    ]
    t = [s[0] for s in series]
    for key, style in (("max", "-o"), ("median", "-s"), ("min", "-^")):
        ax.plot(t, [s[1][key] for s in series], style, color=_COLOUR["H"], label=f"W_AH {key}")
    start, rate, neg = w["start"], w["rate"], report["learner"]["negReinforcement"]
    ax.axhline(start, color="k", lw=0.8, label="start")
    ax.axhline(start + rate, color="g", ls=":", label="start + one reward of 1")
    ax.axhline(start + 10 * rate * neg, color="r", ls=":", label="start + 10 failures")
    ax.axhline(0.0, color="grey", lw=0.6)
    ax.set(xlabel="trial", ylabel="weight", title="W_AH against one trial's step (eta_AH)")
    ax.legend(fontsize=8)
