"""The 2002 simulator's random babbling beside the `original` profile's, on the simulator's own
set-up (issue 14: "the check that it is the simulator").

The simulator's side was measured once (driver/run.sh; its per-attempt log is
simulator_attempts.csv.gz, its summary simulator_stats.json). Ours: setup.res (the same
set-up as our resource file) trained for one trial to make a run folder, then tested with the
untrained learner (`weights="initial"`: every plan uniform over the units, as the simulator's
rotRandomness = offRandomness = 1), as many trials per dowel tilt as the simulator made. Both
sides' statistics are computed here by the same code from their per-attempt rows:

- via points missed (per via point: a fresh one per trial here, one per 25 rotations there);
- contact (the approach ended touching the object), per attempt with its via point reached;
- of the contact attempts (the simulator's first scorings): fewer than two contacts, the palm
  as a virtual finger, a positive score (the grasp passes costThreshold);
- of the successful ones: contacts (the palm included) and finger contacts (distributions),
  the palm's share;
- the finite costs of the contact attempts with two contacts or more (distribution) and their
  share below costThreshold.

A share "matches within sampling error" if the 95% interval of the difference (Newcombe) holds
0; a distribution if a two-sided Mann-Whitney test gives p >= 0.05 (medians and quartiles are
shown beside). Run from the repository root:

    python docs/results/simulator/compare.py [--seed 0]

It writes comparison.json and comparison.md beside itself.
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import math
import tempfile
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu

from ilgm import session
from ilgm.analysis.intervals import newcombe, wilson

HERE = Path(__file__).parent
TILTS = (0.0, 45.0, 90.0)
COST_THRESHOLD = 0.75


def simulator_rows() -> dict[str, np.ndarray]:
    """The simulator's attempts: via points (missed or not) and first scorings."""
    with gzip.open(HERE / "simulator_attempts.csv.gz", "rt", newline="") as f:
        rows = list(csv.DictReader(f))
    via_missed = [r for r in rows if r["kind"] == "via_missed"]
    trials = [r for r in rows if r["kind"] == "rot_trial"]
    n_via = len({r["via_id"] for r in rows})
    contc = np.array([int(r["first_contc"] or 0) for r in trials])
    palm = np.array([int(r["first_palm"] or 0) > 0 for r in trials])
    cost = np.array([float(r["first_cost"]) if r["first_cost"] else math.inf for r in trials])
    return {
        "via_points": np.array([n_via]),
        "via_missed": np.array([len(via_missed)]),
        "tilt": np.array([float(r["tilt_deg"]) for r in trials]),
        "contact": np.array([r["outcome"] == "contact" for r in trials]),
        "n_contacts": contc,
        "finger_contacts": np.array([int(r["first_finger_contacts"] or 0) for r in trials]),
        "palm": palm,
        "positive": np.array([int(r["first_positive"] or 0) == 1 for r in trials]),
        # 1e20: fewer than two contacts; 1e30: the object's centre behind the palm
        "cost": np.where(cost >= 1e19, math.inf, cost),
    }


def our_rows(per_tilt: dict[float, int], seed: int) -> dict[str, np.ndarray]:
    """Ours on setup.res: per tilt as many random plans as the simulator tried."""
    with tempfile.TemporaryDirectory() as tmp:
        run = Path(tmp) / "run"
        session.train(HERE / "setup.res", run, trials=1, seed=seed, progress=False)
        cols: dict[str, list] = {}
        for tilt in TILTS:
            name = f"babble{int(tilt)}"
            session.test(run, per_tilt[tilt], f"tilt={tilt:g}", name=name, seed=seed,
                         weights="initial")  # fmt: skip
            t = session.read_test_log(run, name).to_pydict()
            for k, v in t.items():
                cols.setdefault(k, []).extend(v)
    reached = np.array(cols["via_reached"], dtype=bool)
    segs = [s.split(";") if s else [] for s in cols["contact_segments"]]
    palm = np.array(["palm" in s for s in segs])
    n = np.array(cols["n_contacts"], dtype=int)
    e = np.array([math.inf if x is None else float(x) for x in cols["E_min"]])
    contact = np.array([o == "contact" for o in cols["outcome"]])
    return {
        "via_points": np.array([len(reached)]),
        "via_missed": np.array([int((~reached).sum())]),
        "reached": reached,
        "tilt": np.array([float(c.split("=")[1]) for c in cols["condition"]]),
        "contact": contact,
        "n_contacts": n,
        "finger_contacts": n - palm,
        "palm": palm,
        "positive": np.array(cols["success"], dtype=bool),
        "cost": np.where(n >= 2, e, math.inf),
    }


def share(k: int, n: int) -> dict:
    ci = wilson(k, n)
    return {"k": int(k), "n": int(n), "value": k / n if n else None,
            "ci95": None if ci is None else [float(ci[0]), float(ci[1])]}  # fmt: skip


def compare_shares(name: str, a: tuple[int, int], b: tuple[int, int]) -> dict:
    d = newcombe(a[0], a[1], b[0], b[1])
    return {
        "statistic": name,
        "kind": "share",
        "simulator": share(*a),
        "ours": share(*b),
        "difference_ci95": None if d is None else [float(d[0]), float(d[1])],
        "matches": None if d is None else bool(d[0] <= 0.0 <= d[1]),
    }


def quartiles(x: np.ndarray) -> list[float] | None:
    return [float(v) for v in np.percentile(x, [25, 50, 75])] if x.size else None


def compare_distributions(name: str, a: np.ndarray, b: np.ndarray) -> dict:
    p = float(mannwhitneyu(a, b).pvalue) if a.size and b.size else None
    return {
        "statistic": name,
        "kind": "distribution",
        "simulator": {"n": int(a.size), "quartiles": quartiles(a)},
        "ours": {"n": int(b.size), "quartiles": quartiles(b)},
        "mann_whitney_p": p,
        "matches": None if p is None else bool(p >= 0.05),
    }


def statistics(sim: dict, ours: dict) -> list[dict]:
    out = [
        compare_shares(
            "via points missed (per via point)",
            (int(sim["via_missed"][0]), int(sim["via_points"][0])),
            (int(ours["via_missed"][0]), int(ours["via_points"][0])),
        ),  # fmt: skip
    ]
    # per attempt with its via point reached (the simulator's rotation trials)
    ok = ours["reached"]
    o = {k: v[ok] for k, v in ours.items() if v.shape == ok.shape}
    out.append(compare_shares("contact (of attempts with the via point reached)",
                              (int(sim["contact"].sum()), sim["contact"].size),
                              (int(o["contact"].sum()), o["contact"].size)))  # fmt: skip
    sc, oc = sim["contact"], o["contact"]
    for name, key, fn in (
        ("fewer than two contacts (of contact attempts)", "n_contacts", lambda x: x < 2),
        ("palm as a virtual finger (of contact attempts)", "palm", lambda x: x),
        ("positive first scoring (of contact attempts)", "positive", lambda x: x),
    ):
        a, b = fn(sim[key][sc]), fn(o[key][oc])
        out.append(compare_shares(name, (int(a.sum()), a.size), (int(b.sum()), b.size)))
    for tilt in TILTS:
        a = sim["positive"][sc & (sim["tilt"] == tilt)]
        b = o["positive"][oc & (o["tilt"] == tilt)]
        out.append(compare_shares(f"positive first scoring, tilt {tilt:g}",
                                  (int(a.sum()), a.size), (int(b.sum()), b.size)))  # fmt: skip
    sp, op = sim["positive"] & sc, o["positive"] & oc
    out.append(compare_distributions("contacts of a successful grasp (palm included)",
                                     sim["n_contacts"][sp], o["n_contacts"][op]))  # fmt: skip
    a, b = sim["finger_contacts"][sp], o["finger_contacts"][op]
    out.append(compare_distributions("finger contacts of a successful grasp", a, b))
    a, b = sim["palm"][sp], o["palm"][op]
    out.append(compare_shares("palm as a virtual finger (of successful grasps)",
                              (int(a.sum()), a.size), (int(b.sum()), b.size)))  # fmt: skip
    a = sim["cost"][sc & np.isfinite(sim["cost"])]
    b = o["cost"][oc & np.isfinite(o["cost"])]
    out.append(compare_distributions("finite cost (contact attempts, two contacts or more)", a, b))
    out.append(compare_shares("finite costs below costThreshold 0.75",
                              (int((a < COST_THRESHOLD).sum()), a.size),
                              (int((b < COST_THRESHOLD).sum()), b.size)))  # fmt: skip
    return out


def _fmt(side: dict) -> str:
    if "quartiles" in side:
        q = side["quartiles"]
        return "-" if q is None else f"{q[1]:.3g} [{q[0]:.3g}, {q[2]:.3g}] (n {side['n']})"
    lo, hi = side["ci95"] or (math.nan, math.nan)
    return f"{side['value']:.4f} [{lo:.4f}, {hi:.4f}] ({side['k']}/{side['n']})"


def markdown(rows: list[dict], seed: int) -> str:
    lines = [
        "# The simulator's random babbling beside the `original` profile's (its own set-up)",
        "",
        f"Written by `python docs/results/simulator/compare.py --seed {seed}`. Shares with "
        "their Wilson 95% intervals; distributions as median [quartiles]. *matches*: the 95% "
        "interval of the difference (Newcombe) holds 0, or Mann-Whitney p >= 0.05.",
        "",
        "| statistic | simulator | ours (`original`) | difference 95% / p | matches |",
        "|---|---|---|---|---|",
    ]
    for r in rows:
        if r["kind"] == "share":
            d = r["difference_ci95"]
            test = "-" if d is None else f"[{d[0]:+.4f}, {d[1]:+.4f}]"
        else:
            p = r["mann_whitney_p"]
            test = "-" if p is None else f"p = {p:.3g}"
        m = {True: "yes", False: "**no**", None: "-"}[r["matches"]]
        lines.append(
            f"| {r['statistic']} | {_fmt(r['simulator'])} | {_fmt(r['ours'])} | {test} | {m} |"
        )
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    sim = simulator_rows()
    per_tilt = {t: int(np.sum(sim["tilt"] == t)) for t in TILTS}
    ours = our_rows(per_tilt, args.seed)
    rows = statistics(sim, ours)
    meta = {"seed": args.seed, "attempts_per_tilt": {f"{t:g}": n for t, n in per_tilt.items()}}
    (HERE / "comparison.json").write_text(json.dumps({**meta, "statistics": rows}, indent=1))
    (HERE / "comparison.md").write_text(markdown(rows, args.seed))
    print(markdown(rows, args.seed))


if __name__ == "__main__":
    main()
