"""Rendering of a trial: the arm/hand capsules, the object, the table, the contacts and their
push directions, from a chosen viewpoint. Matplotlib only (Agg), so it runs headless."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm.body.arm_hand import SEGMENTS  # noqa: E402
from ilgm.body.kinematics import segment_endpoints  # noqa: E402
from ilgm.world.objects import Cube, Cylinder, Sphere, _dodecahedron_face_normals  # noqa: E402
from ilgm.world.scene import Scene  # noqa: E402

_PART_COLOUR = {"arm": "#c9a27e", "palm": "#e0b48c", "finger": "#d9925f", "thumb": "#b86a3c"}


def _to_plot(p: np.ndarray) -> np.ndarray:
    # Plot axes: x right, z (depth, away from the body) into the screen, y up.
    p = np.asarray(p)
    return np.stack([p[..., 0], p[..., 2], p[..., 1]], axis=-1)


def _object_edges(obj) -> list[np.ndarray]:
    c = np.asarray(obj.center, dtype=float)
    if isinstance(obj, Cube):
        h = obj.side / 2
        s = obj.solid()
        corners = np.array([[x, y, z] for x in (-h, h) for y in (-h, h) for z in (-h, h)])
        w = corners @ s.rotation.T + c
        edges = []
        for i in range(8):
            for j in range(i + 1, 8):
                if np.sum(corners[i] != corners[j]) == 1:
                    edges.append(np.array([w[i], w[j]]))
        return edges
    if isinstance(obj, Sphere):
        # Dodecahedron vertices: intersections of triples of face planes.
        n = _dodecahedron_face_normals()
        r_in = obj.inradius
        verts = []
        for i in range(12):
            for j in range(i + 1, 12):
                for k in range(j + 1, 12):
                    a = n[[i, j, k]]
                    if abs(np.linalg.det(a)) < 1e-6:
                        continue
                    v = np.linalg.solve(a, np.full(3, r_in))
                    if np.all(n @ v <= r_in + 1e-6):
                        verts.append(v)
        verts = np.unique(np.round(np.array(verts), 6), axis=0)
        edges = []
        d = np.linalg.norm(verts[:, None] - verts[None], axis=2)
        emin = np.min(d[d > 1e-6])
        for i in range(len(verts)):
            for j in range(i + 1, len(verts)):
                if abs(d[i, j] - emin) < 1e-3 * emin:
                    edges.append(np.array([verts[i] + c, verts[j] + c]))
        return edges
    if isinstance(obj, Cylinder):
        rot = obj.solid().rotation
        t = np.linspace(0, 2 * np.pi, 25)
        edges = []
        for x in (-obj.length / 2, obj.length / 2):
            ring = np.stack([np.full_like(t, x), obj.radius * np.cos(t), obj.radius * np.sin(t)], 1)
            edges.append(ring @ rot.T + c)
        for a in t[:-1:3]:
            line = np.array(
                [
                    [-obj.length / 2, obj.radius * np.cos(a), obj.radius * np.sin(a)],
                    [obj.length / 2, obj.radius * np.cos(a), obj.radius * np.sin(a)],
                ]
            )
            edges.append(line @ rot.T + c)
        return edges
    raise TypeError(type(obj))


def draw_trial(
    ax,
    trial,
    scene: Scene,
    *,
    show_arm: bool = True,
    arrows: bool = True,
    arrow_length: float = 60.0,
    forces=None,
):
    """Draw the final posture of a trial, the object, the table and the contacts on a 3D axis.
    With `forces` (one magnitude per contact) the arrows' lengths are proportional to them."""
    segs = segment_endpoints(trial.q_final, trial.hand)
    for sg, (a, b) in zip(SEGMENTS, segs, strict=True):
        if sg.part == "arm" and not show_arm:
            continue
        pa, pb = _to_plot(a), _to_plot(b)
        ax.plot(
            [pa[0], pb[0]],
            [pa[1], pb[1]],
            [pa[2], pb[2]],
            color=_PART_COLOUR[sg.part],
            lw=sg.radius * 0.45,
            solid_capstyle="round",
        )
    for e in _object_edges(scene.object):
        pe = _to_plot(e)
        ax.plot(pe[:, 0], pe[:, 1], pe[:, 2], color="#3a6ea5", lw=1.2)
    if scene.table is not None:
        t = scene.table
        c = np.asarray(scene.object.center)
        xs = np.array([c[0] - 300, c[0] + 300])
        zs = np.array([c[2] - 300, c[2] + 300])
        xx, zz = np.meshgrid(xs, zs)
        ax.plot_surface(xx, zz, np.full_like(xx, t.top), color="#888888", alpha=0.25)
    scale = None
    if forces is not None and len(forces) == len(trial.contacts) and np.max(forces) > 0:
        scale = np.asarray(forces, dtype=float) / float(np.max(forces))
    for k, ct in enumerate(trial.contacts):
        p = _to_plot(ct.point)
        ax.scatter(*p, color="red" if not ct.virtual else "magenta", s=18, depthshade=False)
        if arrows:
            length = arrow_length * (1.0 if scale is None else 0.3 + 0.7 * scale[k])
            dvec = _to_plot(ct.direction) * length
            ax.quiver(*p, *dvec, color="red", lw=1.0, arrow_length_ratio=0.25)


def _set_view(ax, scene: Scene, trial, span: float):
    c = _to_plot(np.asarray(scene.object.center, dtype=float))
    ax.set_xlim(c[0] - span, c[0] + span)
    ax.set_ylim(c[1] - span, c[1] + span)
    ax.set_zlim(c[2] - span, c[2] + span)
    ax.set_box_aspect((1, 1, 1))
    ax.set_xlabel("x (right)")
    ax.set_ylabel("z (away)")
    ax.set_zlabel("y (up)")


def render_trial(
    trial,
    scene: Scene,
    path: str | Path,
    *,
    title: str = "",
    views=((20, -60), (10, 30), (80, -90)),
    span: float = 330.0,
    annotation: str | None = None,
    forces=None,
) -> Path:
    """Render a trial to a PNG from several viewpoints (elevation, azimuth in degrees).
    `forces`: one magnitude per contact, to scale the force arrows."""
    from ilgm.viz.output import check_output

    path = check_output(path)  # a folder is refused before the drawing, not after
    fig = plt.figure(figsize=(4.2 * len(views), 4.6))
    for i, (el, az) in enumerate(views):
        ax = fig.add_subplot(1, len(views), i + 1, projection="3d")
        draw_trial(ax, trial, scene, forces=forces)
        _set_view(ax, scene, trial, span)
        ax.view_init(elev=el, azim=az)
        ax.set_title(f"view elev {el}, azim {az}", fontsize=8)
    segs = ", ".join(trial.contact_segments) or "none"
    text = title + ("\n" if title else "") + f"{trial.outcome}; contacts: {segs}"
    if annotation:
        text += "\n" + annotation
    fig.suptitle(text, fontsize=9)
    fig.tight_layout()
    from ilgm.viz.output import output_file

    try:
        with output_file(path, ".png") as tmp:
            fig.savefig(tmp, dpi=90)
    finally:
        plt.close(fig)
    return path
