"""The reproduction's figures (``ilgm reproduce``): Hand Position maps (Figs. 3, 13b), grasp
renderings from viewpoints that show the grip (Figs. 4-7, 10, 12), hand-dowel orientation
difference curves (Figs. 8, 11) and Lockman mismatch scores (Fig. 9b).

Matplotlib only (Agg), so everything runs headless. Every function that writes a file writes it
atomically (a temporary file renamed) and returns its path. Angles are in degrees on every axis.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from ilgm.body.arm_hand import SEGMENTS, WRIST_JOINT  # noqa: E402
from ilgm.body.kinematics import forward_kinematics, segment_endpoints  # noqa: E402
from ilgm.world.objects import Cube, Cylinder, Sphere  # noqa: E402
from ilgm.world.scene import Scene  # noqa: E402

__all__ = [
    "GraspItem",
    "azimuth_edges",
    "draw_grasp",
    "elevation_edges",
    "grasp_legend",
    "grip_views",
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

_PART_COLOUR = {"arm": "#c9a27e", "palm": "#e0a878", "finger": "#d9825f", "thumb": "#a0522d"}
_OBJECT_COLOUR = "#4a7fb5"
_TABLE_COLOUR = "#9c8b6e"
OUTCOME_COLOUR = {"stable": "#1b7837", "lockman": "#e08214", "failed": "#8c8c8c"}
# The movement's phases (motor.trial PHASE_*: transport, approach, enclosure) and colours.
PHASE_STYLE: dict[int, tuple[str, str]] = {
    0: ("transport to the via point", "#7f7f7f"),
    1: ("approach (fingers flexing at rate v)", "#1f77b4"),
    2: ("enclosure reflex", "#d62728"),
}


# A PNG text key that marks a figure of rendered grasps (panels naming seed, test log and
# trial): the report says how to draw a panel again only under such figures (issue 24 h).
GRASP_PANELS = "ilgm-grasp-panels"


def has_grasp_panels(path: str | Path) -> bool:
    """Whether the PNG at ``path`` was written with rendered grasps' panels (``GRASP_PANELS``);
    False for a missing or unreadable file."""
    from PIL import Image

    try:
        with Image.open(path) as im:
            return im.info.get(GRASP_PANELS) == "yes"
    except (OSError, ValueError):
        return False


def save_figure(
    fig, path: str | Path, dpi: int = 110, metadata: Mapping[str, str] | None = None
) -> Path:
    """Save and close a figure atomically (a reader never sees half a PNG); ``metadata``: PNG
    text chunks."""
    from ilgm.viz.output import output_file

    path = Path(path)
    try:
        with output_file(path, ".png") as tmp:
            fig.savefig(tmp, dpi=dpi, metadata=dict(metadata) if metadata else None)
    finally:
        plt.close(fig)
    return path


def _wrap(text: str, fig, points: float = 11.0) -> str:
    # Wrap a title to the figure's width (about 0.55 em a character).
    import textwrap

    width = int(fig.get_figwidth() * 72 / (0.55 * points))
    return "\n".join(textwrap.fill(line, width) for line in text.split("\n"))


def write_message_figure(path: str | Path, title: str, message: str) -> Path:
    """A small PNG that says why a figure has nothing to show (e.g. no such grasp in the
    tests), so the report never points at a missing file."""
    fig = plt.figure(figsize=(6.4, 2.2))
    fig.text(0.5, 0.68, title, ha="center", va="center", fontsize=11, weight="bold")
    fig.text(0.5, 0.38, message, ha="center", va="center", fontsize=9, wrap=True)
    return save_figure(fig, path)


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


# -- grasp renderings -------------------------------------------------------------------------


def _to_plot(p) -> np.ndarray:
    # Plot axes: x right, z (away from the body) as depth, y up (mplot3d keeps its z up).
    p = np.asarray(p, dtype=float)
    return np.stack([p[..., 0], p[..., 2], p[..., 1]], axis=-1)


def _box_faces(center, rotation, half) -> list[np.ndarray]:
    s = np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)], dtype=float)
    corners = (s * np.asarray(half)) @ np.asarray(rotation).T + np.asarray(center)
    quads = [(0, 1, 3, 2), (4, 5, 7, 6), (0, 1, 5, 4), (2, 3, 7, 6), (0, 2, 6, 4), (1, 3, 7, 5)]
    return [corners[list(q)] for q in quads]


def object_faces(obj, max_half_length: float | None = None) -> list[np.ndarray]:
    """The object's surface as world polygons (for a translucent solid drawing). A dowel longer
    than ``2 * max_half_length`` is drawn cut there, without its caps (mplot3d does not clip
    to the axes, and the 700-long dowel would run far out of a close view)."""
    s = obj.solid()
    if isinstance(obj, Sphere):
        w = s.vertices @ s.rotation.T + s.center
        return [w[f] for f in s.faces]
    if isinstance(obj, Cube):
        return _box_faces(s.center, s.rotation, s.dims)
    if isinstance(obj, Cylinder):
        r, half = float(s.dims[0]), float(s.dims[1])
        cut = max_half_length is not None and half > max_half_length
        if cut:
            half = float(max_half_length)
        t = np.linspace(0.0, 2.0 * np.pi, 25)
        ring = np.stack([np.zeros_like(t), r * np.cos(t), r * np.sin(t)], axis=1)
        ends = [(ring + [x, 0.0, 0.0]) @ s.rotation.T + s.center for x in (-half, half)]
        faces = [] if cut else [ends[0], ends[1]]
        for k in range(len(t) - 1):
            faces.append(np.array([ends[0][k], ends[0][k + 1], ends[1][k + 1], ends[1][k]]))
        return faces
    raise TypeError(f"no drawing for {type(obj).__name__}")


def add_polygons(ax, faces: Sequence[np.ndarray], **style) -> None:
    """Add polygons to a 3D axis, one collection per vertex count. mplot3d pads a ragged list
    (a dowel's 25-point caps with its 4-point sides) with uninitialised memory and scales the
    axes by it (matplotlib 3.11), which now and then raised "Axis limits cannot be NaN or
    Inf"."""
    by_size: dict[int, list[np.ndarray]] = {}
    for f in faces:
        by_size.setdefault(len(f), []).append(f)
    for group in by_size.values():
        ax.add_collection3d(Poly3DCollection(group, **style))


def _wrist_path(trial) -> np.ndarray:
    # every posture (a path is a few dozen to a few hundred steps), so that phases index it
    return np.array([forward_kinematics(qq)[1][WRIST_JOINT] for qq in np.asarray(trial.path_q)])


def draw_grasp(
    ax,
    trial,
    scene: Scene,
    *,
    contacts=None,
    show_path: bool = True,
    show_arm: bool = True,
    bounds: tuple[np.ndarray, float] | None = None,
) -> None:
    """Draw a trial's final posture (capsules as thick lines), the object as a translucent
    solid, the table as a translucent board, the contacts (virtual palm in magenta) with their
    push directions, and the wrist's path (dotted) on a 3D axis. ``bounds`` (world centre,
    half width) crops the board to the frame (mplot3d does not clip polygons)."""
    ends = segment_endpoints(trial.q_final, trial.hand)
    for sg, (a, b) in zip(SEGMENTS, ends, strict=True):
        if sg.part == "arm" and not show_arm:
            continue
        pa, pb = _to_plot(a), _to_plot(b)
        arm = sg.part == "arm"
        ax.plot(
            [pa[0], pb[0]],
            [pa[1], pb[1]],
            [pa[2], pb[2]],
            color=_PART_COLOUR[sg.part],
            lw=9.0 if arm else max(2.0, sg.radius * 0.42),
            alpha=0.55 if arm else 1.0,
            solid_capstyle="round",
            zorder=3,
            axlim_clip=True,  # the arm runs far out of a close frame
        )
    # The palm as a plate between the metacarpals (wrist side to knuckles), so that its
    # orientation reads at a glance.
    meta = [i for i, sg in enumerate(SEGMENTS) if sg.part == "palm"]
    if len(meta) >= 2:
        plate = np.vstack([ends[meta[0], 0], ends[meta, 1], ends[meta[-1], 0]])
        ax.add_collection3d(
            Poly3DCollection(
                [_to_plot(plate)],
                facecolor=_PART_COLOUR["palm"],
                edgecolor="#8b5a2b",
                linewidths=0.5,
                alpha=0.85,
            )
        )
    reach = None if bounds is None else float(bounds[1]) * 1.2
    faces = [_to_plot(f) for f in object_faces(scene.object, reach)]
    add_polygons(
        ax, faces, facecolor=_OBJECT_COLOUR, edgecolor="#1f4e79", linewidths=0.4, alpha=0.28
    )
    if scene.table is not None:
        t = scene.table
        xr, zr = list(t.x_range), list(t.z_range)
        if bounds is not None:
            bc, bh = np.asarray(bounds[0], dtype=float), float(bounds[1])
            xr = [max(xr[0], bc[0] - bh), min(xr[1], bc[0] + bh)]
            zr = [max(zr[0], bc[2] - bh), min(zr[1], bc[2] + bh)]
        c = [(xr[0] + xr[1]) / 2, t.top - t.thickness / 2, (zr[0] + zr[1]) / 2]
        half = [max(0.0, (xr[1] - xr[0]) / 2), t.thickness / 2, max(0.0, (zr[1] - zr[0]) / 2)]
        tf = [_to_plot(f) for f in _box_faces(c, np.eye(3), half)]
        ax.add_collection3d(
            Poly3DCollection(
                tf, facecolor=_TABLE_COLOUR, edgecolor="#5e5240", linewidths=0.4, alpha=0.22
            )
        )
    if show_path and len(trial.path_q) > 1:
        wp = _to_plot(_wrist_path(trial))
        phases = np.asarray(trial.path_phase)
        for ph, (_, colour) in PHASE_STYLE.items():
            idx = np.flatnonzero(phases == ph)
            if idx.size:  # each phase joined to the posture before it: no gaps
                idx = np.concatenate([[max(0, idx[0] - 1)], idx])
                ax.plot(wp[idx, 0], wp[idx, 1], wp[idx, 2], color=colour, lw=1.0, ls="--",
                        axlim_clip=True)  # fmt: skip
    for ct in trial.contacts if contacts is None else contacts:
        p = _to_plot(ct.point)
        col = "magenta" if getattr(ct, "virtual", False) else "red"
        ax.scatter(*p, color=col, s=16, depthshade=False, zorder=5)
        d = _to_plot(ct.direction) * 45.0
        ax.quiver(*p, *d, color=col, lw=0.9, arrow_length_ratio=0.3)


def _sphere_directions(n: int = 600) -> np.ndarray:
    # Evenly spread unit vectors (a Fibonacci lattice): the candidate camera directions.
    k = np.arange(n) + 0.5
    y = 1.0 - 2.0 * k / n
    r = np.sqrt(1.0 - y * y)
    phi = np.pi * (3.0 - np.sqrt(5.0)) * k
    return np.stack([r * np.cos(phi), y, r * np.sin(phi)], axis=1)


_CANDIDATES = _sphere_directions()


def _grip_cost(trial, scene: Scene, contacts, d: np.ndarray) -> np.ndarray:
    # A camera direction's cost for one grasp: looking across the grip's opposition axis
    # (both sides of the grip in profile), across the forearm (the arm does not hide the
    # hand), about 20 degrees above the horizontal (below it under a table above the object),
    # rather from the fingertips' side than from behind the hand.
    ends = segment_endpoints(trial.q_final, trial.hand)
    names = [sg.name for sg in SEGMENTS]
    fa = ends[names.index("forearm")]
    f = (fa[1] - fa[0]) / np.linalg.norm(fa[1] - fa[0])
    pts = np.array([c.point for c in (trial.contacts if contacts is None else contacts)])
    if len(pts) >= 2 and np.ptp(pts, axis=0).max() > 1e-6:
        o = np.linalg.svd(pts - pts.mean(axis=0), full_matrices=False)[2][0]
    else:  # no grip to speak of: the hand's across-knuckles axis
        o = np.asarray(trial.path_hand_rotation[-1])[:, 0]
    below = scene.table is not None and scene.table.bottom > scene.center[1]
    target = np.sin(np.radians(-20.0 if below else 20.0))
    cost = (d @ o) ** 2 + 0.5 * (d @ f) ** 2 + 0.4 * (d[:, 1] - target) ** 2
    return cost + 0.3 * np.maximum(0.0, d @ f)


def _candidates(scenes: Sequence[Scene]) -> np.ndarray:
    # Only cameras between 15 below and 50 above the horizontal (mirrored under a table above
    # the object): steeper views flatten the hand onto the object.
    below = any(sc.table is not None and sc.table.bottom > sc.center[1] for sc in scenes)
    lo, hi = (-50.0, 15.0) if below else (-15.0, 50.0)
    el_c = np.degrees(np.arcsin(np.clip(_CANDIDATES[:, 1], -1.0, 1.0)))
    return _CANDIDATES[(el_c >= lo) & (el_c <= hi)]


def _as_views(d: np.ndarray, cost: np.ndarray) -> list[tuple[float, float]]:
    first = int(np.argmin(cost))
    far = d @ d[first] < 0.5  # the second view at least 60 degrees from the first
    second = int(np.flatnonzero(far)[np.argmin(cost[far])])
    views = []
    for k in (first, second):
        dp = _to_plot(d[k])
        az = float(np.degrees(np.arctan2(dp[1], dp[0])))
        el = float(np.degrees(np.arcsin(np.clip(dp[2], -1.0, 1.0))))
        views.append((round(el, 1), round(az, 1)))
    return views


def grip_views(trial, scene: Scene, contacts=None) -> list[tuple[float, float]]:
    """Two (elevation, azimuth) viewpoints that show one grasp's grip: across the grip's
    opposition axis and the forearm, about 20 degrees above the horizontal; the second the
    best one at least 60 degrees from the first."""
    d = _candidates([scene])
    return _as_views(d, _grip_cost(trial, scene, contacts, d))


# A dowel (SE3) is seen from the infant's side, along z, and from its right: its tilt lies in
# the frontal plane, so that a horizontal dowel looks horizontal and a vertical one vertical
# (a camera per panel made the horizontal dowel look vertical).
DOWEL_VIEWS: tuple[tuple[float, float], tuple[float, float]] = ((12.0, -78.0), (12.0, 10.0))


def shared_views(items: Sequence[GraspItem]) -> list[tuple[float, float]]:
    """One camera pair for several grasps (a figure, or all of an experiment's figures): the
    grip views that suit them together (the summed cost), or ``DOWEL_VIEWS`` for the dowel.
    Panels side by side from different cameras cannot be compared."""
    if not items:
        return list(DOWEL_VIEWS)
    if any(isinstance(it.scene.object, Cylinder) for it in items):
        return list(DOWEL_VIEWS)
    d = _candidates([it.scene for it in items])
    cost = sum(_grip_cost(it.trial, it.scene, it.contacts, d) for it in items)
    return _as_views(d, cost)


def _frame(ax, scene: Scene, span: float, focus=None) -> None:
    from matplotlib.ticker import MaxNLocator

    c = _to_plot(np.asarray(scene.center if focus is None else focus, dtype=float))
    ax.set_xlim(c[0] - span, c[0] + span)
    ax.set_ylim(c[1] - span, c[1] + span)
    ax.set_zlim(c[2] - span, c[2] + span)
    ax.set_box_aspect((1, 1, 1))
    ax.grid(False)  # the grid competes with the hand's lines; a few numbered ticks stay
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_major_locator(MaxNLocator(3))
    ax.tick_params(labelsize=5, pad=-2)
    ax.set_xlabel("x right (su)", fontsize=6, labelpad=-8)
    ax.set_ylabel("z away from body (su)", fontsize=6, labelpad=-8)
    ax.set_zlabel("y up (su)", fontsize=6, labelpad=-8)


def grasp_legend(fig, y: float = 0.0) -> None:
    """The legend of every grasp rendering: the path's phases, the contacts, the unit."""
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color=c, ls="--", lw=1.2, label=f"wrist path: {lab}")
        for lab, c in PHASE_STYLE.values()
    ]
    handles += [
        Line2D([], [], color="red", marker="o", ms=4, label="contact, arrow: its push direction"),
        Line2D([], [], color="magenta", marker="o", ms=4, label="the palm as a virtual finger"),
    ]
    # five columns fit a figure of three or more grasps; a narrower one takes three
    ncol = 5 if fig.get_figwidth() >= 12 else 3
    fig.legend(
        handles=handles, loc="lower center", bbox_to_anchor=(0.5, y), ncol=ncol, fontsize=7,
        frameon=False, title="lengths in simulator units (su; the hand is about 330 su from "
        "wrist to middle fingertip)", title_fontsize=7,
    )  # fmt: skip


@dataclass
class GraspItem:
    """One grasp to render: the executed trial, its scene, a title, the contacts to draw (the
    evaluation's, with the virtual palm), and views (None: ``grip_views``)."""

    trial: object
    scene: Scene
    title: str
    contacts: tuple | None = None
    views: Sequence[tuple[float, float]] | None = None


def _grasp_span(item: GraspItem) -> tuple[float, np.ndarray]:
    # Frame the whole object and the hand (wrist to fingertips), not the whole arm.
    ends = segment_endpoints(item.trial.q_final, item.trial.hand)
    hand = ends[[i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"]].reshape(-1, 3)
    pts = np.vstack([hand, *object_faces(item.scene.object)])
    focus = (pts.max(axis=0) + pts.min(axis=0)) / 2.0
    r = float(np.max(np.abs(pts - focus))) + 40.0
    return max(r, 170.0), focus


def write_grasp_figure(
    path: str | Path,
    items: Sequence[GraspItem],
    *,
    suptitle: str,
    n_views: int = 2,
    views: Sequence[tuple[float, float]] | None = None,
) -> Path:
    """A figure with one column per grasp and ``n_views`` rows of viewpoints, every column
    from the same cameras (``views``, by default ``shared_views(items)``), each panel titled,
    the legend below."""
    n = max(1, len(items))
    views = list(views) if views is not None else shared_views(items)
    height = 4.0 * n_views + 2.0  # the suptitle, 4-line panel titles, the legend
    fig = plt.figure(figsize=(max(4.2 * n, 7.0), height))
    for k, item in enumerate(items):
        span, focus = _grasp_span(item)
        for v in range(n_views):
            el, az = views[v % len(views)]
            ax = fig.add_subplot(n_views, n, v * n + k + 1, projection="3d")
            draw_grasp(ax, item.trial, item.scene, contacts=item.contacts, bounds=(focus, span))
            _frame(ax, item.scene, span, focus)
            ax.view_init(elev=el, azim=az)
            head = item.title + "\n" if v == 0 else ""
            ax.set_title(f"{head}camera elev {el:.0f}°, azim {az:.0f}°", fontsize=8, pad=10)
    fig.suptitle(_wrap(suptitle, fig), fontsize=11, y=1.0 - 0.12 / height)
    grasp_legend(fig)
    fig.subplots_adjust(
        left=0.02, right=0.98, bottom=0.7 / height, top=1.0 - 1.25 / height, wspace=0.1,
        hspace=0.15,
    )  # fmt: skip
    return save_figure(fig, path, dpi=100, metadata={GRASP_PANELS: "yes"})


def write_grasp_grid(
    path: str | Path,
    cells: Mapping[tuple[int, int], GraspItem],
    shape: tuple[int, int],
    *,
    suptitle: str,
    row_labels: Sequence[str] = (),
    col_labels: Sequence[str] = (),
    views: Sequence[tuple[float, float]] | None = None,
) -> Path:
    """Grasps on a grid (row 0 at the top), all from one camera: Fig. 12's nine locations."""
    rows, cols = shape
    views = list(views) if views is not None else shared_views(list(cells.values()))
    el, az = views[0]
    fig = plt.figure(figsize=(3.8 * cols, 3.9 * rows + 1.6))
    for (i, j), item in cells.items():
        ax = fig.add_subplot(rows, cols, i * cols + j + 1, projection="3d")
        span, focus = _grasp_span(item)
        draw_grasp(ax, item.trial, item.scene, contacts=item.contacts, bounds=(focus, span))
        _frame(ax, item.scene, span, focus)
        ax.view_init(elev=el, azim=az)
        ax.set_title(item.title, fontsize=8, pad=10)
    for i, lab in enumerate(row_labels):
        fig.text(
            0.01, 1 - (i + 0.5) / rows * 0.82 - 0.08, lab, rotation=90, va="center", fontsize=9
        )
    for j, lab in enumerate(col_labels):
        fig.text((j + 0.5) / cols, 0.915, lab, ha="center", fontsize=9)
    fig.suptitle(_wrap(suptitle + f" (every panel: camera elev {el:.0f}°, azim {az:.0f}°)",
                       fig), fontsize=11)  # fmt: skip
    grasp_legend(fig)
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.1, top=0.88, wspace=0.08, hspace=0.35)
    return save_figure(fig, path, dpi=90, metadata={GRASP_PANELS: "yes"})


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
