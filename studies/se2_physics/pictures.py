"""The pictures of ceiling.py: random SE2 contact trials, annotated, drawn with the package's
grasp figures (``ilgm.viz.grasp_figures.draw_grasp``); and how the board ends the trials by
the approach's elevation."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm.viz.canvas import save_figure  # noqa: E402
from ilgm.viz.grasp_figures import (  # noqa: E402
    GraspItem,
    _frame,
    _grasp_span,
    draw_grasp,
    grasp_legend,
    grip_views,
)

_SHORT = {"index": "I", "middle": "M", "ring": "R", "little": "L", "thumb": "T"}
_STOP = {"cube": "cube", "table": "TABLE", "limit": "limit", "free": "free"}


def _annotation(row: dict) -> str:
    az, el, _ = row["h"]
    faces = ", ".join(f"{s.replace('_distal', '.d').replace('_proximal', '.p')}:{f}"
                      for s, f in row["contacts"])  # fmt: skip
    stops = " ".join(f"{_SHORT[d]}:{_STOP[s]}" for d, s in row["stops"].items())
    rule = "PASSES" if row["may_hold"] else "fails"
    return (
        f"#{row['trial']}  v={row['v']:.2f}  h az {az:.0f} el {el:.0f}  "
        f"r bank {row['r'][0]:.0f} pitch {row['r'][1]:.0f}\n"
        f"{faces}\n"
        f"pair: {row['pair']}: 90° rule {rule}\n"
        f"thumb rot {row['thumb_rotation_deg']:.0f}° flex {row['thumb_flexion']:.2f}, tip "
        f"{row['thumb_tip']}\nstopped by: {stops}"
    )


def trials_figure(path: Path, exp: str, cfg, cond, shown, rows) -> Path:
    """A grid of the contact trials ``shown`` ((k, plan, evaluation)), 5 a row, each from its
    grip view, titled with what ``ceiling.record`` found."""
    cols = 5
    nrows = max(1, -(-len(shown) // cols))
    fig = plt.figure(figsize=(4.0 * cols, 4.6 * nrows + 2.2))
    for i, ((_, _, ev), row) in enumerate(zip(shown, rows, strict=True)):
        item = GraspItem(ev.trial, cond.scene, "", contacts=ev.contacts)
        ax = fig.add_subplot(nrows, cols, i + 1, projection="3d")
        span, focus = _grasp_span(item)
        draw_grasp(ax, ev.trial, cond.scene, contacts=ev.contacts, bounds=(focus, span))
        _frame(ax, cond.scene, span, focus)
        el, az = grip_views(ev.trial, cond.scene, ev.contacts)[0]
        ax.view_init(elev=el, azim=az)
        ax.set_title(_annotation(row), fontsize=7.5, pad=30, loc="left")
    side = cond.scene.object.side
    where = "on" if exp == "se2a" else "under"
    head = (
        f"{exp.upper()}: 20 random contact trials, cube {side:.0f} su {where} the board "
        f"(the hand: wrist to middle tip about 330 su, index finger 165, thumb 238, finger "
        f"radius 11). Reach2Target {cfg.Reach2Target}: the index tip is driven from the via "
        f"point o+h (400 su from o: H's one radius unit) straight to "
        f"the cube's centre o, so it meets the face the approach faces.\n"
        f"The necessary condition's 90° test on a cube: two faces are 0, 90 or 180° apart; "
        f"only opposite faces (or an edge against the far face) pass. Faces: top +y, bottom "
        f"-y, +x right, -x left, far +z, near -z (toward the body). Stops: what stopped each "
        f"digit (I M R L T): the cube, the TABLE, its joint limit."
    )
    fig.suptitle(head, fontsize=9, wrap=True, y=0.995)
    grasp_legend(fig)
    fig.subplots_adjust(left=0.01, right=0.99, bottom=0.6 / fig.get_figheight(),
                        top=1 - 1.6 / fig.get_figheight(), wspace=0.05, hspace=0.6)  # fmt: skip
    return save_figure(fig, path, dpi=80)


def approach_figure(path: Path, exp: str, rows: list[dict]) -> Path:
    """What the board leaves of the approach: the trials' endings by the via point's
    elevation (stacked), the arm's share of the board hits hatched."""
    els = sorted({r["h"][1] for r in rows})
    kinds = [
        ("transport", "arm/hand hit the board on the way to the via point", "#7f7f7f"),
        ("approach", "hit the board during the approach", "#c49c94"),
        ("enclosure", "a digit hit the board in the enclosure", "#ff9896"),
        ("no contact", "no contact", "#dbdb8d"),
        ("contact", "contact (no board hit)", "#1f77b4"),
    ]
    fig, ax = plt.subplots(figsize=(8, 4.2))
    x = np.arange(len(els))
    bottom = np.zeros(len(els))
    for key, label, colour in kinds:
        n = np.array([sum(r["ended"] == key and r["h"][1] == e for r in rows) for e in els])
        arm = np.array(
            [sum(r["ended"] == key and r["h"][1] == e and r["arm_hit"] for r in rows) for e in els]
        )
        ax.bar(x, n, bottom=bottom, color=colour, label=label)
        if arm.any():
            ax.bar(x, arm, bottom=bottom, color="none", hatch="///", edgecolor="black", lw=0)
        bottom += n
    ax.bar([], [], color="none", hatch="///", edgecolor="black", label="of which the arm hit")
    ax.set_xticks(x, [f"{e:.0f}" for e in els])
    ax.set_xlabel("the via point's elevation above the cube, degrees (H layer)")
    ax.set_ylabel("trials")
    ax.set_title(f"{exp.upper()}: what the board leaves of {len(rows)} random plans", fontsize=10)
    ax.legend(fontsize=7, loc="upper left", bbox_to_anchor=(1.01, 1))
    fig.tight_layout()
    return save_figure(fig, path, dpi=90)
