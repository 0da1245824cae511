"""The 2002 simulator's random babbling beside the `original` profile's, on the simulator's own
set-up (issue 14: "the check that it is the simulator").

The simulator's side was measured once (driver/run.sh; its per-attempt log is
simulator_attempts.csv.gz, its summary simulator_stats.json). Ours: setup.res (the same
set-up as our resource file), the untrained learner's plans (every plan uniform over the
units, as the simulator's rotRandomness = offRandomness = 1), as many trials per dowel tilt as
the simulator made, each run and scored as a test scores it. Both
sides' statistics are computed here by the same code from their per-attempt rows:

- via points missed (per via point: a fresh one per trial here, one per 25 rotations there);
- contact (the approach ended touching the object), per attempt with its via point reached;
- of the contact attempts (the simulator's first scorings): fewer than two contacts, the palm
  as a virtual finger, a positive score (the grasp passes costThreshold);
- of the successful ones: contacts (the palm included) and finger contacts (distributions),
  the palm's share;
- the palm's place in a successful grasp: how far the object's centre lies in front of the
  palm plane, and the simulator's palm distance (palm centre to the nearer crossing of the
  line through the object's centre along the palm normal); by bands of that distance, the
  share of contact attempts and their positive share;
- the finite costs of the contact attempts with two contacts or more and the object's centre
  before the palm (the simulator's cost is 1e30 otherwise) (distribution) and their share
  below costThreshold.

A share "matches within sampling error" if the 95% interval of the difference (Newcombe) holds
0; a distribution if a two-sided Mann-Whitney test gives p >= 0.05 (medians and quartiles are
shown beside). Run from the repository root:

    python studies/simulator/compare.py [--seed 0] [--setup FILE] [--set TAG=VALUE]
        [--out FOLDER]

It writes comparison.json and comparison.md beside itself (or in FOLDER).
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import math
from pathlib import Path

import numpy as np
from scipy.stats import mannwhitneyu

from ilgm.analysis.intervals import newcombe, wilson

HERE = Path(__file__).parent
TILTS = (0.0, 45.0, 90.0)
COST_THRESHOLD = 0.75
# bands of the simulator's palm distance (palm centre to the object, palmThreshold 150)
PALM_BANDS = ((0.0, 75.0), (75.0, 150.0), (150.0, 250.0), (250.0, math.inf))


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
    side = np.array([float(r["first_palm_side"]) if r["first_palm_side"] else math.nan
                     for r in trials])  # fmt: skip
    pdist = np.array([float(r["first_palm_dist"]) if r["first_palm_dist"] else math.nan
                      for r in trials])  # fmt: skip
    return {
        "palm_side": side,
        "palm_distance": np.where(pdist < 0, math.nan, pdist),  # -1: behind the palm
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


def our_trials(setup: Path, per_tilt: dict[float, int], seed: int, overrides=None):
    """Ours on a set-up: per tilt as many random plans as the simulator tried (the untrained
    learner: every plan uniform), each trial run and scored as a test scores it. Yields
    (condition, evaluation, success); the evaluation's contacts are the scored ones."""
    from ilgm.config import load_config
    from ilgm.experiments.conditions import make_learner, training_conditions
    from ilgm.motor.settings import MotorSettings
    from ilgm.reproduce.ceiling import trial_as_tested
    from ilgm.trial import EvaluationParams

    config = load_config(setup, overrides, override_source="--set")
    learner = make_learner(config)
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    for i, cond in enumerate(training_conditions(config)):
        rng = np.random.default_rng((seed, i))  # a stream per tilt
        for _ in range(per_tilt[float(cond.tilt)]):
            plan = learner.plan(cond.affordance, rng, testing=True)
            ev, success = trial_as_tested(config, plan, cond, params, settings)
            yield cond, ev, success


def our_rows(per_tilt: dict[float, int], seed: int, setup: Path = HERE / "setup.res",
             overrides=None):  # fmt: skip
    """Ours on setup.res (and `overrides`, tag -> value): the statistics' per-attempt
    columns."""
    cols: dict[str, list] = {k: [] for k in ("reached", "tilt", "contact", "n", "palm",
                                              "positive", "cost", "side", "dist")}  # fmt: skip
    for cond, ev, success in our_trials(setup, per_tilt, seed, overrides):
        tilt, n = float(cond.tilt), len(ev.contacts)
        # as the simulator's: no cost below two contacts, none (1e30) with the object's
        # centre behind the palm
        finite = n >= 2 and not ev.trial.behind_palm
        for k, v in (("reached", ev.trial.via_reached), ("tilt", tilt),
                     ("contact", ev.trial.outcome == "contact"), ("n", n),
                     ("palm", any(k.virtual or k.segment == "palm" for k in ev.contacts)),
                     ("positive", success),
                     ("cost", float(ev.error.value) if finite else math.inf),
                     *zip(("side", "dist"), palm_distances(cond, ev), strict=True)):  # fmt: skip
            cols[k].append(v)
    c = {k: np.array(v) for k, v in cols.items()}
    reached = c["reached"].astype(bool)
    return {
        "via_points": np.array([reached.size]),
        "via_missed": np.array([int((~reached).sum())]),
        "reached": reached,
        "tilt": c["tilt"],
        "contact": c["contact"].astype(bool),
        "n_contacts": c["n"],
        "finger_contacts": c["n"] - c["palm"],
        "palm": c["palm"].astype(bool),
        "positive": c["positive"].astype(bool),
        "cost": c["cost"],
        "palm_side": c["side"],
        "palm_distance": c["dist"],
    }


def palm_distances(cond, ev) -> tuple[float, float]:
    """The palm's place as the simulator's log records it: how far the object's centre lies
    in front of the palm plane, and (for a centre in front) the distance from the palm centre
    to the nearer crossing of the line through the object's centre along the palm normal
    (`Hand.java`'s palm test, as `palmDistance throughCentre` measures it; nan behind the
    palm)."""
    from ilgm.motor.contacts import CONTACT, virtual_palm

    c = np.asarray(cond.scene.center, dtype=float)
    pc = np.asarray(ev.trial.palm_center, dtype=float)
    n = np.asarray(ev.trial.palm_normal, dtype=float)
    side = float((c - pc) @ (n / np.linalg.norm(n)))
    if side <= 0:
        return side, math.nan
    solid = cond.scene.object.solid().geometry()[0]
    # no threshold and no finger contacts: the distance alone
    return side, float(virtual_palm(solid, np.zeros(0, CONTACT), pc, n, np.inf, False, True)[3])


def parse_sets(sets: list[str]) -> dict[str, str]:
    """--set TAG=VALUE words as an override mapping."""
    out = {}
    for word in sets:
        tag, eq, value = word.partition("=")
        if not eq or not tag:
            raise SystemExit(f"--set takes TAG=VALUE, got {word!r}")
        out[tag] = value
    return out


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
    for name, key in (("object centre in front of the palm plane", "palm_side"),
                      ("palm centre to the object (the simulator's palm distance)",
                       "palm_distance")):  # fmt: skip
        a, b = sim[key][sp], o[key][op]
        out.append(compare_distributions(f"{name}, successful grasps",
                                         a[np.isfinite(a)], b[np.isfinite(b)]))  # fmt: skip
    # the positive share by where the palm is (the simulator's palm distance, in bands)
    for lo, hi in PALM_BANDS:
        ia = sc & (sim["palm_distance"] >= lo) & (sim["palm_distance"] < hi)
        ib = oc & (o["palm_distance"] >= lo) & (o["palm_distance"] < hi)
        band = f"[{lo:g}, {hi:g})" if np.isfinite(hi) else f">= {lo:g}"
        out.append(compare_shares(f"contact attempts with the palm distance {band}",
                                  (int(ia.sum()), int(sc.sum())),
                                  (int(ib.sum()), int(oc.sum()))))  # fmt: skip
        out.append(compare_shares(f"positive first scoring, palm distance {band}",
                                  (int(sim["positive"][ia].sum()), int(ia.sum())),
                                  (int(o["positive"][ib].sum()), int(ib.sum()))))  # fmt: skip
    a = sim["cost"][sc & np.isfinite(sim["cost"])]
    b = o["cost"][oc & np.isfinite(o["cost"])]
    out.append(compare_distributions("finite cost (contact attempts, two contacts or more, "
                                     "the object's centre before the palm)", a, b))  # fmt: skip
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


def markdown(rows: list[dict], seed: int, sets: list[str] = ()) -> str:
    command = f"python studies/simulator/compare.py --seed {seed}"
    command += "".join(f" --set {word}" for word in sets)
    lines = [
        "# The simulator's random babbling beside the `original` profile's (its own set-up)",
        "",
        f"Written by `{command}`. Shares with "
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
    ap.add_argument("--setup", type=Path, default=HERE / "setup.res")
    ap.add_argument("--set", action="append", default=[], metavar="TAG=VALUE",
                    help="a tag of the set-up changed (repeatable)")  # fmt: skip
    ap.add_argument("--out", type=Path, default=HERE, help="folder for comparison.json/.md")
    args = ap.parse_args()
    overrides = parse_sets(args.set)
    sim = simulator_rows()
    per_tilt = {t: int(np.sum(sim["tilt"] == t)) for t in TILTS}
    ours = our_rows(per_tilt, args.seed, args.setup, overrides)
    rows = statistics(sim, ours)
    meta = {"seed": args.seed, "attempts_per_tilt": {f"{t:g}": n for t, n in per_tilt.items()}}
    meta["setup"] = args.setup.name
    meta["set"] = overrides
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "comparison.json").write_text(json.dumps({**meta, "statistics": rows}, indent=1))
    text = markdown(rows, args.seed, args.set)
    (args.out / "comparison.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
