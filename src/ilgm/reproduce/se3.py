"""SE3a and SE3b: the dowel at 0, 45 and 90 degrees, affordance off and on (Figs. 7-11).

One run each (20000 trials). Tests: SE3a 10 trials per orientation (the paper's counts) and, for
both, 100 per orientation (rates, more precise) and 64 on the vertical dowel (Fig. 9b). The
orientation measures come from the executed trials (``runner.ExtrasCollector``): the difference
between the hand's across-knuckles axis and the dowel in the frontal plane over the reach, its
class (constant within 15 degrees, or not) and Lockman's score round(8x/pi).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.analysis.intervals import bootstrap_mean
from ilgm.reproduce.base import (
    LEARNED_RULE,
    Experiment,
    Figure,
    SeedRuns,
    as_share,
    grasp_items,
    outcome_kind,
    pulling,
    pulling_claim,
    random_success,
    share,
    single_digit,
    single_digit_claim,
)
from ilgm.reproduce.claims import (
    Above,
    AllOf,
    Apart,
    Below,
    Claim,
    Contains,
    Mean,
    MeanDiff,
    Prop,
    PropDiff,
)
from ilgm.reproduce.data import TestData
from ilgm.reproduce.runner import CURVE_T, SCORE_T
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials
from ilgm.viz.figures import (
    write_grasp_figure,
    write_message_figure,
    write_mismatch_scores,
    write_orientation_curves,
)

TILTS = (0.0, 45.0, 90.0)
TILT_NAME = {0.0: "horizontal", 45.0: "diagonal", 90.0: "vertical"}
# The paper's SE3a counts of 10 (Results, SE3a): stable (our criterion), Lockman's criterion.
PAPER_STABLE = {0.0: 6, 45.0: 0, 90.0: 4}
PAPER_LOCKMAN = {0.0: 8, 45.0: 7, 90.0: 5}
SUPINATED_BELOW = -90.0  # final wrist bank (deg): below this the forearm is supinated
PRONATED_ABOVE = -45.0  # above this it is pronated (0 = palm down)
PER_ORIENTATION = 100
VERTICAL = 64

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


def _labels(tilts=TILTS) -> tuple[str, ...]:
    return tuple(f"tilt={t:g}" for t in tilts)


def _runs_for(key: str):
    def runs(budget: Budget, seed: int) -> list[RunSpec]:
        tests = [
            TestSpec("hundred", 3 * budget.tests(PER_ORIENTATION), _labels()),
            TestSpec("vertical64", budget.tests(VERTICAL), _labels((90.0,))),
        ]
        if key == "se3a":
            tests.insert(0, TestSpec("ten", 30, _labels()))
        else:  # the random-plan density of "grasps are learned": the untrained learner
            tests.append(
                TestSpec("random", 3 * budget.tests(PER_ORIENTATION), _labels(), weights="initial")
            )
        label = "SE3a, dowel, affordance off" if key == "se3a" else "SE3b, dowel, affordance on"
        return [
            RunSpec(
                key,
                key,
                label,
                key,
                trials=budget.trials(paper_trials(key)),
                seed=seed,
                tests=tuple(tests),
            )
        ]

    return runs


# -- measures -----------------------------------------------------------------------------------


def at_tilt(test: TestData, tilt: float) -> np.ndarray:
    return np.isclose(np.asarray(test["tilt"], dtype=float), tilt)


def counts_by_tilt(test: TestData) -> dict[float, tuple[int, int, int]]:
    """tilt -> (stable successes, Lockman grasps, trials)."""
    out = {}
    for t in TILTS:
        m = at_tilt(test, t)
        out[t] = (
            int(np.asarray(test["success"], dtype=bool)[m].sum()),
            int(np.asarray(test["lockman"], dtype=bool)[m].sum()),
            int(m.sum()),
        )
    return out


def constant_share_of_errors(test: TestData) -> tuple[float, int]:
    """Share of constant error curves among the trials that are not stable successes, and how
    many such trials there are."""
    bad = ~np.asarray(test["success"], dtype=bool)
    const = np.asarray(test["constant"], dtype=bool)[bad]
    return share(const.sum(), bad.sum()), int(bad.sum())


def scores(test: TestData) -> np.ndarray:
    """Lockman's score at SCORE_T of each test trial, shape (trials, len(SCORE_T))."""
    return np.asarray(test["score"], dtype=float).reshape(-1, len(SCORE_T))


def mean_scores(test: TestData) -> np.ndarray:
    """Mean Lockman score at SCORE_T over the test's trials."""
    s = scores(test)
    return s.mean(axis=0) if len(s) else np.full(len(SCORE_T), np.nan)


def wrist_posture_counts(test: TestData, tilt: float = 0.0) -> tuple[int, int]:
    """(supinated, pronated) successful grasps at ``tilt``, by the final wrist bank."""
    ok = np.asarray(test["success"], dtype=bool) & at_tilt(test, tilt)
    bank = np.asarray(test["wrist_bank_deg"], dtype=float)[ok]
    return int((bank < SUPINATED_BELOW).sum()), int((bank > PRONATED_ABOVE).sum())


# -- claims -------------------------------------------------------------------------------------


def _count_claims() -> list[Claim]:
    ten, hundred = [], []
    for t in TILTS:
        n = TILT_NAME[t]
        for crit, paper, word in (
            ("stable", PAPER_STABLE, "our stability criterion"),
            ("lockman", PAPER_LOCKMAN, "Lockman et al.'s criterion"),
        ):
            p = paper[t]
            ten.append(
                Claim(
                    f"se3a.ten.{crit}.{t:g}",
                    "SE3a",
                    f"Affordance off, {n} dowel ({t:g}°): grasps in 10 test trials by {word}.",
                    f"{p}/10",
                    "test trials of 10",
                    f"A number of the paper: holds if {p} lies inside the 95% interval of the "
                    "count (Wilson, times 10).",
                    Contains(float(p)),
                    paper_value=float(p),
                    figure="fig7",
                )
            )
            hundred.append(
                Claim(
                    f"se3a.hundred.{crit}.{t:g}",
                    "SE3a",
                    f"Affordance off, {n} dowel ({t:g}°): "
                    f"grasp rate by {word}, over more test trials.",
                    f"{p / 10:.1f} ({p}/10)",
                    "fraction of test trials",
                    f"A number of the paper: holds if {p / 10:.1f} lies inside the 95% interval "
                    "of the rate.",
                    Contains(p / 10),
                    paper_value=p / 10,
                )
            )
    return ten + hundred


CLAIMS_3A = (
    *_count_claims(),
    Claim(
        "se3a.constant_errors",
        "SE3a",
        "Most errors (trials that are not stable successes) "
        "have a constant orientation-difference curve.",
        '"most of the errors made during '
        "grasp execution would fall into the constant error curve class (i.e., one of A1, B1 "
        'or C1)"',
        "share of unsuccessful test trials",
        "Holds if the 95% interval of the share of constant curves (range <= 15°, transport "
        "and approach) among the test trials (100 per orientation) that are not stable "
        "successes lies above 0.5 (most).",
        Above(0.5),
        figure="fig8",
    ),
    Claim(
        "se3a.no_supinated_power",
        "SE3a",
        "No supinated power grasps in the affordance-off condition.",
        '"power grasping with a supinated hand did not appear during the affordance-off condition"',
        "successful test grasps",
        f"A number of the paper (none): holds if 0 lies inside the 95% interval of the count "
        f"of successful power grasps (100 test trials per orientation) that end with the "
        f"wrist bank below {SUPINATED_BELOW:g}°.",
        Contains(0.0),
        paper_value=0.0,
    ),
)

CLAIMS_3B = (
    *(
        Claim(
            f"se3b.success.{t:g}",
            "SE3b",
            f"Affordance on, {TILT_NAME[t]} dowel ({t:g}°): successful grasps are learned.",
            "Fig. 10 shows successful grasps for the three orientations (no rate given)",
            "fraction of test trials",
            LEARNED_RULE + " 100 test trials per orientation, each.",
            Apart("measured", "random"),
            show=lambda m: f"{m['measured']:.3g} (random plans {m['random']:.3g})",
            figure="fig10",
        )
        for t in TILTS
    ),
    Claim(
        "se3b.supination_both",
        "SE3b",
        "Horizontal dowel, affordance on: both supinated and "
        "pronated successful grasps are learned.",
        '"A1 shows the grasp with supination, '
        'whereas A2 shows a grasp with pronation, both applied to the horizontal cylinder"',
        "share of successful test grasps (tilt 0)",
        f"Existence of both: holds if the 95% intervals of the shares of successful tilt-0 "
        f"test grasps with the final wrist bank below {SUPINATED_BELOW:g}° (supinated) and "
        f"above {PRONATED_ABOVE:g}° (pronated) both lie above 0.",
        AllOf(Above(0.0), Above(0.0, "pronated")),
        show=lambda m: (
            f"supinated {m['measured']:.3g} ({m['n_supinated']:.3g}), pronated "
            f"{m['pronated']:.3g} ({m['n_pronated']:.3g}) of {m['success']:.3g}"
        ),
        figure="fig11",
    ),
    single_digit_claim("se3b", "SE3b", "dowel, affordance on, 100 per orientation"),
    pulling_claim("se3b", "SE3b", "dowel, affordance on, 100 per orientation"),
)


def _diff_text(which: str):
    return lambda m: f"off {m['off']:.2f}, on {m['on']:.2f} ({which} {m['measured']:+.2f})"


CLAIMS_3 = (
    Claim(
        "se3.fig9b.end",
        "SE3a/SE3b",
        "Vertical dowel, end of the reach (t = 1): the hand "
        "matches the dowel better with the affordance on.",
        "Fig. 9b: the affordance-on (solid) score is below the affordance-off (dashed) one",
        "mismatch score (on - off)",
        "Directional: holds if the 95% interval of SE3b's mean Lockman score at normalised "
        "time 1 over the 64 vertical-dowel test trials minus SE3a's lies below 0 (the "
        "no-learning baseline: no difference).",
        Below(0.0),
        show=_diff_text("on - off"),
        figure="fig9b",
        needs=("se3a", "se3b"),
    ),
    Claim(
        "se3.fig9b.mid",
        "SE3a/SE3b",
        "Vertical dowel, mid-reach (t = 0.5): the hand matches "
        "the dowel better with the affordance on.",
        "Fig. 9b: the affordance-on score is below the affordance-off one",
        "mismatch score (on - off)",
        "Directional: holds if the 95% interval of SE3b's mean score at normalised time 0.5 "
        "minus SE3a's lies below 0.",
        Below(0.0),
        show=_diff_text("on - off"),
        figure="fig9b",
        needs=("se3a", "se3b"),
    ),
    Claim(
        "se3.fig9b.start",
        "SE3a/SE3b",
        "Vertical dowel, reach onset (t = 0): maximal "
        "mismatch in both conditions (the hand starts horizontal).",
        '"the simulation always starts with maximal mismatch"',
        "mismatch score (the lower of the two)",
        "A number of the paper (maximal, 4): holds if 4 lies inside the 95% intervals of both "
        "mean scores at normalised time 0.",
        AllOf(Contains(4.0, "off"), Contains(4.0, "on")),
        paper_value=4.0,
        show=lambda m: f"off {m['off']:.2f}, on {m['on']:.2f}",
        figure="fig9b",
        needs=("se3a", "se3b"),
    ),
    Claim(
        "se3.robust",
        "SE3a/SE3b",
        "Affordance on grasps more robustly than affordance off.",
        '"The ILGM in the affordance-on condition ... learned to perform grasps more robustly '
        'than the affordance-off condition"',
        "stable success rate (on - off)",
        "Directional: holds if the 95% interval (Newcombe) of SE3b's stable success rate over "
        "its 100-per-orientation tests minus SE3a's lies above 0.",
        Above(0.0),
        show=_diff_text("on - off"),
        needs=("se3a", "se3b"),
    ),
)


def observe_3a(rs: SeedRuns) -> dict:
    run = rs.get("se3a")
    if run is None or not run.ok:
        return {}
    out: dict = {}
    for test_name, kind in (("ten", "ten"), ("hundred", "hundred")):
        t = run.tests[test_name]
        for tilt, (stable, lock, n) in counts_by_tilt(t).items():
            for crit, v in (("stable", stable), ("lockman", lock)):
                # "ten": a count of the (10) trials; "hundred": a rate.
                val = Prop(v, n, scale=n) if kind == "ten" else Prop(v, n)
                out[f"se3a.{kind}.{crit}.{tilt:g}"] = {"measured": val, "n": n}
    h = run.tests["hundred"]
    bad = ~np.asarray(h["success"], dtype=bool)
    n_bad = int(bad.sum())
    out["se3a.constant_errors"] = {
        "measured": Prop(int(np.asarray(h["constant"], dtype=bool)[bad].sum()), n_bad),
        "n": n_bad,
        "note": None if n_bad else "no unsuccessful test trial",
    }
    ok = np.asarray(h["success"], dtype=bool)
    cls = np.asarray(h["grasp_class"], dtype=object)
    bank = np.asarray(h["wrist_bank_deg"], dtype=float)
    sup_power = int((ok & (cls == "power") & (bank < SUPINATED_BELOW)).sum())
    out["se3a.no_supinated_power"] = {
        "measured": Prop(sup_power, h.n, scale=h.n),  # a count of the test trials
        "power": int((ok & (cls == "power")).sum()),
    }
    return out


def observe_3b(rs: SeedRuns) -> dict:
    run = rs.get("se3b")
    if run is None or not run.ok:
        return {}
    h = run.tests["hundred"]
    rand = run.tests.get("random")
    out: dict = {}
    for tilt, (stable, _lock, n) in counts_by_tilt(h).items():
        r = None if rand is None else random_success(rand, at_tilt(rand, tilt))
        out[f"se3b.success.{tilt:g}"] = {
            "measured": Prop(stable, n),
            "random": r,
            "note": None if r is not None else "no random-plan test",
        }
    sup, pro = wrist_posture_counts(h, 0.0)
    s0 = int((np.asarray(h["success"], dtype=bool) & at_tilt(h, 0.0)).sum())
    out["se3b.supination_both"] = {
        "measured": Prop(sup, s0),
        "pronated": Prop(pro, s0),
        "n_supinated": sup,
        "n_pronated": pro,
        "success": s0,
        "note": None if s0 else "no successful tilt-0 test grasp",
    }
    out["se3b.single_digit"] = as_share(single_digit(h))
    out["se3b.pulling_contact"] = as_share(pulling(h))
    return out


def observe_3(rs: SeedRuns) -> dict:
    a, b = rs.get("se3a"), rs.get("se3b")
    if a is None or b is None or not a.ok or not b.ok:
        return {}
    off, on = scores(a.tests["vertical64"]), scores(b.tests["vertical64"])
    ha, hb = a.tests["hundred"], b.tests["hundred"]
    ka, kb = int(np.sum(ha["success"])), int(np.sum(hb["success"]))

    def diff(k: int) -> dict:
        return {
            "measured": MeanDiff(on[:, k], off[:, k]),
            "off": Mean(off[:, k]),
            "on": Mean(on[:, k]),
        }

    return {
        "se3.fig9b.end": diff(2),
        "se3.fig9b.mid": diff(1),
        "se3.fig9b.start": {
            "measured": Mean(np.concatenate([on[:, 0], off[:, 0]])),
            "off": Mean(off[:, 0]),
            "on": Mean(on[:, 0]),
        },
        "se3.robust": {
            "measured": PropDiff(kb, hb.n, ka, ha.n),
            "off": Prop(ka, ha.n),
            "on": Prop(kb, hb.n),
        },
    }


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


def _note(budget: Budget) -> str:
    return (
        f"SE3a: 10 test trials per orientation (fixed), {budget.tests(PER_ORIENTATION)} per "
        f"orientation for the rates, {budget.tests(VERTICAL)} on the vertical dowel"
    )


EXPERIMENT_3A = Experiment(
    "se3a",
    "SE3a: dowel grasping, affordance off",
    _runs_for("se3a"),
    CLAIMS_3A,
    observe_3a,
    figures_3a,
    tests_note=_note,
)
EXPERIMENT_3B = Experiment(
    "se3b",
    "SE3b: dowel grasping, affordance on",
    _runs_for("se3b"),
    CLAIMS_3B,
    observe_3b,
    figures_3b,
    tests_note=lambda b: (
        f"SE3b: {b.tests(PER_ORIENTATION)} test trials "
        f"per orientation, {b.tests(VERTICAL)} on the vertical dowel"
    ),
)
# The comparison of the two (Fig. 9b): evaluated only when both are run.
COMPARISON = Experiment(
    "se3", "SE3a versus SE3b (Fig. 9b)", lambda b, s: [], CLAIMS_3, observe_3, figures_3
)
