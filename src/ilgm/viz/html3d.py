"""`ilgm show --html`: a logged trial as an interactive 3D page (plotly): rotate and zoom with
the mouse, scrub through the movement with the slider or play it. One self-contained file
(plotly.js inlined, about 5 MB): it opens from disk with no network.

The scene is drawn in the same plot axes as the stills (world x right, z away from the body,
y up), lengths in the simulator's units (su).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.body.arm_hand import SEGMENTS, WRIST_JOINT
from ilgm.body.kinematics import forward_kinematics, segment_endpoints
from ilgm.viz.grasp_figures import _box_faces, object_faces
from ilgm.viz.show import LONGEST_ARROW, PHASES, UNIT, caption, frame_box

__all__ = ["write_html"]

MAX_FRAMES = 150  # slider steps; a longer movement is resampled (the last step kept)
# Trace names the page's test looks for (tests/viz/test_show.py).
HAND, ARM, PATH, CONTACTS = "hand", "arm", "wrist path", "contacts and forces"


def _p(a) -> np.ndarray:
    a = np.asarray(a, dtype=float)
    return np.stack([a[..., 0], a[..., 2], a[..., 1]], axis=-1)


def _mesh(polygons: list[np.ndarray], name: str, colour: str, opacity: float):
    import plotly.graph_objects as go

    verts, tris = [], []
    for poly in polygons:
        base = len(verts)
        verts.extend(_p(poly))
        tris.extend((base, base + k, base + k + 1) for k in range(1, len(poly) - 1))
    v, t = np.array(verts), np.array(tris)
    return go.Mesh3d(
        x=v[:, 0], y=v[:, 1], z=v[:, 2], i=t[:, 0], j=t[:, 1], k=t[:, 2],
        color=colour, opacity=opacity, name=name, showlegend=True, flatshading=True,
        hoverinfo="name",
    )  # fmt: skip


def _lines(segments: np.ndarray) -> tuple[list, list, list]:
    # Segments as one polyline with breaks (None) between them: one trace per body part.
    xs, ys, zs = [], [], []
    for a, b in segments:
        pa, pb = _p(a), _p(b)
        xs += [pa[0], pb[0], None]
        ys += [pa[1], pb[1], None]
        zs += [pa[2], pb[2], None]
    return xs, ys, zs


def _body(q, hand: str = "ours") -> tuple[tuple, tuple]:
    ends = segment_endpoints(q, hand)
    arm = np.array([e for e, sg in zip(ends, SEGMENTS, strict=True) if sg.part == "arm"])
    hand = np.array([e for e, sg in zip(ends, SEGMENTS, strict=True) if sg.part != "arm"])
    return _lines(arm), _lines(hand)


def _contacts(ev, show: bool) -> tuple[list, list, list, list]:
    if not show:
        return [], [], [], []
    forces = np.asarray(ev.error.forces, dtype=float) if ev.error.evaluable else None
    fmax = float(np.nanmax(forces)) if forces is not None and forces.size else 0.0
    xs, ys, zs, text = [], [], [], []
    for k, ct in enumerate(ev.contacts):
        f = None if forces is None or fmax <= 0 else float(forces[k])
        length = 45.0 if f is None else LONGEST_ARROW * f / fmax
        p = _p(ct.point)
        q = p + _p(ct.direction) * length
        xs += [p[0], q[0], None]
        ys += [p[1], q[1], None]
        zs += [p[2], q[2], None]
        label = f"{ct.segment}" + ("" if f is None else f": f = {f:.3f}")
        text += [label, label, None]
    return xs, ys, zs, text


def _path(wrist: np.ndarray, phases: np.ndarray, k: int) -> list:
    """The wrist's path up to step ``k``, a trace per phase in the phase's one colour: a line
    coloured by a list of colours logged "Invalid color specifier" in the browser and showed
    black in the legend (issue 24 g). Each phase joins the step before it (no gaps)."""
    import plotly.graph_objects as go

    traces = []
    for ph, (label, colour) in PHASES.items():
        idx = np.flatnonzero(phases[: k + 1] == ph)
        if idx.size:
            idx = np.concatenate([[max(0, idx[0] - 1)], idx])
        seg = wrist[idx]
        traces.append(
            go.Scatter3d(x=seg[:, 0], y=seg[:, 1], z=seg[:, 2], mode="lines+markers",
                         name=f"{PATH}: {label}", line={"color": colour, "width": 3},
                         marker={"size": 2, "color": colour}, hoverinfo="name")
        )  # fmt: skip
    return traces


def write_html(item, path: str | Path) -> Path:
    """Write the page for a ``LoggedTrial`` (``ilgm.session.replay``); returns its path."""
    import plotly.graph_objects as go

    from ilgm.viz.output import check_output

    path = check_output(path)
    ev, scene = item.evaluation, item.condition.scene
    tr = ev.trial
    path_q, phases = np.asarray(tr.path_q), np.asarray(tr.path_phase)
    n = len(path_q)
    steps = np.unique(np.round(np.linspace(0, n - 1, min(n, MAX_FRAMES))).astype(int))
    wrist = _p(np.array([forward_kinematics(q)[1][WRIST_JOINT] for q in path_q]))
    centre, half = frame_box(item)

    static = [_mesh(object_faces(scene.object), "object", "#4a7fb5", 0.35)]
    if scene.table is not None:
        t = scene.table
        mid = [(t.x_range[0] + t.x_range[1]) / 2, t.top - t.thickness / 2,
               (t.z_range[0] + t.z_range[1]) / 2]  # fmt: skip
        size = [(t.x_range[1] - t.x_range[0]) / 2, t.thickness / 2,
                (t.z_range[1] - t.z_range[0]) / 2]  # fmt: skip
        static.append(_mesh(_box_faces(mid, np.eye(3), size), "table", "#9c8b6e", 0.25))

    def moving(k: int) -> list:
        (ax_, ay_, az_), (hx, hy, hz) = _body(path_q[k], tr.hand)
        cx, cy, cz, ctext = _contacts(ev, k == n - 1)
        return [
            go.Scatter3d(x=ax_, y=ay_, z=az_, mode="lines", name=ARM,
                         line={"color": "#c9a27e", "width": 14}, hoverinfo="name"),
            go.Scatter3d(x=hx, y=hy, z=hz, mode="lines", name=HAND,
                         line={"color": "#a0522d", "width": 7}, hoverinfo="name"),
            *_path(wrist, phases, k),
            go.Scatter3d(x=cx, y=cy, z=cz, text=ctext, mode="lines+markers", name=CONTACTS,
                         line={"color": "red", "width": 5}, marker={"size": 4, "color": "red"},
                         hoverinfo="text"),
        ]  # fmt: skip

    first = moving(n - 1)  # the page opens on the grasp; the slider goes back over the path
    ids = list(range(len(static), len(static) + len(first)))
    frames = [go.Frame(data=moving(int(k)), traces=ids, name=str(int(k))) for k in steps]
    slider_steps = [
        {
            "method": "animate",
            "label": str(int(k) + 1),
            "args": [
                [str(int(k))],
                {
                    "mode": "immediate",
                    "frame": {"duration": 0, "redraw": True},
                    "transition": {"duration": 0},
                },
            ],
        }  # fmt: skip
        for k in steps
    ]
    c = _p(centre)
    rng = {ax: [float(c[i] - half), float(c[i] + half)] for i, ax in enumerate("xyz")}
    phase_note = "; ".join(
        f"<span style='color:{col}'>{lab}</span>" for lab, col in PHASES.values()
    )
    fig = go.Figure(data=static + first, frames=frames)
    fig.update_layout(
        title={"text": caption(item).replace("\n", "<br>"), "font": {"size": 13}},
        scene={
            "xaxis": {"title": f"x, right ({UNIT})", "range": rng["x"]},
            "yaxis": {"title": f"z, away from body ({UNIT})", "range": rng["y"]},
            "zaxis": {"title": f"y, up ({UNIT})", "range": rng["z"]},
            "aspectmode": "cube",
            # orthographic, as the stills: perspective puts the near contacts off the object
            "camera": {
                "eye": {"x": 1.3, "y": -1.3, "z": 0.6},
                "projection": {"type": "orthographic"},
            },
        },
        height=780,
        margin={"l": 0, "r": 0, "t": 90, "b": 0},
        legend={"x": 0.0, "y": 0.9},
        sliders=[
            {
                "active": len(steps) - 1,
                "steps": slider_steps,
                "currentvalue": {"prefix": "MG step ", "suffix": f" of {n}"},
                "pad": {"t": 30},
            }
        ],
        updatemenus=[
            {
                "type": "buttons",
                "direction": "left",
                "x": 0.0,
                "y": 0.0,
                "buttons": [
                    {
                        "label": "play",
                        "method": "animate",
                        "args": [
                            None,
                            {
                                "frame": {"duration": 60, "redraw": True},
                                "fromcurrent": False,
                                "transition": {"duration": 0},
                            },
                        ],
                    },
                    {
                        "label": "pause",
                        "method": "animate",
                        "args": [[None], {"mode": "immediate", "frame": {"duration": 0}}],
                    },
                ],
            }  # fmt: skip
        ],
        annotations=[
            {
                "text": f"wrist path: {phase_note}. Red lines: contact forces f_i along the "
                "push directions (eq. 4), at the last step. Drag to rotate, scroll to zoom.",
                "showarrow": False,
                "xref": "paper",
                "yref": "paper",
                "x": 0.5,
                "y": 1.0,
                "font": {"size": 11},
            }  # fmt: skip
        ],
    )
    from ilgm.viz.output import output_file

    with output_file(path, ".html") as tmp:
        fig.write_html(tmp, include_plotlyjs=True, full_html=True, auto_play=False,
                       div_id="ilgm-show")  # fmt: skip
    return path
