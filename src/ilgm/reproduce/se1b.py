"""SE1b: learning to grasp without automatic palm orientation (Fig. 4).

Three runs (sphere, cube, cylinder; 10000 trials each), 200 test trials each. Measures: the
grasp classes among the successful test grasps, per object and pooled.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.reproduce.base import (
    LEARNED_RULE,
    Experiment,
    Figure,
    SeedRuns,
    as_share,
    class_counts,
    grasp_items,
    pick,
    pulling,
    pulling_claim,
    random_success,
    single_digit,
    single_digit_claim,
    trial_source,
)
from ilgm.reproduce.claims import Above, AllOf, Apart, Claim, Prop
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials
from ilgm.viz.figures import shared_views, write_grasp_figure, write_message_figure

OBJECTS = ("sphere", "cube", "cylinder")
TEST_TRIALS = 200

CAPTION_FIG4 = {
    "a": "Fig. 4a–c (SE1b) a After learning, ILGM planned and performed power grasps using "
    "different objects. Compare the supination (and to a lesser extent extension) of the wrist "
    "required to grasp the object from the bottom side (left) with the front (center) and upper "
    "side (right) grasp.",
    "b": "b Two learned precision grips with a cube shaped object (left three fingered; center "
    "four fingered), and a precision grip learned for a cylinder (right) are shown. Note the "
    "different wrist rotations for each case. ILGM learned to combine the hand location with the "
    "correct wrist rotations to secure the object.",
    "c": "c ILGM was able to occasionally generate two-fingered precision grips after learning; "
    "two examples are shown",
}


def runs(budget: Budget, seed: int) -> list[RunSpec]:
    return [
        RunSpec(
            "se1b",
            f"se1b_{o}",
            f"SE1b, {o}",
            "se1b",
            (("objectType", o),),
            trials=budget.trials(paper_trials("se1b", (("objectType", o),))),
            seed=seed,
            tests=(
                TestSpec("test", budget.tests(TEST_TRIALS)),
                # The random-plan density: the same test with the untrained learner.
                TestSpec("random", budget.tests(TEST_TRIALS), weights="initial"),
            ),
        )
        for o in OBJECTS
    ]


def _classes_text(m) -> str:
    return (
        f"power {m['measured']:.2f}, precision {m['precision']:.2f}, "
        f"lateral pinch {m['lateral']:.2f} (of {m['success']:.3g} successes)"
    )


def _claims_for(o: str) -> tuple[Claim, ...]:
    what = "all three objects pooled" if o == "pooled" else f"the {o}"
    fig = "fig4"
    return (
        Claim(
            f"se1b.{o}.success",
            "SE1b",
            f"Grasps are learned for {what}: test success rate.",
            '"ILGM generated grasp plans for all three objects after separate '
            'learning sessions for each object" (no rate given)',
            "fraction of test trials",
            LEARNED_RULE,
            Apart("measured", "random"),
            show=lambda m: f"{m['measured']:.3g} (random plans {m['random']:.3g})",
        ),
        Claim(
            f"se1b.{o}.power_most",
            "SE1b",
            f"Power grasps are the most frequent class for {what}.",
            '"The most frequent grip generated was the power grip and its variations."',
            "share of successful test grasps",
            "Holds if the share of power grasps exceeds that of precision grasps and that of "
            "lateral pinches (the three classes of D14), the 95% intervals apart.",
            AllOf(Apart("measured", "precision"), Apart("measured", "lateral")),
            show=_classes_text,
            figure=fig,
        ),
        Claim(
            f"se1b.{o}.precision_present",
            "SE1b",
            f"Precision grips are also learned for {what}.",
            '"Precision type grips were only occasionally generated."',
            "share of successful test grasps",
            "Holds if the 95% interval of the share of precision grasps (lateral pinch "
            "included) lies above 0.",
            Above(0.0),
            figure=fig,
        ),
        Claim(
            f"se1b.{o}.two_digit_rare",
            "SE1b",
            f"Two-digit precision grips are rarer than three- or four-digit ones for {what}.",
            '"two finger precision grip that are '
            "less frequently generated compared with the three- or four-fingered precision "
            'grips"',
            "share of successful test grasps",
            "Holds if the share of precision-type grips (lateral pinch included) with exactly "
            "2 digits is below the share with 3 or more digits, the 95% intervals apart.",
            Apart("three_plus", "measured"),
            show=lambda m: (
                f"2 digits: {m['measured']:.3g} ({m['n_two']:.3g}); 3+ digits: "
                f"{m['three_plus']:.3g} ({m['n_three_plus']:.3g})"
            ),
            figure=fig,
        ),
    )


CLAIMS = (
    *(c for o in (*OBJECTS, "pooled") for c in _claims_for(o)),
    single_digit_claim("se1b.pooled", "SE1b", "all three objects pooled"),
    pulling_claim("se1b.pooled", "SE1b", "all three objects pooled"),
)


def observe(rs: SeedRuns) -> dict:
    out: dict = {}
    pooled: dict[str, int] = {}
    pooled_random = [0, 0]
    any_run = False
    for o in OBJECTS:
        run = rs.get(f"se1b_{o}")
        if run is None or not run.ok:
            continue
        any_run = True
        c = class_counts(run.tests["test"])
        for k, v in c.items():
            pooled[k] = pooled.get(k, 0) + v
        rand = random_success(run.tests.get("random"))
        if rand is not None:
            pooled_random[0] += int(rand.k)
            pooled_random[1] += int(rand.n)
        out.update(_observations(o, c, rand))
    if any_run:
        rand = Prop(*pooled_random) if pooled_random[1] else None
        out.update(_observations("pooled", pooled, rand))
        parts = [
            single_digit(rs[f"se1b_{o}"].tests["test"])
            for o in OBJECTS
            if f"se1b_{o}" in rs and rs[f"se1b_{o}"].ok
        ]
        n, k = sum(p["success"] for p in parts), sum(p["count"] for p in parts)
        out["se1b.pooled.single_digit"] = as_share({"count": k, "success": n})
        pulls = [
            pulling(rs[f"se1b_{o}"].tests["test"])
            for o in OBJECTS
            if f"se1b_{o}" in rs and rs[f"se1b_{o}"].ok
        ]
        if pulls and all(p is not None for p in pulls):
            n, k = sum(p["success"] for p in pulls), sum(p["count"] for p in pulls)
            out["se1b.pooled.pulling_contact"] = as_share({"count": k, "success": n})
    return out


def _observations(o: str, c: dict[str, int], random: Prop | None) -> dict:
    s = c["success"]
    note = "no successful test grasp to classify" if s == 0 else None
    prec = c["precision"] + c["lateral pinch"]
    digits = {"one_digit": c["precision_1"]}
    return {
        f"se1b.{o}.success": {
            "measured": Prop(s, c["trials"]),
            "random": random,
            "note": None if random is not None else "no random-plan test",
        },
        f"se1b.{o}.power_most": {
            "measured": Prop(c["power"], s),
            "precision": Prop(c["precision"], s),
            "lateral": Prop(c["lateral pinch"], s),
            "success": s,
            "note": note,
        },
        f"se1b.{o}.precision_present": {
            "measured": Prop(prec, s),
            "success": s,
            "note": note,
            **digits,
        },
        f"se1b.{o}.two_digit_rare": {
            "measured": Prop(c["precision_2"], s),
            "three_plus": Prop(c["precision_3plus"], s),
            "n_two": c["precision_2"],
            "n_three_plus": c["precision_3plus"],
            "note": note,
            **digits,
        },
    }


def _digits(n: int) -> str:
    """ "1 digit", "3 digits" (a caption read "power (1 digits; ...)": issue 24 h)."""
    return f"{n} digit" + ("" if n == 1 else "s")


def _by_e_min(t, idx) -> list[int]:
    """Trials ordered best first by the success model's own measure: E_min (lowest first; not
    evaluable last), or under successModel physics the slip in the hand through the lift
    (issue 23: there the criterion's E_min does not say which grasp holds best)."""
    e = np.asarray(t["E_min"], dtype=float)
    if "slip_mm" in t:
        slip = np.asarray(t["slip_mm"], dtype=float)
        if np.isfinite(slip).any():
            e = slip
    return sorted((int(i) for i in idx), key=lambda i: (np.isnan(e[i]), e[i], i))


def figures(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    """Fig. 4a-c. Rules, written before the figures are seen: 4a one grasp per object (its
    successful power grasp with the lowest E_min; if it has none, its best successful grasp of
    another class; if none succeeds, its lowest-E_min attempt, each said in the title); 4b
    precision grips of 3 or more digits (successful ones spread over the objects; if there are
    none, the lowest-E_min test trials with 3 or more digits touching, shown as not stable);
    4c two-digit precision grips. One camera pair for all three figures. "Lowest E_min" is,
    under successModel physics, the least slip in the hand (``_by_e_min``)."""
    chosen: dict[str, list] = {"a": [], "b": [], "c": []}
    # the sphere is drawn as what it is modelled as (issue 30)
    notes: dict[str, str] = {
        "a": " The paper's sphere is modelled, and drawn, as a regular dodecahedron (as in the "
        "original simulator; docs/body.md, 'Objects (D13)').",
        "b": "",
        "c": "",
    }
    b_attempts = []
    for o in OBJECTS:
        run = rs.get(f"se1b_{o}")
        if run is None or not run.ok:
            continue
        t = run.tests["test"]
        ok = np.asarray(t["success"], dtype=bool)
        cls = np.asarray(t["grasp_class"], dtype=object)
        dig = np.asarray(t["n_digits"], dtype=float)
        precise = ok & ((cls == "precision") | (cls == "lateral pinch"))
        power = _by_e_min(t, np.flatnonzero(ok & (cls == "power")))
        other = _by_e_min(t, np.flatnonzero(ok & (cls != "power")))
        tried = _by_e_min(t, np.arange(t.n))
        if power:
            chosen["a"].append((run, t, power[0], ""))
        elif other:
            chosen["a"].append((run, t, other[0], "no successful power grasp; its best grasp:\n"))
        elif tried:
            chosen["a"].append((run, t, tried[0], "no successful grasp; its best attempt:\n"))
        chosen["b"] += [(run, t, i, "") for i in pick(np.flatnonzero(precise & (dig >= 3)), 2)]
        chosen["c"] += [(run, t, i, "") for i in pick(np.flatnonzero(precise & (dig == 2)), 1)]
        b_attempts += [(run, t, i) for i in _by_e_min(t, np.flatnonzero(~ok & (dig >= 3)))[:1]]
    if not chosen["b"] and b_attempts:
        chosen["b"] = [(run, t, i, "not a success:\n")
                       for run, t, i in b_attempts]  # fmt: skip
        notes["b"] = (
            " None of the successful test grasps has 3 or more digits: shown instead, per object, "
            "the test trial with 3 or more digits touching that came closest, which fails."
        )
    what = {
        "a": "one grasp per object (its best power grasp)",
        "b": "precision grips with 3 or more digits",
        "c": "two-digit precision grips",
    }
    limit = {"a": 3, "b": 3, "c": 2}
    items = {
        part: [
            it
            for run, t, i, pre in chosen[part][: limit[part]]
            for it in grasp_items(run, t, [i], prefix=f"{run.spec.label}\n{pre}")
        ]
        for part in chosen
    }
    views = shared_views([it for part in items.values() for it in part])
    out = []
    for part in ("a", "b", "c"):
        path = fig_dir / f"fig4{part}.png"
        picked = chosen[part][: limit[part]]
        if items[part]:
            write_grasp_figure(
                path,
                items[part],
                views=views,
                suptitle=f"Fig. 4{part} (SE1b): learned {what[part]} (test trials)",
            )
            seen = (
                f"{len(picked)} test trial(s): "
                + "; ".join(
                    f"{run.spec.label.split(', ')[1]}: {pre.strip().rstrip(':') or 'success'}, "
                    f"{t['grasp_class'][i]} ({_digits(int(t['n_digits'][i]))}; "
                    f"{trial_source(run, t, i)})"
                    for run, t, i, pre in picked
                )
                + "."
                + notes[part]
            )
        else:
            write_message_figure(
                path, f"Fig. 4{part} (SE1b)", f"no test trial is among the {what[part]}"
            )
            seen = f"None of the test trials is among the {what[part]}."
        out.append(
            Figure(
                f"fig4{part}",
                "SE1b",
                f"Fig. 4{part}: {what[part]}",
                f"figures/fig4{part}.png",
                CAPTION_FIG4[part],
                seen,
            )
        )
    return out


EXPERIMENT = Experiment(
    "se1b",
    "SE1b: learning to grasp without auto palm orienting",
    runs,
    CLAIMS,
    observe,
    figures,
    tests_note=lambda b: f"{b.tests(TEST_TRIALS)} test trials per object",
)
