"""Does the simulator's force search matter? Our contact lists scored by its random hill-climb
beside our exact minimum, on its own set-up (issue 14, switch c's `forceSearch`).

The simulator does not minimise its cost: `ContactList.searchNewton` starts every force at
1 + U(0, 1), perturbs one at a time by +-(0.1 + U) x 0.1 (never to 1 or below, `MIN_FTOR`),
takes a worse move back by the perturbation x (1 + 0.5 U), and stops after newton_MAX_IT =
1000 counted moves or once the cost is at most 0.5 (`newton_zero`). Ours (`forceSearch
exact`) is the cost's exact minimum over f >= 1, the same cost (`costModel simulator`).

Here: the same random plans as `compare.py` draws (the untrained learner, the simulator's
mix of dowel tilts), each trial's contact list as our `original` profile builds it, its cost
once by our exact solve and once by a hill-climb written from the facts above (our code;
studies/simulator/simulator_setup.md, section 6). The table sets both beside the
simulator's own first scorings (`compare.py`'s statistics). A first check: the cost function
here, at the exact solve's forces, gives the exact solve's E_min.

    python studies/simulator/hillclimb.py [--setup setup.res] [--set TAG=VALUE] [--seed 0]

It writes hillclimb.json and hillclimb.md beside itself (or with --tag T, hillclimb-T.*).
"""

# numba compiles only the legacy np.random functions (seeded per contact list here)
# ruff: noqa: NPY002

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numba as nb
import numpy as np

HERE = Path(__file__).parent
sys.path.insert(0, str(HERE))
from compare import (  # noqa: E402
    COST_THRESHOLD,
    TILTS,
    compare_distributions,
    compare_shares,
    markdown,
    our_trials,
    parse_sets,
    simulator_rows,
)

NEWTON_MAX_IT = 1000
NEWTON_ZERO = 0.5
PERT_RATE = 0.1
MIN_FTOR = 1.0


@nb.njit(cache=True)
def simulator_cost(f, point, normal, direction, virtual, center, slip_cost):
    """The simulator's cost ((2 - TORW)|F| + TORW |T|) / M + slipCost x slip, TORW = 1, at
    forces f: F sums the normal parts of the touching contacts' forces and the virtual ones'
    whole force; T sums F x (p - C) / 100 over the touching ones; slip is the largest
    |F_par| / |F_normal| of the touching ones, charged only above 1 (1000 for a zero normal
    part)."""
    m = f.shape[0]
    fx = fy = fz = tx = ty = tz = 0.0
    maxslip = -1.0
    for i in range(m):
        g0, g1, g2 = f[i] * direction[i, 0], f[i] * direction[i, 1], f[i] * direction[i, 2]
        if virtual[i]:
            fx, fy, fz = fx + g0, fy + g1, fz + g2
            continue
        n0, n1, n2 = normal[i, 0], normal[i, 1], normal[i, 2]
        dn = n0 * g0 + n1 * g1 + n2 * g2
        v0, v1, v2 = dn * n0, dn * n1, dn * n2
        p0, p1, p2 = g0 - v0, g1 - v1, g2 - v2
        ver = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        par = math.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
        if ver == 0.0:
            maxslip = 1000.0
        elif par / ver > maxslip:
            maxslip = par / ver
        fx, fy, fz = fx + v0, fy + v1, fz + v2
        l0, l1, l2 = point[i, 0] - center[0], point[i, 1] - center[1], point[i, 2] - center[2]
        tx += (g1 * l2 - g2 * l1) / 100.0
        ty += (g2 * l0 - g0 * l2) / 100.0
        tz += (g0 * l1 - g1 * l0) / 100.0
    slip = maxslip if maxslip > 1.0 else 0.0
    force = math.sqrt(fx * fx + fy * fy + fz * fz)
    torque = math.sqrt(tx * tx + ty * ty + tz * tz)
    return (force + torque) / m + slip_cost * slip


@nb.njit(cache=True)
def hill_climb(point, normal, direction, virtual, center, slip_cost, seed):
    """The simulator's force search (`ContactList.searchNewton`) on one contact list."""
    np.random.seed(seed)
    m = point.shape[0]
    f = 1.0 + np.random.random(m)
    cost = simulator_cost(f, point, normal, direction, virtual, center, slip_cost)
    k = 0
    while k < NEWTON_MAX_IT and cost > NEWTON_ZERO:
        g = int(np.random.random() * m)
        pert = (0.1 + np.random.random()) * PERT_RATE
        if np.random.random() < 0.5:
            pert = -pert
        if f[g] + pert <= MIN_FTOR:
            continue  # not counted, as there
        f[g] += pert
        new = simulator_cost(f, point, normal, direction, virtual, center, slip_cost)
        if new > cost:
            f[g] -= pert * (1.0 + np.random.random() * 0.5)
            if f[g] < MIN_FTOR:
                f[g] = MIN_FTOR
            cost = simulator_cost(f, point, normal, direction, virtual, center, slip_cost)
        else:
            cost = new
        k += 1
    return cost


def our_costs(setup: Path, per_tilt: dict[float, int], seed: int, overrides=None):
    """`compare.py`'s trials (the same plans), per contact attempt: its contact count, the
    palm, the exact cost and the hill-climbed one (inf below two contacts or with the
    object's centre behind the palm), and the cost function at the exact solve's forces."""
    from ilgm.config import load_config
    from ilgm.trial import EvaluationParams

    config = load_config(setup, overrides, override_source="--set")
    slip_cost = float(EvaluationParams.from_config(config).slip_cost)
    cols: dict[str, list] = {k: [] for k in ("tilt", "n", "palm", "exact", "climbed", "check")}
    for i, (cond, ev, _) in enumerate(our_trials(setup, per_tilt, seed, overrides)):
        if not ev.trial.via_reached or ev.trial.outcome != "contact":
            continue
        ks = ev.contacts
        exact = climbed = check = math.inf
        if len(ks) >= 2 and not ev.trial.behind_palm:
            arrays = (
                np.array([k.point for k in ks]),
                np.array([k.normal for k in ks]),
                np.array([k.direction for k in ks]),
                np.array([k.virtual for k in ks]),
                np.asarray(cond.scene.center, dtype=float),
                slip_cost,
            )
            exact = float(ev.error.value)
            check = simulator_cost(np.asarray(ev.error.forces, float), *arrays)
            climbed = hill_climb(*arrays, seed * 1_000_003 + i)
        palm = any(k.virtual for k in ks)
        for key, v in (("tilt", float(cond.tilt)), ("n", len(ks)), ("palm", palm),
                       ("exact", exact), ("climbed", climbed), ("check", check)):  # fmt: skip
            cols[key].append(v)
    return {k: np.array(v) for k, v in cols.items()}


def statistics(sim: dict, ours: dict, cost: str) -> list[dict]:
    """compare.py's rows that depend on the force search, with `cost` ("exact" or "climbed")
    as our score."""
    sc = sim["contact"]
    positive = ours[cost] < COST_THRESHOLD
    out = [
        compare_shares(
            "positive first scoring (of contact attempts)",
            (int(sim["positive"][sc].sum()), int(sc.sum())),
            (int(positive.sum()), positive.size),
        )
    ]
    for tilt in TILTS:
        a = sim["positive"][sc & (sim["tilt"] == tilt)]
        b = positive[ours["tilt"] == tilt]
        out.append(compare_shares(f"positive first scoring, tilt {tilt:g}",
                                  (int(a.sum()), a.size), (int(b.sum()), b.size)))  # fmt: skip
    sp = sim["positive"] & sc
    out.append(compare_distributions("contacts of a successful grasp (palm included)",
                                     sim["n_contacts"][sp], ours["n"][positive]))  # fmt: skip
    out.append(compare_distributions("finger contacts of a successful grasp",
                                     sim["finger_contacts"][sp],
                                     ours["n"][positive] - ours["palm"][positive]))  # fmt: skip
    a, b = sim["palm"][sp], ours["palm"][positive]
    out.append(compare_shares("palm as a virtual finger (of successful grasps)",
                              (int(a.sum()), a.size), (int(b.sum()), b.size)))  # fmt: skip
    a = sim["cost"][sc & np.isfinite(sim["cost"])]
    b = ours[cost][np.isfinite(ours[cost])]
    out.append(compare_distributions("finite cost (contact attempts, two contacts or more, "
                                     "object centre before the palm)", a, b))  # fmt: skip
    out.append(compare_shares("finite costs below costThreshold 0.75",
                              (int((a < COST_THRESHOLD).sum()), a.size),
                              (int((b < COST_THRESHOLD).sum()), b.size)))  # fmt: skip
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--setup", type=Path, default=HERE / "setup.res")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], metavar="TAG=VALUE")
    ap.add_argument("--tag", default="")
    args = ap.parse_args()
    overrides = parse_sets(args.set)
    sim = simulator_rows()
    per_tilt = {t: int(np.sum(sim["tilt"] == t)) for t in TILTS}
    ours = our_costs(args.setup, per_tilt, args.seed, overrides)
    ok = np.isfinite(ours["exact"]) & np.isfinite(ours["climbed"])
    odd = int((np.isfinite(ours["exact"]) & ~np.isfinite(ours["climbed"])).sum())
    worst = float(np.max(np.abs(ours["check"][ok] - ours["exact"][ok]) / (1 + ours["exact"][ok])))
    flips = int(((ours["exact"] < COST_THRESHOLD) != (ours["climbed"] < COST_THRESHOLD)).sum())
    out = {
        "setup": str(args.setup.name),
        "set": overrides,
        "seed": args.seed,
        "contact_attempts": int(ours["n"].size),
        "cost_check_max_relative_difference": worst,
        "finite_exact_but_not_climbed": odd,
        "scored_differently": flips,
        "climbed_minus_exact_quartiles": [
            float(v) for v in np.percentile(ours["climbed"][ok] - ours["exact"][ok], [25, 50, 75])
        ],
        "exact": statistics(sim, ours, "exact"),
        "hill_climb": statistics(sim, ours, "climbed"),
    }
    name = f"hillclimb-{args.tag}" if args.tag else "hillclimb"
    (HERE / f"{name}.json").write_text(json.dumps(out, indent=1))
    text = (
        f"# Our contact lists scored by the simulator's hill-climb (`{args.setup.name}`)\n\n"
        f"Written by `python studies/simulator/hillclimb.py --setup {args.setup.name}"
        + "".join(f" --set {k}={v}" for k, v in overrides.items())
        + f" --seed {args.seed}`; {out['contact_attempts']} contact attempts. The cost function "
        f"at the exact solve's forces gives its E_min to {worst:.1e} (relative). Hill-climbed "
        "minus exact cost, quartiles: "
        + ", ".join(f"{v:.3g}" for v in out["climbed_minus_exact_quartiles"])
        + f"; {flips} attempts scored differently (one side of costThreshold by one search, the "
        f"other by the other); {odd} with a finite exact cost and none climbed.\n\n"
        "## Exact minimum (`forceSearch exact`)\n\n"
        + markdown(out["exact"], args.seed).split("\n", 4)[4]
        + "\n## The simulator's hill-climb\n\n"
        + markdown(out["hill_climb"], args.seed).split("\n", 4)[4]
    )
    (HERE / f"{name}.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
