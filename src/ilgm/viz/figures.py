"""The reproduction's plots (``ilgm reproduce``): Hand Position maps (Figs. 3, 13b) and SE4's
location maps, hand-dowel orientation difference curves (Figs. 8, 11) and Lockman mismatch
scores (Fig. 9b). The grasp renderings (Figs. 4-7, 10, 12) are ``viz.grasp_figures``', what
every figure shares (saving, the message figure) ``viz.canvas``'; both are importable from here.

Matplotlib only (Agg), so everything runs headless. Every function that writes a file writes it
atomically (a temporary file renamed) and returns its path. Angles are in degrees on every axis.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

# The figures' shared parts and the grasp renderings, importable from here as before the split.
from ilgm.viz.canvas import (  # noqa: E402
    GRASP_PANELS,
    OUTCOME_COLOUR,
    _wrap,
    has_grasp_panels,
    save_figure,
    write_message_figure,
)
from ilgm.viz.grasp_figures import (  # noqa: E402
    PHASE_STYLE,
    GraspItem,
    add_polygons,
    draw_grasp,
    grasp_legend,
    grip_views,
    object_faces,
    shared_views,
    write_grasp_figure,
    write_grasp_grid,
)

__all__ = [
    "GRASP_PANELS",
    "OUTCOME_COLOUR",
    "PHASE_STYLE",
    "GraspItem",
    "add_polygons",
    "azimuth_edges",
    "draw_grasp",
    "elevation_edges",
    "grasp_legend",
    "grip_views",
    "has_grasp_panels",
    "object_faces",
    "shared_views",
    "plot_hand_position_map",
    "save_figure",
    "write_grasp_figure",
    "write_grasp_grid",
    "write_hand_position_maps",
    "write_location_maps",
    "write_message_figure",
    "write_mismatch_scores",
    "write_orientation_curves",
]


# -- Hand Position maps (Figs. 3, 13b) --------------------------------------------------------


def azimuth_edges(azimuth_deg: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Cell edges over [-180, 180] for circular azimuth centres (ascending, 360/n apart from
    -180), and the column order: the -180 cell is split between both ends of the axis, so the
    map reads -180..180 without a jump. Returns (edges, index of the centre for each cell)."""
    a = np.asarray(azimuth_deg, dtype=float)
    n = a.size
    if n == 1:
        return np.array([-180.0, 180.0]), np.array([0])
    mids = (a[:-1] + a[1:]) / 2.0
    if not np.isclose(n * (a[1] - a[0]), 360.0):
        # a range that does not go round (hpRanges simulator: -30..90, both ends preferred):
        # plain cells, the end ones half cells, nothing wrapped
        return np.concatenate([[a[0] - (mids[0] - a[0])], mids, [a[-1] + (a[-1] - mids[-1])]]), (
            np.arange(n)
        )
    last_mid = (a[-1] + a[0] + 360.0) / 2.0  # between the last centre and -180 + 360
    if np.isclose(a[0], -180.0):
        edges = np.concatenate([[-180.0], mids, [last_mid, 180.0]])
        order = np.concatenate([np.arange(n), [0]])
    else:  # centres not starting at -180: the wrap cell straddles +-180
        first = last_mid - 360.0
        edges = np.concatenate([[-180.0, first], mids, [last_mid, 180.0]])
        order = np.concatenate([[n - 1], np.arange(n), [0]])
    return edges, order


def elevation_edges(elevation_deg: np.ndarray) -> np.ndarray:
    """Cell edges for elevation centres spanning [-90, 90] (the end cells are half cells)."""
    e = np.asarray(elevation_deg, dtype=float)
    if e.size == 1:
        return np.array([-90.0, 90.0])
    mids = (e[:-1] + e[1:]) / 2.0
    return np.concatenate(
        [[max(-90.0, e[0] - (mids[0] - e[0]))], mids, [min(90.0, e[-1] + (e[-1] - mids[-1]))]]
    )


def plot_hand_position_map(
    ax,
    prob_az_el: np.ndarray,
    azimuth_deg: np.ndarray,
    elevation_deg: np.ndarray,
    *,
    cmap: str = "viridis",
    norm: Normalize | None = None,
    labels: bool = True,
    mark_peak: bool = True,
):
    """Draw an (azimuth, elevation) probability map; returns the QuadMesh (for a colour bar)."""
    p = np.asarray(prob_az_el, dtype=float)
    az_e, order = azimuth_edges(azimuth_deg)
    el_e = elevation_edges(elevation_deg)
    mesh = ax.pcolormesh(az_e, el_e, p[order].T, cmap=cmap, norm=norm, shading="flat")
    ax.set_xlim(-180, 180)
    ax.set_ylim(-90, 90)
    if labels:
        ax.set_xticks([-180, -90, 0, 90, 180])
        ax.set_yticks([-90, -45, 0, 45, 90])
        ax.set_xlabel("azimuth α (deg): 0 near side, +90 right, ±180 far side")
        ax.set_ylabel("elevation β (deg): < 0 below the object")
        ax.axhline(0, color="white", lw=0.6, ls=":")
        ax.axvline(0, color="white", lw=0.6, ls=":")
    else:
        ax.set_xticks([])
        ax.set_yticks([])
    if mark_peak and p.size:
        i, j = np.unravel_index(int(np.argmax(p)), p.shape)
        a, e = float(np.asarray(azimuth_deg)[i]), float(np.asarray(elevation_deg)[j])
        ax.plot([a], [e], marker="x", color="red", ms=8 if labels else 4, mew=2 if labels else 1)
        if labels:
            ax.text(
                0.01,
                0.99,
                f"× peak: α {a:.0f}°, β {e:.0f}°",
                transform=ax.transAxes,
                ha="left",
                va="top",
                color="red",
                fontsize=8,
                bbox={"facecolor": "white", "alpha": 0.8, "edgecolor": "none", "pad": 1.5},
            )
    return mesh


def write_hand_position_maps(
    path: str | Path,
    panels: Sequence[tuple[str, np.ndarray, np.ndarray, np.ndarray]],
    *,
    suptitle: str,
    notes: Sequence[str] | None = None,
) -> Path:
    """One (azimuth, elevation) map per panel: (title, prob (n_az, n_el), azimuths, elevations),
    each with its colour bar."""
    n = len(panels)
    fig, axes = plt.subplots(1, n, figsize=(6.0 * n, 4.9), squeeze=False)
    for k, (title, prob, az, el) in enumerate(panels):
        ax = axes[0, k]
        mesh = plot_hand_position_map(ax, prob, az, el)
        ax.set_title(title + (f"\n{notes[k]}" if notes else ""), fontsize=9.5)
        cb = fig.colorbar(mesh, ax=ax, fraction=0.046, pad=0.03)
        cb.set_label("probability (Hand Position, summed over radius)", fontsize=8)
    fig.suptitle(suptitle, fontsize=11)
    fig.tight_layout()
    return save_figure(fig, path)


def corner_labels(nodes: Sequence[tuple[float, float]]) -> dict[int, tuple[float, float]]:
    """Fig. 13's labels 1-4 (the paper marks four locations in a and b, without saying which
    in the text): ours are the grid's corners, 1 top left, 2 top right, 3 bottom right, 4
    bottom left, as (PAR, MER)."""
    pars = sorted({float(p) for p, _ in nodes})
    mers = sorted({float(m) for _, m in nodes})
    return {
        1: (pars[-1], mers[0]),
        2: (pars[-1], mers[-1]),
        3: (pars[0], mers[-1]),
        4: (pars[0], mers[0]),
    }


def write_location_maps(
    path: str | Path,
    maps: Mapping[tuple[float, float], np.ndarray],
    azimuth_deg: np.ndarray,
    elevation_deg: np.ndarray,
    *,
    train_nodes: Sequence[tuple[float, float]],
    test_locations: Sequence[tuple[float, float]] = (),
    suptitle: str,
) -> Path:
    """Fig. 13: (a) the training grid and the untrained test locations in (MER, PAR), the
    labels 1-4 and the shoulder O; (b) one small (azimuth, elevation) map per object location,
    laid out as the workspace (MER left to right, PAR bottom to top), in a colour map of the
    probability relative to uniform (log scale, each map to its own largest departure from
    uniform); (c) the four labelled locations' maps, large, with their axes and ranges."""
    from matplotlib.colors import LogNorm

    fig = plt.figure(figsize=(19.0, 8.2))
    locs = sorted(maps)
    labels = corner_labels(locs) if locs else {}
    ax_a = fig.add_axes((0.04, 0.14, 0.22, 0.68))
    tn = np.asarray(train_nodes, dtype=float)
    ax_a.scatter(tn[:, 1], tn[:, 0], s=18, color="black", label="training nodes")
    if len(test_locations):
        tl = np.asarray(test_locations, dtype=float)
        ax_a.scatter(
            tl[:, 1], tl[:, 0], s=14, marker="x", color="#d6604d", label="untrained test locations"
        )
    for k, (p, m) in labels.items():
        ax_a.annotate(str(k), (m, p), xytext=(6, 4), textcoords="offset points", fontsize=12,
                      weight="bold", color="#b2182b")  # fmt: skip
    ax_a.plot([0], [0], marker="o", ms=12, mfc="none", mec="#2166ac", mew=2)
    ax_a.annotate("O (shoulder, straight behind)", (0, 0), xytext=(4, -16),
                  textcoords="offset points", color="#2166ac", fontsize=8)  # fmt: skip
    ax_a.set_xlabel("MER: object azimuth from the shoulder (deg), right +")
    ax_a.set_ylabel("PAR: object elevation from the shoulder (deg), up +")
    ax_a.set_title("a: object locations (sphere patch, radius gridRAD)", fontsize=10)
    ax_a.set_aspect("equal")
    ax_a.legend(fontsize=7, loc="upper left", bbox_to_anchor=(0.0, -0.12), ncol=2)
    ax_a.grid(alpha=0.3)

    pars = sorted({p for p, _ in locs})
    mers = sorted({m for _, m in locs})
    # Probability relative to uniform, on a log scale centred on 1: the learned differences
    # are small against the uniform start, and grey on grey hid them (the first version).
    n_units = int(np.asarray(next(iter(maps.values()))).size) if locs else 1
    # Each map on its own scale, to its largest departure from uniform: one scale for all
    # left most maps white (issue 24 h: a quick run's maps depart from uniform by 0.1% at the
    # grid's corners, 10% at its middle). The scale stops at 64 times above or below uniform:
    # units at zero probability would otherwise stretch it over decades.
    cap = 64.0
    ratio = {
        k: np.clip(np.asarray(v, dtype=float) * n_units, 1 / cap, cap) for k, v in maps.items()
    }
    span = {k: float(np.clip(np.exp(np.max(np.abs(np.log(r)))), 1.0 + 1e-6, cap))
            for k, r in ratio.items()}  # fmt: skip
    norms = {k: LogNorm(1.0 / s, s) for k, s in span.items()}
    cmap = "RdBu_r"
    left, bottom, width, height = 0.31, 0.08, 0.40, 0.80
    nx, ny = len(mers), len(pars)
    cw, ch = width / max(1, nx), height / max(1, ny)
    mesh = None
    corner_of = {v: k for k, v in labels.items()}
    for (p, m), r in ratio.items():
        i, j = mers.index(m), pars.index(p)
        ax = fig.add_axes(
            (left + i * cw + 0.05 * cw, bottom + j * ch + 0.06 * ch, 0.9 * cw, 0.86 * ch)
        )
        mesh = plot_hand_position_map(
            ax, r, azimuth_deg, elevation_deg, cmap=cmap, norm=norms[(p, m)], labels=False,
            mark_peak=False,
        )  # fmt: skip
        for sp in ax.spines.values():
            sp.set_linewidth(0.4)
        if (p, m) in corner_of:
            ax.text(0.03, 0.95, str(corner_of[(p, m)]), transform=ax.transAxes, fontsize=9,
                    weight="bold", color="black", va="top")  # fmt: skip
            for sp in ax.spines.values():
                sp.set_linewidth(1.6)
        if j == 0:
            ax.set_xlabel(f"{m:g}", fontsize=7, labelpad=1)
        if i == 0:
            ax.set_ylabel(f"{p:g}", fontsize=7, labelpad=1, rotation=0, ha="right", va="center")
    fig.text(left + width / 2, 0.02, "MER of the object (deg), left to right; inside each "
             "patch: azimuth α -180..180 across, elevation β -90..90 up", ha="center",
             fontsize=9)  # fmt: skip
    fig.text(left - 0.03, bottom + height / 2, "PAR of the object (deg), bottom to top",
             rotation=90, va="center", ha="center", fontsize=9)  # fmt: skip
    fig.text(left + width / 2, bottom + height + 0.025, "b: Hand Position distribution (summed "
             "over radius) at each object location", ha="center", fontsize=10)  # fmt: skip
    if mers and pars and min(mers) <= 0 <= max(mers) and min(pars) <= 0 <= max(pars):
        fx = left + (np.interp(0.0, mers, np.arange(nx)) + 0.5) * cw
        fy = bottom + (np.interp(0.0, pars, np.arange(ny)) + 0.5) * ch
        fig.text(fx, fy, "O", color="#2166ac", fontsize=13, weight="bold", ha="center", va="center")
    # c: the four labelled locations, large
    for k, (p, m) in labels.items():
        col, row = {1: (0, 0), 2: (1, 0), 3: (1, 1), 4: (0, 1)}[k]  # as the grid's corners
        ax = fig.add_axes((0.735 + col * 0.1, 0.52 - row * 0.40, 0.08, 0.30))
        plot_hand_position_map(ax, ratio[(p, m)], azimuth_deg, elevation_deg, cmap=cmap,
                               norm=norms[(p, m)], labels=False, mark_peak=False)  # fmt: skip
        ax.set_xticks([-180, 0, 180])
        ax.set_yticks([-90, 0, 90])
        ax.tick_params(labelsize=7)
        ax.set_title(f"{k}: PAR {p:g}°, MER {m:g}°\n(1/{span[(p, m)]:.4g} to "
                     f"{span[(p, m)]:.4g} x uniform)", fontsize=8)  # fmt: skip
        if row == 1:
            ax.set_xlabel("azimuth α (deg)", fontsize=7)
        if col == 0:
            ax.set_ylabel("elevation β (deg)", fontsize=7)
    fig.text(0.825, bottom + height + 0.025, "c: the labelled locations", ha="center", fontsize=10)
    if mesh is not None:
        from matplotlib.cm import ScalarMappable
        from matplotlib.colors import Normalize

        cax = fig.add_axes((0.935, bottom, 0.01, height))
        cb = fig.colorbar(ScalarMappable(Normalize(-1.0, 1.0), cmap), cax=cax)
        cb.set_ticks([-1.0, 0.0, 1.0])
        cb.set_ticklabels(["1/s", "1 (uniform)", "s"])
        lo, hi = min(span.values()), max(span.values())
        cb.set_label(f"probability / uniform (log scale); s: each map's largest departure from "
                     f"uniform\n(here {lo:.4g} to {hi:.3g}); red: favoured, blue: avoided",
                     fontsize=8)  # fmt: skip
    fig.suptitle(suptitle, fontsize=11)
    return save_figure(fig, path, dpi=100)


# -- orientation curves and mismatch scores (Figs. 8, 9b, 11) --------------------------------


def write_orientation_curves(
    path: str | Path,
    panels: Sequence[Sequence[dict]],
    *,
    suptitle: str,
    t: np.ndarray,
) -> Path:
    """A grid of panels (rows of dicts: title, curves (k, len(t)) degrees, outcomes (k,) of
    "stable"/"lockman"/"failed"); each curve drawn thin in its outcome's colour."""
    rows, cols = len(panels), max(len(r) for r in panels)
    fig, axes = plt.subplots(
        rows, cols, figsize=(4.4 * cols, 3.2 * rows + 0.6), squeeze=False, sharey=True
    )
    for i, row in enumerate(panels):
        for j in range(cols):
            ax = axes[i, j]
            if j >= len(row):
                ax.axis("off")
                continue
            p = row[j]
            curves = np.asarray(p.get("curves", np.zeros((0, len(t)))), dtype=float)
            outs = list(p.get("outcomes", []))
            for y, o in zip(curves, outs, strict=False):
                ax.plot(t, y, color=OUTCOME_COLOUR.get(o, "#8c8c8c"), lw=0.9, alpha=0.55)
            if len(curves) == 0:
                ax.text(
                    0.5,
                    0.5,
                    p.get("empty", "no trials in this class"),
                    ha="center",
                    va="center",
                    transform=ax.transAxes,
                    fontsize=9,
                    color="#666666",
                )
            ax.set_title(p.get("title", ""), fontsize=9)
            ax.set_xlim(0, 1)
            ax.set_ylim(-3, 93)
            ax.set_yticks([0, 15, 30, 45, 60, 75, 90])
            ax.grid(alpha=0.3)
            if i == rows - 1:
                ax.set_xlabel("normalised reach time (transport and approach)")
            if j == 0:
                ax.set_ylabel("hand - dowel orientation\ndifference (deg)")
    handles = [plt.Line2D([], [], color=c, lw=2) for c in OUTCOME_COLOUR.values()]
    fig.legend(
        handles,
        ["stable grasp (our criterion)", "Lockman grasp only", "no grasp"],
        loc="lower center",
        fontsize=8,
        ncol=3,
        frameon=False,
    )
    fig.suptitle(_wrap(suptitle, fig), fontsize=11)
    fig.tight_layout(rect=(0, 0.04, 1, 0.95))
    return save_figure(fig, path)


def write_mismatch_scores(
    path: str | Path,
    times: Sequence[float],
    series: Sequence[dict],
    *,
    suptitle: str,
) -> Path:
    """Mean Lockman mismatch scores (0 match .. 4 maximal) at points of the reach: each series
    a dict of label, means, errors (95% half-widths or None), linestyle."""
    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    for s in series:
        ax.errorbar(
            times,
            s["means"],
            yerr=s.get("errors"),
            ls=s.get("linestyle", "-"),
            marker="o",
            color=s.get("color", "black"),
            capsize=3,
            label=s["label"],
        )
    ax.set_xticks(list(times))
    ax.set_xticklabels([f"{x:g}" for x in times])
    ax.set_xlabel("normalised reach time (0 onset, 1 contact)")
    ax.set_ylabel("mean mismatch score round(8x/π)\n(0 match .. 4 maximal)")
    ax.set_ylim(-0.1, 4.2)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=9)
    ax.set_title(suptitle, fontsize=10)
    fig.tight_layout()
    return save_figure(fig, path)
