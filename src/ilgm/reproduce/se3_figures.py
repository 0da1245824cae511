"""SE3's figures (Figs. 7-11): the grasps of the dowel at each orientation, the hand-dowel
orientation difference curves by class, and Lockman's mismatch scores over the reach, drawn
from the runs of ``ilgm.reproduce.se3``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.analysis.intervals import bootstrap_mean
from ilgm.reproduce.base import Figure, SeedRuns, grasp_items, outcome_kind
from ilgm.reproduce.data import TestData
from ilgm.reproduce.runner import CURVE_T, SCORE_T
from ilgm.reproduce.se3_measures import (
    PRONATED_ABOVE,
    SUPINATED_BELOW,
    TILT_NAME,
    TILTS,
    at_tilt,
    constant_share_of_errors,
    mean_scores,
    scores,
    wrist_posture_counts,
)
from ilgm.viz.figures import (
    write_grasp_figure,
    write_message_figure,
    write_mismatch_scores,
    write_orientation_curves,
)

CAPTION_FIG7 = (
    "Fig. 7a–c (SE3a) the three cylinder orientations and grasp attempts of ILGM in "
    "the affordance-off condition. b and c Grasps do not satisfy our grasp stability "
    "criterion"
)
CAPTION_FIG8 = (
    "Fig. 8 (SE3a) the hand orientation and cylinder orientation difference (error) curves for "
    "individual trials demonstrating the deficits that arise when no affordance information is "
    "available for the orientation of the target cylinder. The abscissa of the plots represents "
    "the normalized time for grasping movements. The columns from left to right correspond to "
    "horizontal (0°), diagonal (45°) and vertical (90°) orientation of the cylinder. Upper row "
    "(A1, B1, C1): constant class of error curves; lower row (A2, B2, C2): non-constant class of "
    "error curves"
)
CAPTION_FIG9 = (
    "Fig. 9a, b Comparing SE3a, SE3b with infant data. The hand orientation score versus grasp "
    "execution is shown. The score indicates extent of mismatch of the hand to the vertical "
    "cylinder (0 value indicates perfect match). [...] b Dashed line: ILGM in affordance-off "
    "(SE3a) case; Solid line: ILGM in affordance-on (SE3b) case"
)
CAPTION_FIG10 = (
    "Fig. 10 (SE3b) the grasps performed after ILGM learned the association of hand "
    "rotations with the object orientation input (affordance-on condition)"
)
CAPTION_FIG11 = (
    "Fig. 11 (SE3b) the grasp errors that ILGM produced in the affordance-on condition. Left two "
    "plots show typical error curves for the horizontal cylinder with supination (A1) and "
    "without supination (A2) during a reach to power grasp. B shows a typical error curve for "
    "the diagonal cylinder, and C shows a typical error curve for the vertical cylinder"
)


# -- figures ------------------------------------------------------------------------------------


def figures_3a(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    run = rs.get("se3a")
    if run is None or not run.ok:
        return []
    out = []
    ten = run.tests["ten"]
    first = [int(np.flatnonzero(at_tilt(ten, t))[0]) for t in TILTS if at_tilt(ten, t).any()]
    items = grasp_items(run, ten, first)
    write_grasp_figure(
        fig_dir / "fig7_se3a.png",
        items,
        suptitle="Fig. 7 (SE3a, affordance off): the first test attempt at each dowel orientation",
    )
    kinds = outcome_kind(ten)
    out.append(
        Figure(
            "fig7",
            "SE3a",
            "Fig. 7: grasp attempts, affordance off",
            "figures/fig7_se3a.png",
            CAPTION_FIG7,
            "The first of the 10 test attempts per orientation: "
            + ", ".join(f"{TILT_NAME[float(ten['tilt'][i])]} {kinds[i]}" for i in first)
            + ".",
        )
    )
    h = run.tests["hundred"]
    kinds = outcome_kind(h)
    const = np.asarray(h["constant"], dtype=bool)
    curves = np.asarray(h["curve"], dtype=float)
    panels = []
    for want, tag in ((True, "1 constant"), (False, "2 non-constant")):
        cells = []
        for col, t in enumerate(TILTS):
            m = at_tilt(h, t) & (const == want)
            letter = "ABC"[col]
            cells.append(
                {
                    "title": f"{letter}{tag[0]}: {TILT_NAME[t]} ({t:g}°), "
                    f"{tag[2:]}: {int(m.sum())} of {int(at_tilt(h, t).sum())}",
                    "curves": curves[m],
                    "outcomes": kinds[m],
                }
            )
        panels.append(cells)
    write_orientation_curves(
        fig_dir / "fig8_se3a.png",
        panels,
        t=CURVE_T,
        suptitle="Fig. 8 (SE3a, affordance off): hand-dowel orientation "
        "difference over the reach, every test trial",
    )
    cs, n_bad = constant_share_of_errors(h)
    out.append(
        Figure(
            "fig8",
            "SE3a",
            "Fig. 8: orientation difference curves, affordance off",
            "figures/fig8_se3a.png",
            CAPTION_FIG8,
            f"{int(const.sum())} of {h.n} curves are constant (within 15°); among the "
            f"{n_bad} trials that are not stable successes, {cs:.2f} are constant.",
        )
    )
    return out


def figures_3b(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    run = rs.get("se3b")
    if run is None or not run.ok:
        return []
    h = run.tests["hundred"]
    ok = np.asarray(h["success"], dtype=bool)
    bank = np.asarray(h["wrist_bank_deg"], dtype=float)
    horiz = ok & at_tilt(h, 0.0)
    groups = [
        ("A1: horizontal, supinated", horiz & (bank < SUPINATED_BELOW)),
        ("A2: horizontal, pronated", horiz & (bank > PRONATED_ABOVE)),
        ("B: diagonal", ok & at_tilt(h, 45.0)),
        ("C: vertical", ok & at_tilt(h, 90.0)),
    ]
    chosen, missing = [], []
    for name, m in groups:
        idx = np.flatnonzero(m)
        if idx.size:
            chosen.append((name, int(idx[0])))
        else:
            missing.append(name)
    out = []
    path = fig_dir / "fig10_se3b.png"
    if chosen:
        items = [it for name, i in chosen for it in grasp_items(run, h, [i], prefix=f"{name}\n")]
        write_grasp_figure(
            path,
            items,
            suptitle="Fig. 10 (SE3b, affordance on): successful test grasps per orientation",
        )
    else:
        write_message_figure(path, "Fig. 10 (SE3b)", "no successful test grasp to render")
    seen = f"Rendered: {', '.join(n for n, _ in chosen) or 'none'}." + (
        f" No successful test grasp for: {', '.join(missing)}." if missing else ""
    )
    out.append(
        Figure(
            "fig10",
            "SE3b",
            "Fig. 10: successful grasps, affordance on",
            f"figures/{path.name}",
            CAPTION_FIG10,
            seen,
        )
    )
    kinds = outcome_kind(h)
    curves = np.asarray(h["curve"], dtype=float)
    cells = [
        {
            "title": f"{name} ({int(m.sum())} successes)",
            "curves": curves[m],
            "outcomes": kinds[m],
            "empty": "no successful grasp in this group",
        }
        for name, m in groups
    ]
    panels = [cells[:2], cells[2:]]
    write_orientation_curves(
        fig_dir / "fig11_se3b.png",
        panels,
        t=CURVE_T,
        suptitle="Fig. 11 (SE3b, affordance on): orientation difference "
        "curves of the successful test grasps",
    )
    sup, pro = wrist_posture_counts(h, 0.0)
    out.append(
        Figure(
            "fig11",
            "SE3b",
            "Fig. 11: orientation difference curves, affordance on",
            "figures/fig11_se3b.png",
            CAPTION_FIG11,
            f"Horizontal dowel: {sup} supinated and {pro} pronated successful grasps "
            f"(final wrist bank below {SUPINATED_BELOW:g}° / above "
            f"{PRONATED_ABOVE:g}°).",
        )
    )
    return out


def _score_ci(test: TestData) -> np.ndarray:
    """Error bars (2, len(SCORE_T)): the mean minus the lower end and the upper end minus the
    mean of the bootstrap 95% interval over the test trials (it stays within 0..4)."""
    s = scores(test)
    out = np.zeros((2, len(SCORE_T)))
    for k in range(len(SCORE_T)):
        x = s[:, k][np.isfinite(s[:, k])]
        ci = bootstrap_mean(x)
        if ci is not None:
            m = float(x.mean())
            out[:, k] = (m - ci[0], ci[1] - m)
    return out


def figures_3(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    a, b = rs.get("se3a"), rs.get("se3b")
    if a is None or b is None or not a.ok or not b.ok:
        path = fig_dir / "fig9b.png"
        write_message_figure(path, "Fig. 9b", "needs both SE3a and SE3b (--only se3a,se3b)")
        return [
            Figure(
                "fig9b",
                "SE3a/SE3b",
                "Fig. 9b: mismatch scores",
                "figures/fig9b.png",
                CAPTION_FIG9,
                "Not drawn: it needs both SE3a and SE3b.",
            )
        ]
    ta, tb = a.tests["vertical64"], b.tests["vertical64"]
    off, on = mean_scores(ta), mean_scores(tb)
    write_mismatch_scores(
        fig_dir / "fig9b.png",
        SCORE_T,
        [
            {
                "label": f"SE3a, affordance off ({ta.n} trials)",
                "means": off,
                "errors": _score_ci(ta),
                "linestyle": "--",
                "color": "#b2182b",
            },
            {
                "label": f"SE3b, affordance on ({tb.n} trials)",
                "means": on,
                "errors": _score_ci(tb),
                "linestyle": "-",
                "color": "#2166ac",
            },
        ],
        suptitle="Fig. 9b: mean Lockman mismatch score, vertical dowel\n(error bars: 95% "
        "bootstrap interval over the test trials)",
    )
    return [
        Figure(
            "fig9b",
            "SE3a/SE3b",
            "Fig. 9b: mismatch scores",
            "figures/fig9b.png",
            CAPTION_FIG9,
            "Mean scores at t = 0, 0.5, 1: affordance off "
            + ", ".join(f"{x:.2f}" for x in off)
            + "; affordance on "
            + ", ".join(f"{x:.2f}" for x in on)
            + ".",
        )
    ]
