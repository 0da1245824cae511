"""The sweep's figure: each measure against each swept parameter, the mean over seeds with a
95% t-interval (scipy.stats.t), the seeds' own values as dots behind it."""

from __future__ import annotations

import itertools
import math
import os
import textwrap
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator
from scipy import stats

from ilgm.sweep.grid import typed_values
from ilgm.sweep.point import MEASURES

__all__ = ["plot_sweep", "t_interval"]

RATES = {"train_success", "train_success_last20", "test_success", "test_power_share"}
MAX_SERIES = 6  # more combinations of the other parameters than this: pooled into one line


def t_interval(values: Sequence[float | None], level: float = 0.95) -> tuple[float, float, int]:
    """(mean, half-width, n) of the finite values; the half-width is the t-interval's
    (NaN for fewer than two values, where it is undefined)."""
    x = np.array([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    n = len(x)
    if n == 0:
        return math.nan, math.nan, 0
    if n == 1:
        return float(x[0]), math.nan, 1
    half = stats.t.ppf(0.5 + level / 2, n - 1) * x.std(ddof=1) / math.sqrt(n)
    return float(x.mean()), float(half), n


def _positions(values: list[object]) -> tuple[list[float], list[str] | None]:
    """x positions of a parameter's values: the numbers themselves, or 0..k-1 with labels."""
    if all(isinstance(v, int | float) for v in values):
        return [float(v) for v in values], None  # type: ignore[arg-type]
    return list(range(len(values))), [str(v) for v in values]


def plot_sweep(
    table: pa.Table,
    grid: Mapping[str, Sequence[object]],
    path: str | os.PathLike[str],
    experiment: str,
) -> Path:
    """Write the figure to ``path`` (PNG): one row per measure, one column per swept
    parameter (a single column against the seed when nothing but seeds is swept)."""
    rows = table.to_pylist()
    tags = list(grid)
    n_seeds = len({r["seed"] for r in rows})
    ncols = max(1, len(tags))
    fig = Figure(figsize=(max(6.4, 4.6 * ncols), 2.8 * len(MEASURES)), layout="constrained")
    axes = fig.subplots(len(MEASURES), ncols, squeeze=False)
    for i, (measure, label) in enumerate(MEASURES.items()):
        if not tags:
            _plot_seeds(axes[i][0], rows, measure, label)
            continue
        for j, tag in enumerate(tags):
            _plot_param(axes[i][j], rows, grid, tag, measure, label, legend=i == 0)
    swept = ", ".join(tags) if tags else "seeds only"
    fig.suptitle(
        f"{experiment}: sweep over {swept}\n{len(rows)} runs, {n_seeds} seeds; "
        "mean over seeds with 95% t-interval"
    )
    out = Path(path)
    fig.savefig(out, dpi=100, format="png")
    return out


def _plot_param(ax, rows, grid, tag, measure, label, *, legend: bool) -> None:
    values = typed_values(list(grid[tag]))
    x, ticks = _positions(values)
    others = [t for t in grid if t != tag]
    texts = list(itertools.product(*(grid[t] for t in others)))  # for the legend, as given
    combos = list(itertools.product(*(typed_values(list(grid[t])) for t in others)))
    pooled = len(combos) > MAX_SERIES
    series = [(None, None)] if pooled or not others else list(zip(combos, texts, strict=True))
    any_data = False
    for combo, text in series:
        means, halves = [], []
        for v, xpos in zip(values, x, strict=True):
            ys = [
                r[measure]
                for r in rows
                if r[tag] == v
                and (combo is None or all(r[t] == c for t, c in zip(others, combo, strict=True)))
            ]
            dots = [np.nan if y is None else y for y in ys]
            ax.plot([xpos] * len(ys), dots, "o", color="grey", alpha=0.4, markersize=4, zorder=3)
            mean, half, n = t_interval(ys)
            any_data |= n > 0
            means.append(mean)
            halves.append(0.0 if math.isnan(half) else half)  # one seed: no bar to draw
        name = (
            None
            if text is None
            else " ".join(f"{t}={c}" for t, c in zip(others, text, strict=True))
        )
        ax.errorbar(x, means, yerr=halves, marker="o", capsize=3, label=name)
    if ticks is not None:
        ax.set_xticks(x, ticks)
    elif len(x) <= 12:
        ax.set_xticks(x, list(grid[tag]))  # the swept values themselves, as given
    if not any_data:
        _no_data(ax)
    ax.set_xlabel(tag + (f" (pooled over {', '.join(others)})" if pooled else ""))
    _label(ax, measure, label, f"{label} vs {tag}")
    if legend and len(series) > 1:
        ax.legend(fontsize="small")


def _no_data(ax) -> None:
    ax.text(
        0.5,
        0.5,
        "no values (e.g. no successful test trials)",
        transform=ax.transAxes,
        ha="center",
        va="center",
        color="grey",
    )


def _plot_seeds(ax, rows, measure, label) -> None:
    seeds = [r["seed"] for r in rows]
    ys = [np.nan if r[measure] is None else r[measure] for r in rows]
    ax.plot(seeds, ys, "o", color="grey", alpha=0.6, label="seeds")
    mean, half, n = t_interval([r[measure] for r in rows])
    if not n:
        _no_data(ax)
    if not math.isnan(mean):
        ax.axhline(mean, color="C0", label="mean")
        if not math.isnan(half):
            ax.axhspan(mean - half, mean + half, color="C0", alpha=0.2, label="95% t-interval")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))
    ax.set_xlabel("seed")
    _label(ax, measure, label, f"{label} by seed")


def _label(ax, measure: str, label: str, title: str) -> None:
    ax.set_ylabel(textwrap.fill(label, 26), fontsize="small")
    ax.set_title(title, fontsize="medium")
    if measure in RATES:
        # Intervals of few seeds can pass 0 or 1; the axis keeps a rate's range in view.
        ax.set_ylim(-0.03, 1.03)
