"""The grasp renderings of the reproduction (Figs. 4-7, 10, 12): the arm, the hand and the
object drawn in 3-D (``draw_grasp``), the cameras that show the grip (``grip_views``,
``shared_views``), and the figures of rendered grasps, a row or a grid of panels
(``write_grasp_figure``, ``write_grasp_grid``). Angles are in degrees.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from ilgm.body.arm_hand import SEGMENTS, WRIST_JOINT  # noqa: E402
from ilgm.body.kinematics import forward_kinematics, segment_endpoints  # noqa: E402
from ilgm.viz.canvas import GRASP_PANELS, _wrap, save_figure  # noqa: E402
from ilgm.world.objects import Cube, Cylinder, Sphere  # noqa: E402
from ilgm.world.scene import Scene  # noqa: E402

_PART_COLOUR = {"arm": "#c9a27e", "palm": "#e0a878", "finger": "#d9825f", "thumb": "#a0522d"}
_OBJECT_COLOUR = "#4a7fb5"
# The renderings' type sizes in points (issue 30: 5- and 6-point ticks and labels were
# unreadable at the report's size).
TICK_PT = 8
LABEL_PT = 9
TITLE_PT = 9.5
LEGEND_PT = 9
# Said under every rendering of the paper's "sphere" (D13)
SPHERE_NOTE = (
    "the sphere is modelled and drawn as a regular dodecahedron, as in the original simulator"
)
_TABLE_COLOUR = "#9c8b6e"
# The movement's phases (motor.trial PHASE_*: transport, approach, enclosure) and colours.
PHASE_STYLE: dict[int, tuple[str, str]] = {
    0: ("transport to the via point", "#7f7f7f"),
    1: ("approach (fingers flexing at rate v)", "#1f77b4"),
    2: ("enclosure reflex", "#d62728"),
}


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
    # Readable at the size the report shows them (issue 30): 8-point ticks set off their tick
    # marks (a negative pad put the minus signs under them, "y up" read 300 above 450), and
    # the vertical axis's label upright from every camera (mplot3d turns it with the view,
    # upside down from some: "(ns) dn ʎ").
    ax.tick_params(labelsize=TICK_PT, pad=4)
    ax.set_xlabel("x right (su)", fontsize=LABEL_PT, labelpad=9)
    ax.set_ylabel("z away from body (su)", fontsize=LABEL_PT, labelpad=9)
    ax.zaxis.set_rotate_label(False)
    ax.set_zlabel("y up (su)", fontsize=LABEL_PT, labelpad=9, rotation=90)


def grasp_legend(fig, y: float = 0.0, sphere: bool = False) -> None:
    """The legend of every grasp rendering: the path's phases, the contacts, the unit, and
    (``sphere``) that the paper's sphere is drawn as the dodecahedron it is modelled as."""
    from matplotlib.lines import Line2D

    handles = [
        Line2D([], [], color=c, ls="--", lw=1.2, label=f"wrist path: {lab}")
        for lab, c in PHASE_STYLE.values()
    ]
    handles += [
        Line2D([], [], color="red", marker="o", ms=4, label="contact, arrow: its push direction"),
        Line2D([], [], color="magenta", marker="o", ms=4, label="the palm as a virtual finger"),
    ]
    # five columns fit a wide figure at this size; a narrower one takes three
    ncol = 5 if fig.get_figwidth() >= 17 else 3
    title = (
        "lengths in simulator units (su; the hand is about 330 su from wrist to middle fingertip)"
    )
    if sphere:
        title += "; " + SPHERE_NOTE
    fig.legend(
        handles=handles, loc="lower center", bbox_to_anchor=(0.5, y), ncol=ncol,
        fontsize=LEGEND_PT, frameon=False, title=_wrap(title, fig, LEGEND_PT),
        title_fontsize=LEGEND_PT,
    )  # fmt: skip


def _has_sphere(items) -> bool:
    return any(isinstance(it.scene.object, Sphere) for it in items)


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
    height = 4.0 * n_views + 2.5  # the suptitle, 6-line panel titles, the legend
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
            ax.set_title(f"{head}camera elev {el:.0f}°, azim {az:.0f}°", fontsize=TITLE_PT, pad=34)
    fig.suptitle(_wrap(suptitle, fig), fontsize=11, y=1.0 - 0.12 / height)
    grasp_legend(fig, sphere=_has_sphere(items))
    fig.subplots_adjust(
        left=0.02, right=0.98, bottom=0.8 / height, top=1.0 - 1.75 / height, wspace=0.1,
        hspace=0.4,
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
        ax.set_title(item.title, fontsize=TITLE_PT, pad=34)
    for i, lab in enumerate(row_labels):
        fig.text(
            0.01, 1 - (i + 0.5) / rows * 0.82 - 0.08, lab, rotation=90, va="center", fontsize=9
        )
    for j, lab in enumerate(col_labels):
        fig.text((j + 0.5) / cols, 0.915, lab, ha="center", fontsize=9)
    fig.suptitle(_wrap(suptitle + f" (every panel: camera elev {el:.0f}°, azim {az:.0f}°)",
                       fig), fontsize=11)  # fmt: skip
    grasp_legend(fig, sphere=_has_sphere(list(cells.values())))
    fig.subplots_adjust(left=0.04, right=0.99, bottom=0.1, top=0.88, wspace=0.08, hspace=0.35)
    return save_figure(fig, path, dpi=90, metadata={GRASP_PANELS: "yes"})
