"""SE4: generalisation to untrained object locations (Figs. 12, 13).

One run (10000 trials, the sphere at the 10 x 10 grid nodes, the location in A). Tests: the
100 untrained locations (the grid shifted by half a step toward lower PAR and higher MER: the
81 centres of the grid's squares and 19 past its bottom and right edges), and nine of them
(a 3 x 3 subset) twice, with two test streams, for Fig. 12.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ilgm.config import SimulationConfig, load_config
from ilgm.experiments.conditions import affordance, object_center
from ilgm.reproduce.base import Experiment, Figure, SeedRuns, grasp_items
from ilgm.reproduce.claims import Claim, Contains, Prop
from ilgm.reproduce.data import TestData
from ilgm.reproduce.specs import Budget, RunSpec, TestSpec, paper_trials
from ilgm.viz.figures import shared_views, write_grasp_grid, write_location_maps

PAPER_SUCCESS = 85
# Generalisation probes (issue 14, item 5): 20 object positions of our choosing, off the
# training grid's nodes, at RAD 1000, 1100 and 1200 from the shoulder (the grid's sphere is
# gridRAD: 1100, or 1300 in the original profile), tested as `ilgm test --object-at` tests:
# the world point, its affordance coded from its direction as training codes it.
# (PAR, MER, RAD): degrees and units from the shoulder.
OFF_GRID = (
    (-40.0, -40.0, 1100.0), (-20.0, 10.0, 1100.0), (0.0, -12.0, 1100.0), (12.0, 33.0, 1100.0),
    (38.0, -3.0, 1100.0), (22.0, -28.0, 1100.0), (-8.0, 41.0, 1100.0),
    (-30.0, -20.0, 1000.0), (-10.0, 20.0, 1000.0), (3.0, 7.0, 1000.0), (27.0, -13.0, 1000.0),
    (35.0, 30.0, 1000.0), (-42.0, 12.0, 1000.0),
    (-27.0, 33.0, 1200.0), (-3.0, -33.0, 1200.0), (17.0, 13.0, 1200.0), (30.0, -40.0, 1200.0),
    (44.0, 8.0, 1200.0), (-17.0, -3.0, 1200.0), (8.0, -22.0, 1200.0),
)  # fmt: skip
OFF_GRID_TRIALS = 5  # test trials per probe point
FIG12_PAR = (30.0, 0.0, -30.0)  # rows, top to bottom
FIG12_MER = (-30.0, 0.0, 30.0)  # columns, left to right

CAPTION_FIG12 = (
    "Fig. 12a, b (SE4) the trained ILGM executed grasps twice (a, b) to objects located at nine "
    "different locations in the workspace. The grasp locations were not used in the training. "
    "Note that although the target locations were the same for a and b cases, the grasps "
    "executed differed showing that ILGM learned a set of grasps for each target location"
)
CAPTION_FIG13 = (
    "Fig. 13a, b (SE4) a The object locations used in training is illustrated. b The dependency "
    "of the Hand Position layer output on the object location is shown. The grid in the left "
    "panel also indicates the object locations used for the generation of the image map matrix "
    "in panel b. The topology correspondence is indicated with the common labels 1, 2, 3 and 4. "
    "The label O indicates the shoulder position"
)


def grid_steps(config: SimulationConfig) -> tuple[float, float]:
    """(dPAR, dMER): the grid's spacing in degrees."""
    dp = (config.gridPARmax - config.gridPARmin) / max(1, config.obj_locPAR_code_len - 1)
    dm = (config.gridMERmax - config.gridMERmin) / max(1, config.obj_locMER_code_len - 1)
    return float(dp), float(dm)


def untrained_locations(config: SimulationConfig) -> list[tuple[float, float]]:
    """The untrained test locations: node (PAR_i, MER_j) moved to (PAR_i - dPAR/2,
    MER_j + dMER/2), one per node (100 for the 10 x 10 grid)."""
    dp, dm = grid_steps(config)
    return [(round(p - dp / 2, 9), round(m + dm / 2, 9)) for p, m in config.grid_nodes()]


def inside_patch(config: SimulationConfig, par: float, mer: float) -> bool:
    """Whether a location lies within the training grid's patch (edges included)."""
    return (
        config.gridPARmin <= par <= config.gridPARmax
        and config.gridMERmin <= mer <= config.gridMERmax
    )


def off_grid_points() -> tuple[tuple[float, float, float], ...]:
    """The probe points of ``OFF_GRID`` as world points (x, y, z)."""
    return tuple(tuple(round(float(v), 6) for v in object_center(p, m, r)) for p, m, r in OFF_GRID)


def fig12_locations() -> tuple[tuple[float, float], ...]:
    return tuple((p, m) for p in FIG12_PAR for m in FIG12_MER)


def runs(budget: Budget, seed: int) -> list[RunSpec]:
    cfg = load_config("se4")
    locs = tuple(untrained_locations(cfg))
    nine = fig12_locations()
    missing = [x for x in nine if x not in locs]
    if missing:  # the 3 x 3 subset must be untrained test locations
        raise ValueError(f"Fig. 12 locations {missing} are not among the test locations")
    tests = (
        TestSpec("untrained100", len(locs), locations=locs),
        TestSpec("fig12a", len(nine), locations=nine, seed_offset=0),
        TestSpec("fig12b", len(nine), locations=nine, seed_offset=1),
        TestSpec("offgrid20", OFF_GRID_TRIALS * len(OFF_GRID), points=off_grid_points()),
    )
    return [
        RunSpec(
            "se4",
            "se4",
            "SE4, sphere at varied locations",
            "se4",
            trials=budget.trials(paper_trials("se4")),
            seed=seed,
            tests=tests,
        )
    ]


def plans_differ(a: TestData, b: TestData) -> np.ndarray:
    """Per trial (the same locations in the same order): whether the two tests chose different
    units (v, h or r)."""
    out = np.zeros(min(a.n, b.n), dtype=bool)
    for k in ("v_index", "h_index", "r_index"):
        x = np.asarray(a[k], dtype=float)[: out.size]
        y = np.asarray(b[k], dtype=float)[: out.size]
        out |= ~((x == y) | (np.isnan(x) & np.isnan(y)))
    return out


CLAIMS = (
    Claim(
        "se4.generalization",
        "SE4",
        "Grasps generalise to 100 untrained object locations.",
        "85/100",
        "successful test grasps of 100",
        f"A number of the paper: holds if {PAPER_SUCCESS} lies inside the 95% interval of the "
        "count (one test trial per location; Wilson, times 100).",
        Contains(float(PAPER_SUCCESS)),
        paper_value=float(PAPER_SUCCESS),
        show=lambda m: (
            f"{m['measured']:.3g} (inside the patch {m['inside']:.3g} of "
            f"{m['n_inside']:.3g}, past its edges {m['outside']:.3g} of "
            f"{m['n_outside']:.3g})"
        ),
        figure="fig13",
    ),
    Claim(
        "se4.multiple_plans",
        "SE4",
        "ILGM holds several plans per location: two test runs "
        "at the same nine untrained locations choose different grasps.",
        '"the grasps executed differed showing that ILGM learned a set of grasps for each '
        'target location"',
        "locations of 9",
        "A number of the paper (the grasps differed: 9 of 9): holds if 9 lies inside the 95% "
        "interval of the count of locations that get a different plan (unit indices of V, H "
        "or R) in the two runs.",
        Contains(9.0),
        paper_value=9.0,
        figure="fig12",
    ),
    Claim(
        "se4.off_grid",
        "SE4",
        f"Successful grasps at {len(OFF_GRID)} object positions off the training grid, "
        f"{OFF_GRID_TRIALS} test trials each, at RAD 1000, 1100 and 1200 (reported).",
        "not given",
        "share of test trials",
        "Reported only (a generalisation probe of ours; `ilgm test --object-at`).",
        None,
        show=lambda m: (
            f"{m['measured']:.3g} (RAD 1000: {m['r1000']:.3g}, 1100: {m['r1100']:.3g}, "
            f"1200: {m['r1200']:.3g}; points with a success {m['points_ok']:.3g} of "
            f"{m['points']:.3g})"
        ),
        figure="se4_offgrid",
    ),
    Claim(
        "se4.fig12_success",
        "SE4",
        "Successful grasps among Fig. 12's 18 test trials (reported).",
        "not given",
        "test trials of 18",
        "Reported only.",
        None,
    ),
)


def observe(rs: SeedRuns) -> dict:
    run = rs.get("se4")
    if run is None or not run.ok:
        return {}
    t = run.tests["untrained100"]
    cfg = run.config
    ok = np.asarray(t["success"], dtype=bool)
    inside = np.array(
        [inside_patch(cfg, p, m) for p, m in zip(t["loc_par"], t["loc_mer"], strict=True)],
        dtype=bool,
    )
    a, b = run.tests["fig12a"], run.tests["fig12b"]
    out = {}
    if "offgrid20" in run.tests:
        out["se4.off_grid"] = off_grid_observation(run.tests["offgrid20"])
    return out | {
        "se4.generalization": {
            "measured": Prop(int(ok.sum()), t.n, scale=t.n),
            "n": t.n,
            "inside": int(ok[inside].sum()),
            "n_inside": int(inside.sum()),
            "outside": int(ok[~inside].sum()),
            "n_outside": int((~inside).sum()),
            "rate_inside": Prop(int(ok[inside].sum()), int(inside.sum())),
        },
        "se4.multiple_plans": {
            "measured": Prop(int(plans_differ(a, b).sum()), a.n, scale=a.n),
            "n": a.n,
        },
        "se4.fig12_success": {
            "measured": Prop(
                int(np.sum(a["success"]) + np.sum(b["success"])), a.n + b.n, scale=a.n + b.n
            )
        },
    }


def off_grid_success(test: TestData) -> np.ndarray:
    """(successes, trials) per probe point of ``OFF_GRID``, in its order (the test cycles
    through the points)."""
    ok = np.asarray(test["success"], dtype=bool)
    k = len(OFF_GRID)
    counts = np.zeros((k, 2), dtype=int)
    for i, s in enumerate(ok):
        counts[i % k] += (int(s), 1)
    return counts


def off_grid_observation(test: TestData) -> dict:
    c = off_grid_success(test)
    rad = np.array([r for _, _, r in OFF_GRID])
    share = {
        f"r{r:.0f}": float(c[rad == r, 0].sum() / max(1, c[rad == r, 1].sum()))
        for r in (1000.0, 1100.0, 1200.0)
    }
    return {
        "measured": Prop(int(c[:, 0].sum()), int(c[:, 1].sum())),
        "points": len(OFF_GRID),
        "points_ok": int(np.sum(c[:, 0] > 0)),
        **share,
    }


def hand_position_maps(run, nodes) -> dict[tuple[float, float], np.ndarray]:
    """The Hand Position distribution (summed over radius) for each location."""
    cfg = run.config
    out = {}
    for p, m in nodes:
        d = run.run.learner.hand_position_distribution(affordance(cfg, location=(p, m)))
        out[(p, m)] = d.probability.sum(axis=2)
    return out


def figures(rs: SeedRuns, fig_dir: Path) -> list[Figure]:
    run = rs.get("se4")
    if run is None or not run.ok:
        return []
    cfg = run.config
    out = []
    a, b = run.tests["fig12a"], run.tests["fig12b"]
    differ = plans_differ(a, b)
    grids = {}
    for tag, t in (("a", a), ("b", b)):
        cells = {}
        for i in range(t.n):
            p, m = float(t["loc_par"][i]), float(t["loc_mer"][i])
            (item,) = grasp_items(run, t, [i])
            cells[(FIG12_PAR.index(p), FIG12_MER.index(m))] = item
        grids[tag] = cells
    # one camera for both runs' eighteen grasps, so that a and b compare panel by panel
    views = shared_views([it for cells in grids.values() for it in cells.values()])
    for tag, cells in grids.items():
        write_grasp_grid(
            fig_dir / f"fig12{tag}.png",
            cells,
            (3, 3),
            views=views,
            suptitle=f"Fig. 12{tag} (SE4): grasps at nine untrained locations, test "
            f"run {tag} (rows PAR 30, 0, -30; columns MER -30, 0, 30)",
            row_labels=[f"PAR {p:g}°" for p in FIG12_PAR],
        )
    seen = (
        f"The two runs chose different plans at {int(differ.sum())} of {differ.size} "
        f"locations; run a succeeded at {int(np.sum(a['success']))}, run b at "
        f"{int(np.sum(b['success']))} of 9. The paper's sphere is modelled, and drawn, as a "
        "regular dodecahedron (as in the original simulator; docs/body.md, 'Objects (D13)')."
    )
    out.append(
        Figure(
            "fig12",
            "SE4",
            "Fig. 12a: nine untrained locations, run a",
            "figures/fig12a.png",
            CAPTION_FIG12,
            seen,
        )
    )
    out.append(
        Figure(
            "fig12b",
            "SE4",
            "Fig. 12b: the same locations, run b",
            "figures/fig12b.png",
            CAPTION_FIG12,
            seen,
        )
    )
    nodes = cfg.grid_nodes()
    dist = run.run.learner.hand_position_distribution(affordance(cfg, location=nodes[0]))
    maps = hand_position_maps(run, nodes)
    write_location_maps(
        fig_dir / "fig13.png",
        maps,
        np.asarray(dist.axes[0]),
        np.asarray(dist.axes[1]),
        train_nodes=nodes,
        test_locations=untrained_locations(cfg),
        suptitle="Fig. 13 (SE4): training locations and the Hand Position distribution at each",
    )
    if "offgrid20" in run.tests:
        out.append(_off_grid_figure(run, fig_dir))
    peak = {k: float(v.max()) for k, v in maps.items()}
    right = np.mean([v for (p, m), v in peak.items() if m > 0])
    left = np.mean([v for (p, m), v in peak.items() if m < 0])
    t = run.tests["untrained100"]
    out.append(
        Figure(
            "fig13",
            "SE4",
            "Fig. 13: training grid and Hand Position maps",
            "figures/fig13.png",
            CAPTION_FIG13,
            f"Mean peak probability of the maps: {right:.3f} on the right (MER > 0), "
            f"{left:.3f} on the left; {int(np.sum(t['success']))} of {t.n} untrained "
            "test locations grasped.",
        )
    )
    return out


def _off_grid_figure(run, fig_dir: Path) -> Figure:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    cfg = run.config
    c = off_grid_success(run.tests["offgrid20"])
    nodes = np.asarray(cfg.grid_nodes(), dtype=float)
    fig, ax = plt.subplots(figsize=(7.6, 6.6))
    ax.scatter(nodes[:, 1], nodes[:, 0], s=10, color="0.6", label="training nodes (RAD "
               f"{cfg.gridRAD:g})")  # fmt: skip
    marker = {1000.0: "v", 1100.0: "o", 1200.0: "^"}
    cmap = plt.get_cmap("viridis")
    for (p, m, r), (k, n) in zip(OFF_GRID, c, strict=True):
        ax.scatter(m, p, s=150, marker=marker[r], c=[cmap(k / n if n else 0)], edgecolor="k")
        ax.annotate(f"{k}/{n}", (m, p), xytext=(7, 5), textcoords="offset points", fontsize=7)
    for r, mk in marker.items():
        ax.scatter([], [], marker=mk, color="w", edgecolor="k", label=f"probe, RAD {r:g}")
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 1))
    fig.colorbar(sm, ax=ax, label="test success at the probe (share of its trials)")
    ax.set_xlabel("MER (azimuth from the shoulder), degrees")
    ax.set_ylabel("PAR (elevation from the shoulder), degrees")
    ax.set_title(
        f"SE4 generalisation probes: {len(OFF_GRID)} positions off the grid "
        f"({OFF_GRID_TRIALS} trials each); success {int(c[:, 0].sum())} of {int(c[:, 1].sum())}",
        fontsize=9,
    )
    ax.legend(fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.1), ncol=4)
    fig.tight_layout()
    fig.savefig(fig_dir / "se4_offgrid.png", dpi=110)
    plt.close(fig)
    obs = off_grid_observation(run.tests["offgrid20"])
    return Figure(
        "se4_offgrid",
        "SE4",
        "SE4 generalisation probes off the grid (ours)",
        "figures/se4_offgrid.png",
        "Not in the paper: the trained SE4 model tested at 20 object positions of our choosing, "
        "off the training grid's nodes, at 1000, 1100 and 1200 from the shoulder (the grid's "
        "sphere: gridRAD) "
        "(`ilgm test RUN --object-at X,Y,Z`).",
        f"Success {obs['measured'].k} of {obs['measured'].n} test trials; at RAD 1000 "
        f"{obs['r1000']:.2f}, 1100 {obs['r1100']:.2f}, 1200 {obs['r1200']:.2f}; "
        f"{obs['points_ok']} of {obs['points']} points with a success.",
    )


EXPERIMENT = Experiment(
    "se4",
    "SE4: generalization to different target locations",
    runs,
    CLAIMS,
    observe,
    figures,
    tests_note=lambda b: (
        "100 untrained locations, one trial each; 9 locations twice; 20 off-grid positions "
        f"{OFF_GRID_TRIALS} times each (fixed)"
    ),
)
