"""SE2a and SE2b: the small cube on and under the table (Figs. 5, 6).

One run each (45000 trials), 200 test trials. Measures: the grasp classes among the successful
test grasps, and where the wrist ends relative to the table (its final position from forward
kinematics, the table from the condition's scene).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.experiments.conditions import training_conditions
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
    share,
    single_digit,
    single_digit_claim,
)
from ilgm.reproduce.claims import Above, Apart, Claim, Contains, Prop
from ilgm.reproduce.data import TestData
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials
from ilgm.viz.figures import write_grasp_figure, write_message_figure

TEST_TRIALS = 200

CAPTION_FIG5 = (
    "Fig. 5a, b (SE2a) ILGM learned a ‘menu’ of precision grips with the common property that "
    "the wrist was placed well above the object. The orientation of the hand and the contact "
    "points on the object showed some variability. Two example precision grips are shown in the "
    "figure. In addition to precision grips, where thumb opposes more than one finger (a), ILGM "
    "also acquired precision grips where the thumb opposes the index finger (b)"
)
CAPTION_FIG6 = (
    "Fig. 6a, b (SE2b): underarm grasping learned. Most of the learned grasps were precision "
    "grips (a). Side or lateral grips (thumb opposing the side of the index finger) were also "
    "observed, as in b"
)


def wrist_heights(test: TestData) -> np.ndarray:
    """The final wrist height (world y) of each test trial."""
    return np.asarray(test["wrist_pos"], dtype=float).reshape(-1, 3)[:, 1]


def wrist_side_shares(
    test: TestData, top: float, bottom: float, object_top: float
) -> dict[str, float]:
    """Among successful test grasps: the share with the wrist above the table top, below its
    bottom, and above the object's top."""
    ok = np.asarray(test["success"], dtype=bool)
    y = wrist_heights(test)[ok]
    n = int(ok.sum())
    counts = {
        "above_top": int((y > top).sum()),
        "below_bottom": int((y < bottom).sum()),
        "above_object": int((y > object_top).sum()),
    }
    return {
        **{k: share(v, n) for k, v in counts.items()},
        **{f"n_{k}": v for k, v in counts.items()},
        "success": n,
    }


def _name(key: str) -> str:
    return key[:3].upper() + key[3:]  # "se2a" -> "SE2a"


def _scene(run):
    return training_conditions(run.config)[0].scene


def _object_top(scene) -> float:
    obj = scene.object
    return float(scene.center[1] + getattr(obj, "side", 0.0) / 2.0)


def _runs_for(key: str, label: str):
    def runs(budget: Budget, seed: int) -> list[RunSpec]:
        return [
            RunSpec(
                key,
                key,
                label,
                key,
                trials=budget.trials(paper_trials(key)),
                seed=seed,
                tests=(
                    TestSpec("test", budget.tests(TEST_TRIALS)),
                    # The random-plan density: the same test with the untrained learner.
                    TestSpec("random", budget.tests(TEST_TRIALS), weights="initial"),
                ),
            )
        ]

    return runs


def _common_claims(key: str, name: str, fig: str) -> tuple[Claim, ...]:
    return (
        Claim(
            f"{key}.success",
            name,
            "Grasps are learned: test success rate.",
            '"ILGM learned a ‘menu’ of precision grips" (no rate given)'
            if key == "se2a"
            else '"ILGM learned precision type underarm grasps" (no rate given)',
            "fraction of test trials",
            LEARNED_RULE,
            Apart("measured", "random"),
            show=lambda m: f"{m['measured']:.3g} (random plans {m['random']:.3g})",
        ),
        Claim(
            f"{key}.no_power",
            name,
            "No power grasps among the learned grasps.",
            '"the grasp repertoire formed by ILGM did not include power grasping"',
            "share of successful test grasps",
            "A number of the paper (none): holds if 0 lies inside the 95% interval of the "
            "share of power grasps among the successful test grasps.",
            Contains(0.0),
            paper_value=0.0,
            figure=fig,
        ),
    )


def _wrist_text(side: str):
    return lambda m: (
        f"{m['measured']:.2f} of {m['success']:.3g} successes "
        f"({'above the object top' if side == 'above' else 'above the table top'}"
        f": {m['above_object' if side == 'above' else 'above_top']:.2f})"
    )


CLAIMS_2A = (
    *_common_claims("se2a", "SE2a", "fig5"),
    Claim(
        "se2a.wrist_above",
        "SE2a",
        "The wrist ends above the table top in the learned grasps.",
        '"The grasp ‘menu’ acquired for the cube on the table task was composed of grasps '
        'with wrist positions above the object."',
        "share of successful test grasps",
        "A number of the paper (all of them): holds if 1 lies inside the 95% interval of the "
        "share of successful test grasps that end with the wrist (joint wrist_bank) above the "
        "table's top surface; the share above the cube's top is in details.",
        Contains(1.0),
        paper_value=1.0,
        show=_wrist_text("above"),
        figure="fig5",
    ),
    Claim(
        "se2a.two_digit",
        "SE2a",
        "Two-digit precision grips (thumb against the index) are among the learned grasps.",
        '"two-finger precision grips were also acquired (Fig. 5b)"',
        "share of successful test grasps",
        "Existence: holds if the 95% interval of the share of precision-type grasps with "
        "exactly 2 digits among the successful test grasps lies above 0.",
        Above(0.0),
        show=lambda m: f"{m['measured']:.3g} ({m['count']:.3g} of {m['success']:.3g})",
        figure="fig5",
    ),
    Claim(
        "se2a.lateral_pinch",
        "SE2a",
        "Lateral pinches on the table (reported; the paper "
        "implies none: it names the lateral pinch as what SE2b afforded and SE2a did not).",
        "not mentioned for SE2a",
        "share of successful test grasps",
        "Reported only.",
        None,
    ),
    single_digit_claim("se2a", "SE2a", "cube on the table"),
    pulling_claim("se2a", "SE2a", "cube on the table"),
)

CLAIMS_2B = (
    *_common_claims("se2b", "SE2b", "fig6"),
    Claim(
        "se2b.wrist_below",
        "SE2b",
        "Underarm grasps: the wrist ends below the table's bottom.",
        '"ILGM learned precision type underarm grasps to avoid collision with the modeled table"',
        "share of successful test grasps",
        "A number of the paper (all of them): holds if 1 lies inside the 95% interval of the "
        "share of successful test grasps that end with the wrist (joint wrist_bank) below the "
        "table's bottom surface.",
        Contains(1.0),
        paper_value=1.0,
        show=lambda m: f"{m['measured']:.2f} of {m['success']:.3g} successes",
        figure="fig6",
    ),
    Claim(
        "se2b.lateral_pinch",
        "SE2b",
        "Lateral pinches are among the learned grasps.",
        '"Side or lateral grips (thumb opposing the side of the index finger) were also observed"',
        "share of successful test grasps",
        "Existence: holds if the 95% interval of the share of lateral pinches among the "
        "successful test grasps lies above 0.",
        Above(0.0),
        show=lambda m: f"{m['measured']:.3g} ({m['count']:.3g} of {m['success']:.3g})",
        figure="fig6",
    ),
    single_digit_claim("se2b", "SE2b", "cube under the table"),
    pulling_claim("se2b", "SE2b", "cube under the table"),
)


def _observe_for(key: str):
    def observe(rs: SeedRuns) -> dict:
        run = rs.get(key)
        if run is None or not run.ok:
            return {}
        t = run.tests["test"]
        c = class_counts(t)
        scene = _scene(run)
        sides = wrist_side_shares(t, scene.table.top, scene.table.bottom, _object_top(scene))
        s = c["success"]
        note = "no successful test grasp" if s == 0 else None
        rand = random_success(run.tests.get("random"))
        lateral = c["lateral pinch"]
        out = {
            f"{key}.success": {
                "measured": Prop(s, c["trials"]),
                "random": rand,
                "note": None if rand is not None else "no random-plan test",
            },
            f"{key}.no_power": {
                "measured": Prop(c["power"], s),
                "success": s,
                "note": note,
                "precision": share(c["precision"], s),
                "lateral": share(lateral, s),
            },
            f"{key}.lateral_pinch": {
                "measured": Prop(lateral, s),
                "count": lateral,
                "success": s,
                "note": note,
            },
            f"{key}.single_digit": as_share(single_digit(t)),
            f"{key}.pulling_contact": as_share(pulling(t)),
        }
        wrist = {k: v for k, v in sides.items() if not k.startswith("n_")}
        if key == "se2a":
            out["se2a.wrist_above"] = {
                **wrist,
                "measured": Prop(sides["n_above_top"], s),
                "above_object": Prop(sides["n_above_object"], s),
                "note": note,
            }
            out["se2a.two_digit"] = {
                "measured": Prop(c["precision_2"], s),
                "count": c["precision_2"],
                "success": s,
                "three_plus": c["precision_3plus"],
                "note": note,
            }
        else:
            out["se2b.wrist_below"] = {
                **wrist,
                "measured": Prop(sides["n_below_bottom"], s),
                "note": note,
            }
        return out

    return observe


def _figures_for(key: str, fig: str, caption: str):
    def figures(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
        run = rs.get(key)
        if run is None or not run.ok:
            return []
        t = run.tests["test"]
        ok = np.asarray(t["success"], dtype=bool)
        cls = np.asarray(t["grasp_class"], dtype=object)
        dig = np.asarray(t["n_digits"], dtype=float)
        precise = ok & (cls == "precision")
        chosen = pick(np.flatnonzero(precise & (dig >= 3)), 1)
        chosen += pick(np.flatnonzero(precise & (dig == 2)), 1)
        chosen += pick(np.flatnonzero(ok & (cls == "lateral pinch")), 1)
        rest = [i for i in np.flatnonzero(ok) if i not in chosen]
        chosen += pick(rest, max(0, 3 - len(chosen)))
        path = fig_dir / f"{fig}_{key}.png"
        name = "cube on the table" if key == "se2a" else "cube under the table"
        if chosen:
            write_grasp_figure(
                path,
                grasp_items(run, t, chosen),
                suptitle=f"{fig.replace('fig', 'Fig. ')} ({_name(key)}, {name}): "
                "learned grasps (successful test trials; the board is the table)",
            )
            c = class_counts(t)
            seen = (
                f"{c['success']} of {c['trials']} test trials succeed: power {c['power']}, "
                f"precision {c['precision']}, lateral pinch {c['lateral pinch']}."
            )
        else:
            write_message_figure(
                path, f"{fig} ({_name(key)})", f"no successful test grasp in {t.n} test trials"
            )
            seen = f"No successful test grasp in {t.n} test trials."
        return [
            Figure(
                fig,
                _name(key),
                f"{fig.replace('fig', 'Fig. ')}: {name}",
                f"figures/{path.name}",
                caption,
                seen,
            )
        ]

    return figures


EXPERIMENT_2A = Experiment(
    "se2a",
    "SE2a: cube on the table",
    _runs_for("se2a", "SE2a, cube on the table"),
    CLAIMS_2A,
    _observe_for("se2a"),
    _figures_for("se2a", "fig5", CAPTION_FIG5),
    tests_note=lambda b: f"{b.tests(TEST_TRIALS)} test trials",
)
EXPERIMENT_2B = Experiment(
    "se2b",
    "SE2b: cube under the table",
    _runs_for("se2b", "SE2b, cube under the table"),
    CLAIMS_2B,
    _observe_for("se2b"),
    _figures_for("se2b", "fig6", CAPTION_FIG6),
    tests_note=lambda b: f"{b.tests(TEST_TRIALS)} test trials",
)
