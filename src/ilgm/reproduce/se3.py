"""SE3a and SE3b: the dowel at 0, 45 and 90 degrees, affordance off and on (Figs. 7-11).

One run each (20000 trials). Tests: SE3a 10 trials per orientation (the paper's counts) and, for
both, 100 per orientation (rates, more precise) and 64 on the vertical dowel (Fig. 9b). The
orientation measures come from the executed trials (``runner.ExtrasCollector``): the difference
between the hand's across-knuckles axis and the dowel in the frontal plane over the reach, its
class (constant within 15 degrees, or not) and Lockman's score round(8x/pi).

Here: the runs, the claims and what is observed; the measures of the executed trials are in
``se3_measures``, the figures in ``se3_figures``.
"""

from __future__ import annotations

import numpy as np

from ilgm.reproduce.base import (
    LEARNED_RULE,
    Experiment,
    SeedRuns,
    as_share,
    pulling,
    pulling_claim,
    random_success,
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
from ilgm.reproduce.se3_figures import figures_3, figures_3a, figures_3b
from ilgm.reproduce.se3_measures import (  # noqa: F401  (the measures: this module's old names)
    PAPER_LOCKMAN,
    PAPER_STABLE,
    PER_ORIENTATION,
    PRONATED_ABOVE,
    SUPINATED_BELOW,
    TILT_NAME,
    TILTS,
    VERTICAL,
    at_tilt,
    constant_share_of_errors,
    counts_by_tilt,
    mean_scores,
    scores,
    wrist_posture_counts,
)
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials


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
