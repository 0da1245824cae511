"""SE1a: learning to grasp with automatic palm orientation (Fig. 3).

Two runs, the object elevated in front (``se1a``) and at the lower left (``se1a_left``), 1000
trials each. The measures are read off the trained Hand Position layer: its distribution summed
over radius, as an (azimuth, elevation) map, and the probability mass on each side.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np

from ilgm.experiments.conditions import training_conditions
from ilgm.reproduce.base import Experiment, Figure, SeedRuns, grasp_items, pick
from ilgm.reproduce.claims import Above, Claim, Prop
from ilgm.reproduce.data import RunData
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials
from ilgm.viz.figures import write_grasp_figure, write_hand_position_maps, write_message_figure

CAPTION_FIG3 = (
    "Fig. 3a, b (SE1a) The trained model's Hand Position layers are shown as a 3D plot for two "
    "different object positions. One dimension is summed to reduce the 4D map to a 3D map. The "
    "map shows that when the object is elevated in the frontal workspace a grasp from bottom is "
    "appropriate (a), whereas when the object is located on the left side of the workspace, an "
    "approach from the right side of the object would be appropriate (b). The correspondence "
    "between the most dominantly represented parameters and the corresponding approach "
    "directions are illustrated with arrows (a, b). The polar coordinate system in which the "
    "Hand Position layer parameters are specified is illustrated in Appendix 1"
)

TEST_TRIALS = 100


def hand_position_map(run: RunData) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The trained Hand Position distribution summed over radius: (prob (n_az, n_el),
    azimuths, elevations), degrees."""
    cond = training_conditions(run.config)[0]
    dist = run.run.learner.hand_position_distribution(cond.affordance)
    return dist.probability.sum(axis=2), np.asarray(dist.axes[0]), np.asarray(dist.axes[1])


def elevation_masses(p2: np.ndarray, elevation: np.ndarray) -> tuple[float, float]:
    """(mass at elevation < 0, mass at elevation > 0) of an (azimuth, elevation) map."""
    el = np.asarray(elevation, dtype=float)
    col = np.asarray(p2, dtype=float).sum(axis=0)
    return float(col[el < 0].sum()), float(col[el > 0].sum())


def azimuth_masses(p2: np.ndarray, azimuth: np.ndarray) -> tuple[float, float]:
    """(mass at 0 < azimuth < 180, the right side; mass at -180 < azimuth < 0, the left side).
    Azimuth 0 (the near side) and +-180 (the far side) belong to neither side."""
    a = np.asarray(azimuth, dtype=float)
    row = np.asarray(p2, dtype=float).sum(axis=1)
    right = (a > 0) & (a < 180)
    left = (a < 0) & (a > -180)
    return float(row[right].sum()), float(row[left].sum())


def front_masses(p2: np.ndarray, azimuth: np.ndarray) -> tuple[float, float]:
    """(mass at |azimuth| < 90, the near (front) half; mass at |azimuth| > 90, the far half)."""
    a = np.asarray(azimuth, dtype=float)
    row = np.asarray(p2, dtype=float).sum(axis=1)
    return float(row[np.abs(a) < 90].sum()), float(row[np.abs(a) > 90].sum())


def uniform(p2: np.ndarray) -> np.ndarray:
    return np.full(np.shape(p2), 1.0 / np.size(p2))


def runs(budget: Budget, seed: int) -> list[RunSpec]:
    tests = (TestSpec("test", budget.tests(TEST_TRIALS)),)
    return [
        RunSpec(
            "se1a",
            "se1a_front",
            "SE1a, object elevated in front",
            "se1a",
            trials=budget.trials(paper_trials("se1a")),
            seed=seed,
            tests=tests,
        ),
        RunSpec(
            "se1a",
            "se1a_left",
            "SE1a, object at the lower left",
            "se1a_left",
            trials=budget.trials(paper_trials("se1a_left")),
            seed=seed,
            tests=tests,
        ),
    ]


def _mass_text(a: str, b: str):
    return lambda m: (
        f"{a} {m[a]:.2f}, {b} {m[b]:.2f}: difference {m['measured']:+.2f} "
        f"(untrained {m['baseline']:+.2f})"
    )


_MASS_RULE = (
    " Directional: holds only if the 95% interval of the difference (a percentile bootstrap "
    "over seeds; at least 5 seeds to judge) lies above the untrained learner's difference "
    "(its uniform distribution's, in details as baseline)."
)


CLAIMS = (
    Claim(
        "se1a.front.below",
        "SE1a",
        "Object elevated in front: the Hand Position layer "
        "favours approaches from below the object (elevation < 0).",
        '"the model represented the approach directions β < 0° (below the object) ... with a '
        'higher probability"',
        "probability mass below minus above (Hand Position, summed over radius)",
        "The mass at elevation < 0 minus the mass at elevation > 0 in the trained "
        "distribution." + _MASS_RULE,
        Above("baseline"),
        show=_mass_text("below", "above"),
        figure="fig3",
    ),
    Claim(
        "se1a.front.front_right",
        "SE1a",
        "Object elevated in front: approaches from the "
        "front/right half (-90° < azimuth < 90°) favoured over the far half.",
        '"-90° < α < 90° (right and/or front of the object) with a higher probability"',
        "probability mass front minus far half (Hand Position, summed over radius)",
        "The mass at |azimuth| < 90° minus the mass at |azimuth| > 90°." + _MASS_RULE,
        Above("baseline"),
        show=_mass_text("front", "far"),
        figure="fig3",
    ),
    Claim(
        "se1a.left.right",
        "SE1a",
        "Object at the lower left: the Hand Position layer "
        "favours approaches from the object's right side (azimuth > 0).",
        '"a grasp directed to the right side of the object is likely to result in a stable '
        'grasp evidenced by the high activity where α > 0°"',
        "probability mass right minus left (Hand Position, summed over radius)",
        "The mass at 0° < azimuth < 180° minus the mass at -180° < azimuth < 0° (azimuth 0 "
        "and ±180, the near and far sides, count for neither)." + _MASS_RULE,
        Above("baseline"),
        show=_mass_text("right", "left"),
        figure="fig3",
    ),
    Claim(
        "se1a.front.success",
        "SE1a",
        "Object elevated in front: test success rate after "
        "training (reported; the paper gives none).",
        "not given",
        "fraction of test trials",
        "Reported only.",
        None,
    ),
    Claim(
        "se1a.left.success",
        "SE1a",
        "Object at the lower left: test success rate after "
        "training (reported; the paper gives none).",
        "not given",
        "fraction of test trials",
        "Reported only.",
        None,
    ),
)


def observe(rs: SeedRuns) -> dict:
    out: dict = {}
    for key, tag in (("se1a_front", "front"), ("se1a_left", "left")):
        run = rs.get(key)
        if run is None or not run.ok:
            continue
        p2, az, el = hand_position_map(run)
        u = uniform(p2)
        if tag == "front":
            below, above = elevation_masses(p2, el)
            ub, ua = elevation_masses(u, el)
            out["se1a.front.below"] = {
                "measured": below - above,
                "below": below,
                "above": above,
                "baseline": ub - ua,
            }
            fr, back = front_masses(p2, az)
            uf, uk = front_masses(u, az)
            out["se1a.front.front_right"] = {
                "measured": fr - back,
                "front": fr,
                "far": back,
                "baseline": uf - uk,
            }
        else:
            right, left = azimuth_masses(p2, az)
            ur, ul = azimuth_masses(u, az)
            out["se1a.left.right"] = {
                "measured": right - left,
                "right": right,
                "left": left,
                "baseline": ur - ul,
            }
        t = run.tests["test"]
        out[f"se1a.{tag}.success"] = {"measured": Prop(int(np.sum(t["success"])), t.n)}
    return out


LOCATIONS = (
    ("se1a_front", "a: object elevated in front"),
    ("se1a_left", "b: object at the lower left"),
)


def figures_all(seeds: Mapping[int, SeedRuns], fig_dir: Path) -> list[Figure]:
    """Fig. 3's maps: the trained Hand Position distribution averaged over every seed's run,
    so that the figure shows what the claims beside it measure (the masses of the mean map
    are the means of the seeds' masses, as the claims pool them). One seed's map can show the
    opposite of the mean (seed 0's did)."""
    panels, notes = [], []
    for key, name in LOCATIONS:
        runs = [rs[key] for rs in seeds.values() if key in rs and rs[key].ok]
        if not runs:
            continue
        maps = [hand_position_map(r) for r in runs]
        p2 = np.mean([m[0] for m in maps], axis=0)
        az, el = maps[0][1], maps[0][2]
        below, above = elevation_masses(p2, el)
        right, left = azimuth_masses(p2, az)
        loc = runs[0].config.object_location
        used = sorted(r.spec.seed for r in runs)
        which = (
            f"the mean of {len(used)} seeds ({used[0]}-{used[-1]})"
            if len(used) > 1
            else (f"seed {used[0]}")
        )
        panels.append(
            (
                f"SE1a {name}\n(PAR {loc[0]:g}°, MER {loc[1]:g}° from the shoulder; "
                f"{runs[0].spec.trials} trials; {which})",
                p2,
                az,
                el,
            )
        )
        notes.append(
            f"mass below (β<0) {below:.2f}, above {above:.2f}; "
            f"right (α>0) {right:.2f}, left {left:.2f}"
        )
    if not panels:
        return []
    write_hand_position_maps(
        fig_dir / "fig3_hand_position.png",
        panels,
        notes=notes,
        suptitle="Fig. 3 (SE1a): trained Hand Position distribution, summed over radius"
        + (f", the mean over {len(seeds)} seeds" if len(seeds) > 1 else ""),
    )
    seen = "; ".join(f"{p[0].splitlines()[0]}: {n}" for p, n in zip(panels, notes, strict=True))
    return [
        Figure(
            "fig3",
            "SE1a",
            "Fig. 3: Hand Position maps" + (" (mean over seeds)" if len(seeds) > 1 else ""),
            "figures/fig3_hand_position.png",
            CAPTION_FIG3,
            f"{seen}. The red cross marks the most probable unit.",
            drawn_from=(
                f"every seed: the mean of the {len(seeds)} seeds' maps, as the claims pool "
                "them (the masses of the mean map are the means of the seeds' masses)"
                if len(seeds) > 1
                else None
            ),
        )
    ]


def figures(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    grasps = []
    for key, name in LOCATIONS:
        run = rs.get(key)
        if run is None or not run.ok:
            continue
        t = run.tests["test"]
        ok = np.flatnonzero(np.asarray(t["success"], dtype=bool))
        if ok.size:
            best = ok[np.argsort(-np.asarray(t["h_probability"], dtype=float)[ok])][:1]
            grasps += grasp_items(run, t, pick(best, 1), prefix=f"{name}\n")
    out: list[Figure] = []
    path = fig_dir / "fig3_grasps.png"
    if grasps:
        write_grasp_figure(
            path,
            grasps,
            suptitle="Fig. 3 (SE1a): a learned grasp per object "
            "location (the successful test trial with the most probable approach)",
        )
        seen = f"{len(grasps)} successful test grasp(s) rendered."
    else:
        write_message_figure(path, "Fig. 3 (SE1a) grasps", "no successful test grasp to render")
        seen = "No successful test grasp to render."
    out.append(
        Figure(
            "fig3_grasps",
            "SE1a",
            "Fig. 3: learned grasps",
            "figures/fig3_grasps.png",
            "Figure 3a illustrates a grasp discovered by the model for the case when "
            "the object was elevated in the workspace and the hand could not reach the "
            "space above the object. (Results, SE1a)",
            seen,
        )
    )
    return out


EXPERIMENT = Experiment(
    "se1a",
    "SE1a: learning to grasp with auto palm orienting",
    runs,
    CLAIMS,
    observe,
    figures,
    tests_note=lambda b: f"{b.tests(TEST_TRIALS)} test trials per run (success rate only)",
    figures_all=figures_all,
)
