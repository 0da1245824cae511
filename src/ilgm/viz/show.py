"""`ilgm show`: a logged trial as a still from named viewpoints, as an animation of the whole
movement, and as an interactive 3D page (``ilgm.viz.html3d``).

Lengths are in the simulator's units (su; docs/body.md: an infant hand is about 330 su from
the wrist to the middle fingertip). The force arrows' lengths are proportional to the
minimising force magnitudes f_i of eq. 4 (dimensionless, f_i >= f_min), the longest drawn
80 su long. Matplotlib (Agg) only, so it runs headless; the GIF is written with Pillow, the
MP4 with ffmpeg where it is installed.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from matplotlib.legend import Legend  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.ticker import MaxNLocator  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

from ilgm.analysis.grasp_class import grasp_label  # noqa: E402
from ilgm.body.arm_hand import SEGMENTS, WRIST_JOINT  # noqa: E402
from ilgm.body.kinematics import forward_kinematics, segment_endpoints  # noqa: E402
from ilgm.motor.trial import PHASE_APPROACH, PHASE_ENCLOSURE, PHASE_TRANSPORT  # noqa: E402
from ilgm.viz.canvas import save_figure  # noqa: E402
from ilgm.viz.grasp_figures import (  # noqa: E402
    _box_faces,
    add_polygons,
    grip_views,
    object_faces,
)

__all__ = [
    "VIEWS",
    "caption",
    "fit_width",
    "frame_box",
    "still_figure",
    "write_animation",
    "write_still",
]

UNIT = "su"  # the simulator's length unit (docs/body.md)
SCALE_BAR = 100.0  # su
LONGEST_ARROW = 80.0  # su, the largest force's arrow
# Named viewpoints as (elevation, azimuth) of mplot3d's camera, the plot axes being world
# x (right), z (away from the body), y (up); "grip" is computed per trial (grip_views).
VIEWS: dict[str, tuple[str, tuple[float, float] | None]] = {
    "front": ("front: facing the infant (from +z)", (12.0, 90.0)),
    "side": ("side: from the infant's right (from +x)", (12.0, 0.0)),
    "top": ("top: from above (from +y)", (89.0, -90.0)),
    "grip": ("across the grip", None),
}
PHASES = {
    PHASE_TRANSPORT: ("transport to the via point", "#7f7f7f"),
    PHASE_APPROACH: ("approach (fingers flexing at rate v)", "#1f77b4"),
    PHASE_ENCLOSURE: ("enclosure reflex", "#d62728"),
}
_PART = {"arm": "#c9a27e", "palm": "#e0a878", "finger": "#d9825f", "thumb": "#a0522d"}
_OBJECT, _TABLE = "#4a7fb5", "#9c8b6e"


def _p(a) -> np.ndarray:
    # world (x, y, z) -> plot (x, z, y): mplot3d keeps its third axis up, the world's up is y
    a = np.asarray(a, dtype=float)
    return np.stack([a[..., 0], a[..., 2], a[..., 1]], axis=-1)


def physics_verdict(out) -> str:
    """MuJoCo's verdict on a trial's grasp in words (successModel physics, issue 30)."""
    if not out.simulated:
        return f"not simulated in MuJoCo ({out.reason or 'cannot hold'}): not held"
    if out.lifted:
        slip = 1000 * (out.lift_slip_m or 0.0)
        return f"held and lifted in MuJoCo (slip {slip:.1f} mm through the lift and the shake)"
    if out.held:
        return "held in MuJoCo, then dropped in the lift and the shake"
    why = f" ({out.reason})" if out.reason else ""
    return f"not held in MuJoCo: it slipped out under gravity{why}"


def caption(item) -> str:
    """Which trial, the grasp in words, E_min with its terms, rs. Under a physics success
    model MuJoCo's verdict comes first and E_min only beside it (issue 30)."""
    ev = item.evaluation
    e = ev.error
    if e.evaluable:
        terms = (
            f"E_min = {e.value:.3f} (force {e.force:.3f} + torque {e.torque:.3f} + slip "
            f"{e.slip:.3f})"
        )
    else:
        terms = f"E_min not evaluable: {e.reason or 'fewer than two contacts'}"
    grasp = grasp_label(ev.grasp_class, [c.segment for c in ev.contacts])
    verdict = "success" if ev.success else "failure"
    physics = getattr(ev, "physics", None)
    if physics is not None:
        return (
            f"{item.where}; condition {item.condition.label}\n{grasp}: "
            f"{physics_verdict(physics)}: {verdict}; rs = {ev.reward:.3f}\n"
            f"  the criterion beside it (not what judged the success): {terms}"
        )
    return (
        f"{item.where}; condition {item.condition.label}\n{grasp}: {verdict}; {terms}; "
        f"rs = {ev.reward:.3f}"
    )


def _hand_points(q, hand: str = "ours") -> np.ndarray:
    ends = segment_endpoints(q, hand)
    return ends[[i for i, sg in enumerate(SEGMENTS) if sg.part != "arm"]].reshape(-1, 3)


def frame_box(item) -> tuple[np.ndarray, float]:
    """(world centre, half width) of a cube holding the whole object, the final hand and the
    wrist's path near the object, with a margin: the same frame for every view and frame."""
    scene = item.condition.scene
    faces = object_faces(scene.object)
    pts = [
        np.vstack(faces),
        _hand_points(item.evaluation.trial.q_final, item.evaluation.trial.hand),
    ]
    pts = np.vstack(pts)
    centre = (pts.max(axis=0) + pts.min(axis=0)) / 2.0
    half = float(np.max(pts.max(axis=0) - pts.min(axis=0))) / 2.0 + 50.0
    return centre, max(half, 180.0)


def _wrist_path(path_q) -> np.ndarray:
    return np.array([forward_kinematics(q)[1][WRIST_JOINT] for q in path_q])


def _draw_body(ax, q, hand: str = "ours") -> None:
    ends = segment_endpoints(q, hand)
    for sg, (a, b) in zip(SEGMENTS, ends, strict=True):
        pa, pb = _p(a), _p(b)
        arm = sg.part == "arm"
        ax.plot(
            [pa[0], pb[0]],
            [pa[1], pb[1]],
            [pa[2], pb[2]],
            color=_PART[sg.part],
            lw=9.0 if arm else max(2.0, sg.radius * 0.42),
            alpha=0.55 if arm else 1.0,
            solid_capstyle="round",
            axlim_clip=True,
        )
    meta = [i for i, sg in enumerate(SEGMENTS) if sg.part == "palm"]
    plate = np.vstack([ends[meta[0], 0], ends[meta, 1], ends[meta[-1], 0]])
    ax.add_collection3d(
        Poly3DCollection(
            [_p(plate)], facecolor=_PART["palm"], edgecolor="#8b5a2b", lw=0.5, alpha=0.85
        )
    )


def _draw_world(ax, scene, box: tuple[np.ndarray, float]) -> None:
    faces = [_p(f) for f in object_faces(scene.object)]
    add_polygons(ax, faces, facecolor=_OBJECT, edgecolor="#1f4e79", lw=0.4, alpha=0.25)
    if scene.table is not None:
        t, (c, h) = scene.table, box
        xr = [max(t.x_range[0], c[0] - h), min(t.x_range[1], c[0] + h)]
        zr = [max(t.z_range[0], c[2] - h), min(t.z_range[1], c[2] + h)]
        mid = [(xr[0] + xr[1]) / 2, t.top - t.thickness / 2, (zr[0] + zr[1]) / 2]
        half = [max(0.0, (xr[1] - xr[0]) / 2), t.thickness / 2, max(0.0, (zr[1] - zr[0]) / 2)]
        ax.add_collection3d(
            Poly3DCollection(
                [_p(f) for f in _box_faces(mid, np.eye(3), half)],
                facecolor=_TABLE,
                edgecolor="#5e5240",
                lw=0.4,
                alpha=0.22,
            )
        )


def _draw_path(ax, wrist: np.ndarray, phases: np.ndarray) -> None:
    pw = _p(wrist)
    for ph, (_, colour) in PHASES.items():
        idx = np.flatnonzero(phases == ph)
        if idx.size == 0:
            continue
        # join each phase to the point before it, so that the path has no gaps
        idx = np.concatenate([[max(0, idx[0] - 1)], idx])
        seg = pw[idx]
        ax.plot(seg[:, 0], seg[:, 1], seg[:, 2], color=colour, lw=1.4, ls="--", axlim_clip=True)


def _draw_contacts(ax, ev, *, labels: bool = True) -> None:
    forces = np.asarray(ev.error.forces, dtype=float) if ev.error.evaluable else None
    fmax = float(np.nanmax(forces)) if forces is not None and forces.size else 0.0
    for k, ct in enumerate(ev.contacts):
        p = _p(ct.point)
        col = "magenta" if ct.virtual else "red"
        ax.scatter(*p, color=col, s=22, depthshade=False, zorder=6)
        f = None if forces is None or fmax <= 0 else float(forces[k])
        length = 45.0 if f is None else LONGEST_ARROW * f / fmax
        d = _p(ct.direction) * length
        ax.quiver(*p, *d, color=col, lw=1.2, arrow_length_ratio=0.25)
        if labels and f is not None:
            tip = p + d
            ax.text(*tip, f" f={f:.2f}", color=col, fontsize=6, zorder=7)


def _scale_bar(ax, box: tuple[np.ndarray, float], view: tuple[float, float]) -> list:
    # Along the screen's horizontal (so that no view foreshortens it), near the frame's
    # lower front corner.
    c, h = _p(box[0]), box[1]
    az = np.radians(view[1])
    across = np.array([-np.sin(az), np.cos(az), 0.0])
    toward = np.array([np.cos(az), np.sin(az), 0.0])  # toward the camera
    start = c - across * 0.85 * h + toward * 0.85 * h - np.array([0.0, 0.0, 0.85 * h])
    if view[0] > 80:  # from above: the screen's vertical is the depth axis
        start = c - across * 0.85 * h - toward * 0.85 * h + np.array([0.0, 0.0, 0.0])
    end = start + across * SCALE_BAR
    (bar,) = ax.plot(*np.stack([start, end]).T, color="black", lw=3)
    label = ax.text(*((start + end) / 2 + [0, 0, 0.05 * h]), f"{SCALE_BAR:.0f} {UNIT}",
                    fontsize=7, ha="center")  # fmt: skip
    return [bar, label]


def _axes(ax, box: tuple[np.ndarray, float], view: tuple[float, float]) -> None:
    c, h = _p(box[0]), box[1]
    ax.set_xlim(c[0] - h, c[0] + h)
    ax.set_ylim(c[1] - h, c[1] + h)
    ax.set_zlim(c[2] - h, c[2] + h)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=view[0], azim=view[1])
    ax.tick_params(labelsize=6, pad=0)
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):  # a few round numbers: enough to read lengths
        axis.set_major_locator(MaxNLocator(4))
    ax.set_xlabel(f"x, right ({UNIT})", fontsize=7, labelpad=-4)
    ax.set_ylabel(f"z, away from body ({UNIT})", fontsize=7, labelpad=-4)
    ax.set_zlabel(f"y, up ({UNIT})", fontsize=7, labelpad=-4)
    if view[0] > 80:  # seen edge-on from above: its ticks would pile up
        ax.set_zticks([])
        ax.set_zlabel("")


def _views(item, names: Sequence[str]) -> list[tuple[str, tuple[float, float]]]:
    out = []
    for name in names:
        title, view = VIEWS[name]
        if view is None:
            tr = item.evaluation.trial
            view = grip_views(tr, item.condition.scene, item.evaluation.contacts)[0]
        out.append((f"{title} (elev {view[0]:.0f}°, azim {view[1]:.0f}°)", view))
    return out


def _legend(fig, *, contacts: bool = True) -> Legend:
    handles = [
        Line2D([], [], color=c, ls="--", lw=1.4, label=f"wrist path: {lab}")
        for lab, c in PHASES.values()
    ]
    if contacts:
        handles += [
            Line2D(
                [],
                [],
                color="red",
                marker="o",
                ls="-",
                label="contact, arrow: force f_i along its push direction (eq. 4)",
            ),  # fmt: skip
            Line2D(
                [],
                [],
                color="magenta",
                marker="o",
                ls="-",
                label="the palm as a virtual finger (D10)",
            ),  # fmt: skip
        ]
    handles.append(Line2D([], [], color="black", lw=3, label=f"scale bar {SCALE_BAR:.0f} {UNIT}"))
    return fig.legend(handles=handles, loc="lower center", ncol=3, fontsize=7, frameon=False)


def fit_width(fig: Figure, artists: Sequence, margin: float = 0.15) -> None:
    """Widen ``fig`` until each of ``artists`` (centred texts, the legend) fits whole with
    ``margin`` inches either side: a single view's panel is narrower than the caption and the
    legend (issue 24 a). Axes placed in figure fractions widen with the figure; text keeps its
    size in points."""
    renderer = fig.canvas.get_renderer()
    need = max(a.get_window_extent(renderer).width for a in artists) / fig.dpi + 2 * margin
    if need > fig.get_figwidth():
        fig.set_figwidth(need)


def write_still(
    items: Sequence,
    path: str | Path,
    *,
    views: Sequence[str] = ("front", "side", "top", "grip"),
    beside: Sequence[tuple[str, np.ndarray]] | None = None,
) -> Path:
    """A PNG: one row per trial, one column per named view (``VIEWS``), the final posture with
    the contacts and their forces, the wrist's path by phase, a scale bar; ``beside``: a
    (title, RGB image) per trial drawn in a last column (``ilgm show --mujoco``: MuJoCo's
    rendering, ``ilgm.physics.view.mujoco_panels``)."""
    from ilgm.viz.output import check_output

    check_output(path)  # a folder is refused before the drawing
    return save_figure(still_figure(items, views, beside=beside), path, dpi=100)


def still_figure(
    items: Sequence,
    views: Sequence[str] = ("front", "side", "top", "grip"),
    *,
    beside: Sequence[tuple[str, np.ndarray]] | None = None,
) -> Figure:
    """The figure ``write_still`` saves (a matplotlib Figure), the caption and the legend
    whole whatever the number of views; ``beside`` as ``write_still``'s."""
    if beside is not None and len(beside) != len(items):
        raise ValueError(f"{len(beside)} images beside {len(items)} trials")
    n, m = len(items), len(views) + (beside is not None)
    # Laid out in inches: per trial a two-line caption, then the panels with their titles;
    # the legend at the bottom.
    row, cap, panel, legend, width = 4.6, 0.55, 3.6, 0.9, 3.7 * m
    height = n * row + legend + 0.1
    fig = plt.figure(figsize=(width, height))
    texts = []
    for r, item in enumerate(items):
        top = height - 0.1 - r * row
        texts.append(
            fig.text(0.5, top / height, caption(item), ha="center", va="top", fontsize=8.5)
        )
        box = frame_box(item)
        tr = item.evaluation.trial
        wrist = _wrist_path(tr.path_q)
        for k, (title, view) in enumerate(_views(item, views)):
            rect = (k / m + 0.01, (top - cap - 0.3 - panel) / height, 1 / m - 0.02, panel / height)
            ax = fig.add_axes(rect, projection="3d")
            _draw_world(ax, item.condition.scene, box)
            _draw_body(ax, tr.q_final, tr.hand)
            _draw_path(ax, wrist, np.asarray(tr.path_phase))
            _draw_contacts(ax, item.evaluation)
            _scale_bar(ax, box, view)
            _axes(ax, box, view)
            ax.set_title(title, fontsize=8)
        if beside is not None:  # the last column: an image (MuJoCo's state), uncropped
            title, image = beside[r]
            rect = (1 - 1 / m + 0.01, (top - cap - 0.3 - panel) / height, 1 / m - 0.02)
            ax = fig.add_axes((*rect, panel / height))
            ax.imshow(image)
            ax.set_axis_off()
            ax.set_title(title, fontsize=8, wrap=True)
    fit_width(fig, [*texts, _legend(fig)])
    return fig


MAX_FPS = 120  # frames a second: more than any screen shows
MIN_ANIMATION_PX = 980  # the animation's least width in pixels
ANIMATION_PT = 10  # its titles' size in points: 14 px at 100 dpi
MAX_DURATION_S = 3600.0  # an hour of one movement is already a slide show


def frame_indices(n_steps: int, fps: int, duration: float | None, hold_s: float = 1.0):
    """The path postures to draw: one frame per MG step, or resampled to ``duration`` seconds;
    then the last posture held ``hold_s`` seconds (with the contacts)."""
    if duration is None:
        idx = np.arange(n_steps)
    else:
        idx = np.unique(np.round(np.linspace(0, n_steps - 1, max(2, int(fps * duration)))))
    hold = np.full(max(1, int(round(fps * hold_s))), n_steps - 1)
    return np.concatenate([idx.astype(int), hold])


def write_animation(
    item,
    path: str | Path,
    *,
    fps: int = 12,
    duration: float | None = None,
    views: Sequence[str] = ("grip", "side"),
    dpi: int = 100,
    progress: bool = False,
) -> Path:
    """The whole movement (transport, approach, enclosure) as a GIF (Pillow) or an MP4
    (ffmpeg), one frame per MG step unless ``duration`` (seconds) resamples it; at least
    ``MIN_ANIMATION_PX`` wide at ``dpi``. ``progress``: a bar over the frames on stderr."""
    from matplotlib import animation

    from ilgm import bounds

    # Here, where they enter: a negative duration drew one frame, a huge one or a huge fps
    # allocated fps x duration sample points before a frame was drawn.
    fps = bounds.count(fps, "fps")
    if fps > MAX_FPS:
        raise bounds.BoundError(f"fps = {fps} is above its bound {MAX_FPS}")
    if duration is not None:
        duration = bounds.positive(duration, "duration (seconds)", maximum=MAX_DURATION_S)

    from ilgm.viz.output import check_output, output_file

    path = check_output(path)  # before minutes of frames
    suffix = path.suffix.lower()
    if suffix not in (".gif", ".mp4"):
        raise ValueError(f"{path}: the animation is written as .gif or .mp4")
    if suffix == ".mp4" and not animation.writers.is_available("ffmpeg"):
        raise ValueError("MP4 needs ffmpeg, which is not installed here: write a .gif instead")
    tr = item.evaluation.trial
    path_q, phases = np.asarray(tr.path_q), np.asarray(tr.path_phase)
    box = frame_box(item)
    wrist = _wrist_path(path_q)
    chosen = _views(item, views)
    # Sized in inches for ANIMATION_PT text at dpi: 64 dpi made a 460 px GIF whose titles
    # could not be read (issue 24 b).
    fig = plt.figure(figsize=(max(4.9 * len(chosen), MIN_ANIMATION_PX / dpi), 5.4))
    axes = [fig.add_subplot(1, len(chosen), k + 1, projection="3d") for k in range(len(chosen))]
    frames = frame_indices(len(path_q), fps, duration)
    head = caption(item)
    last = len(path_q) - 1

    # Drawn once; each frame moves the body's lines and extends the path (redrawing the
    # scene per frame costs several times more).
    bodies, paths = [], []
    for ax, (title, view) in zip(axes, chosen, strict=True):
        _draw_world(ax, item.condition.scene, box)
        _draw_body(ax, path_q[0], tr.hand)
        bodies.append((ax.lines[-len(SEGMENTS) :], ax.collections[-1]))
        paths.append(
            {ph: ax.plot([], [], [], color=c, lw=1.4, ls="--")[0] for ph, (_, c) in PHASES.items()}
        )
        _scale_bar(ax, box, view)
        _axes(ax, box, view)
        ax.set_title(title, fontsize=ANIMATION_PT)
    title = fig.suptitle(head, fontsize=ANIMATION_PT)
    pw = _p(wrist)
    shown = [False]

    def draw(t: int) -> None:
        ends = segment_endpoints(path_q[t], tr.hand)
        meta = [i for i, sg in enumerate(SEGMENTS) if sg.part == "palm"]
        plate = _p(np.vstack([ends[meta[0], 0], ends[meta, 1], ends[meta[-1], 0]]))
        for (lines, palm), lines_by_phase in zip(bodies, paths, strict=True):
            for line, (a, b) in zip(lines, ends, strict=True):
                pa, pb = _p(a), _p(b)
                seg = np.stack([pa, pb])
                line.set_data_3d(seg[:, 0], seg[:, 1], seg[:, 2])
            palm.set_verts([plate])
            for ph, line in lines_by_phase.items():
                idx = np.flatnonzero(phases[: t + 1] == ph)
                if idx.size:
                    idx = np.concatenate([[max(0, idx[0] - 1)], idx])
                line.set_data_3d(pw[idx, 0], pw[idx, 1], pw[idx, 2])
        if t == last and not shown[0]:
            shown[0] = True
            for ax in axes:
                _draw_contacts(ax, item.evaluation, labels=False)
        label = PHASES.get(int(phases[t]), ("?", "k"))[0]
        title.set_text(f"{head}\nMG step {t + 1} of {last + 1}: {label}")

    legend = _legend(fig, contacts=False)
    for text in legend.get_texts():
        text.set_fontsize(ANIMATION_PT - 1)
    fig.subplots_adjust(left=0.0, right=1.0, bottom=0.12, top=0.82, wspace=0.05)
    # Frames rendered once each (an Animation object renders each twice: to the canvas, then
    # again to the writer).
    fig.set_dpi(dpi)
    longest = max((lab for lab, _ in PHASES.values()), key=len)
    title.set_text(f"{head}\nMG step {last + 1} of {last + 1}: {longest}")  # for the width
    fit_width(fig, [title, legend])
    from tqdm import tqdm

    # the frames take tens of seconds: say how far (issue 24 b)
    frames = tqdm(frames, desc="frames", unit="frame", disable=not progress, leave=False)
    canvas = fig.canvas
    try:
        with output_file(path, suffix) as tmp:
            if suffix == ".gif":
                from PIL import Image

                images = []
                for t in frames:
                    draw(int(t))
                    canvas.draw()
                    rgba = np.asarray(canvas.buffer_rgba())
                    images.append(Image.fromarray(rgba[..., :3]).quantize(colors=128))
                images[0].save(
                    tmp,
                    save_all=True,
                    append_images=images[1:],
                    duration=round(1000 / fps),
                    loop=0,
                    format="GIF",
                )
            else:
                writer = animation.FFMpegWriter(fps=fps)
                with writer.saving(fig, tmp, dpi):
                    for t in frames:
                        draw(int(t))
                        writer.grab_frame()
    finally:
        plt.close(fig)
    return path
