"""The simulator's own plans replayed on the `original` profile, attempt by attempt (issue 14).

compare.py sets the simulator's random babbling beside ours with plans drawn afresh on each
side, so it can say that a statistic differs but not for which plans. Here every one of the
simulator's 12,021 logged attempts (simulator_attempts.csv.gz: its Hand Position unit's offset
and its Wrist Rotation unit's bank and pitch, at its bar tilt) is run as our plan on
setup.res, and the two outcomes of the same plan are set side by side: whether each scores
positive, which segments touch, where the palm ends.

Our plan takes the simulator's values as they are (its units' preferred values: the simulator
reads no population vector out); `--readout ours` takes instead our learner's value of the
same units (eq. 15's population vector, which pulls the wrist's edge units inward).

    python studies/simulator/paired.py [--setup FILE] [--set TAG=VALUE] [--readout ours]
        [--out FOLDER]

It writes paired.md and paired.json beside itself (or in FOLDER).
"""

from __future__ import annotations

import argparse
import csv
import gzip
import json
import math
from collections import Counter
from pathlib import Path

import numpy as np
from compare import HERE, palm_distances, parse_sets
from scipy.stats import binomtest, wilcoxon

# the simulator's segment names -> ours (THUMBin, THUMB: the simulator's thumb pieces that
# ours lacks, kept under their own names)
SEGMENTS = {
    "INDEX1": "index_proximal", "INDEX2": "index_distal",
    "MIDDLE1": "middle_proximal", "MIDDLE2": "middle_distal",
    "RING1": "ring_proximal", "RING2": "ring_distal",
    "PINKY1": "little_proximal", "PINKY2": "little_distal",
    "THUMB2": "thumb_proximal", "THUMB3": "thumb_distal",
    "PALM": "palm", "THUMBin": "thumb_metacarpal",
}  # fmt: skip
BANDS = ((0.0, 150.0), (150.0, 250.0), (250.0, math.inf))


def simulator_attempts() -> list[dict]:
    with gzip.open(HERE / "simulator_attempts.csv.gz", "rt", newline="") as f:
        return [r for r in csv.DictReader(f) if r["kind"] == "rot_trial"]


def _float(s: str) -> float:
    return float(s) if s else math.nan


def replay(rows: list[dict], setup: Path, overrides, readout: str):
    """Our outcome of each simulator attempt's plan: a dict per attempt."""
    from ilgm.config import load_config
    from ilgm.experiments.conditions import make_learner, training_conditions
    from ilgm.motor.plan import MotorPlan
    from ilgm.motor.settings import MotorSettings
    from ilgm.reproduce.ceiling import trial_as_tested
    from ilgm.trial import EvaluationParams

    config = load_config(setup, overrides, override_source="--set")
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    conds = {float(c.tilt): c for c in training_conditions(config)}
    learner = make_learner(config)
    # our units' values, keyed by the simulator's (preferred) values of the same unit
    H, R = learner._H, learner._R  # noqa: SLF001
    h_axes = [d.preferred_values for d in H.mesh.dimensions]
    r_axes = [d.preferred_values for d in R.mesh.dimensions]

    def unit(axes, values) -> int:
        idx = [int(np.argmin(np.abs(ax - v))) for ax, v in zip(axes, values, strict=False)]
        idx += [0] * (len(axes) - len(idx))
        return int(np.ravel_multi_index(idx, [len(ax) for ax in axes]))

    out = []
    for r in rows:
        cond = conds[float(r["tilt_deg"])]
        h = (float(r["off_mer_deg"]), float(r["off_par_deg"]), float(r["off_rad"]))
        rot = (float(r["bank_deg"]), float(r["tilt_cmd_deg"]), 0.0)
        if readout == "ours":
            hv = H.value(unit(h_axes, h[:2]))
            rv = R.value(unit(r_axes, rot[:2]))
            h = (float(hv[0]), float(hv[1]), float(hv[2]))
            rot = (float(rv[0]), float(rv[1]), float(rv[2]))
        ev, success = trial_as_tested(config, MotorPlan(0.5, h, rot), cond, params, settings)
        n = len(ev.contacts)
        side, dist = palm_distances(cond, ev)
        out.append({
            "positive": bool(success),
            "n": n,
            "segments": sorted({"palm" if k.virtual else k.segment for k in ev.contacts}),
            "palm_side": side,
            "palm_distance": dist,
            "cost": float(ev.error.value) if n >= 2 and not ev.trial.behind_palm else math.inf,
            "stopped_by": ",".join(ev.trial.collided_segments),
            "force_term": float(ev.error.force),
            "torque_term": float(ev.error.torque),
            "slip_term": float(ev.error.slip),
            "palm_center": ";".join(f"{x:.2f}" for x in ev.trial.palm_center),
            "palm_normal": ";".join(f"{x:.4f}" for x in ev.trial.palm_normal),
            "q_final": ";".join(f"{x:.4f}" for x in ev.trial.q_final),
        })  # fmt: skip
    return out


def band_of(d: float) -> str:
    for lo, hi in BANDS:
        if lo <= d < hi:
            return f"[{lo:g}, {hi:g})" if np.isfinite(hi) else f">= {lo:g}"
    return "behind the palm"


def summarise(rows: list[dict], ours: list[dict]) -> dict:
    sim_pos = np.array([r["first_positive"] == "1" for r in rows])
    our_pos = np.array([o["positive"] for o in ours])
    both, sim_only = int((sim_pos & our_pos).sum()), int((sim_pos & ~our_pos).sum())
    our_only, neither = int((~sim_pos & our_pos).sum()), int((~sim_pos & ~our_pos).sum())
    discordant = sim_only + our_only
    mcnemar = binomtest(sim_only, discordant).pvalue if discordant else 1.0
    s = {"attempts": len(rows), "positive": {"both": both, "simulator only": sim_only,
         "ours only": our_only, "neither": neither, "mcnemar_p": float(mcnemar)}}  # fmt: skip
    # segments touching, same plans
    sim_sets = [{SEGMENTS.get(x, x) for x in r["first_contacts"].split(";") if x} for r in rows]
    our_sets = [set(o["segments"]) for o in ours]
    names = sorted({x for st in sim_sets + our_sets for x in st})
    seg = {}
    for name in names:
        a = np.array([name in st for st in sim_sets])
        b = np.array([name in st for st in our_sets])
        seg[name] = {"simulator": int(a.sum()), "ours": int(b.sum()), "both": int((a & b).sum())}
    s["segments"] = seg
    jac = [len(a & b) / len(a | b) for a, b in zip(sim_sets, our_sets, strict=True) if a | b]
    s["segment_set_jaccard_median"] = float(np.median(jac))
    s["same_segment_set"] = int(sum(a == b for a, b in zip(sim_sets, our_sets, strict=True)))
    # contacts and the palm's place, paired
    sim_n = np.array([int(r["first_contc"] or 0) for r in rows])
    our_n = np.array([o["n"] for o in ours])
    s["contacts"] = {"simulator_median": float(np.median(sim_n)),
                     "ours_median": float(np.median(our_n)),
                     "ours_minus_simulator_quartiles":
                         [float(v) for v in np.percentile(our_n - sim_n, [25, 50, 75])],
                     "same": int((sim_n == our_n).sum())}  # fmt: skip
    for key in ("palm_side", "palm_distance"):
        a = np.array([_float(r[f"first_{key.replace('palm_distance', 'palm_dist')}"])
                      for r in rows])  # fmt: skip
        if key == "palm_distance":
            a = np.where(a < 0, math.nan, a)
        b = np.array([o[key] for o in ours])
        ok = np.isfinite(a) & np.isfinite(b)
        d = b[ok] - a[ok]
        q = [float(v) for v in np.percentile(d, [25, 50, 75])]
        s[key] = {"pairs": int(ok.sum()),
                  "ours_minus_simulator_quartiles": q,
                  "within_10": float(np.mean(np.abs(d) <= 10)),
                  "wilcoxon_p": float(wilcoxon(d).pvalue) if d.any() else 1.0,
                  "correlation": float(np.corrcoef(a[ok], b[ok])[0, 1])}  # fmt: skip
    # the positive share by the simulator's palm band, same plans
    sim_band = [band_of(_float(r["first_palm_dist"])) if _float(r["first_palm_dist"]) >= 0
                else "behind the palm" for r in rows]  # fmt: skip
    our_band = [band_of(o["palm_distance"]) if np.isfinite(o["palm_distance"])
                else "behind the palm" for o in ours]  # fmt: skip
    pairs = sorted(Counter(zip(sim_band, our_band, strict=True)).items())
    s["band_crosstab"] = {f"{a} | {b}": n for (a, b), n in pairs}
    s["positive_by_simulator_band"] = {}
    for band in sorted(set(sim_band)):
        m = np.array([x == band for x in sim_band])
        s["positive_by_simulator_band"][band] = {"attempts": int(m.sum()),
                                                  "simulator": int(sim_pos[m].sum()),
                                                  "ours": int(our_pos[m].sum())}  # fmt: skip
    # the positive share by each plan value, same plans
    s["positive_by_plan_value"] = {}
    for col in ("tilt_deg", "off_mer_deg", "off_par_deg", "bank_deg", "tilt_cmd_deg"):
        vals = sorted({float(r[col]) for r in rows})
        col_v = np.array([float(r[col]) for r in rows])
        s["positive_by_plan_value"][col] = {
            f"{v:g}": [int(sim_pos[col_v == v].sum()), int(our_pos[col_v == v].sum()),
                       int((col_v == v).sum())] for v in vals}  # fmt: skip
    s["stopped_by"] = {
        "simulator": Counter(r["reach2_collision_segment"] for r in rows).most_common(8),
        "ours": Counter(o["stopped_by"] for o in ours).most_common(8),
    }
    return s


def markdown(s: dict, command: str) -> str:
    p = s["positive"]
    lines = [
        "# The simulator's plans replayed on the `original` profile, attempt by attempt",
        "",
        f"Written by `{command}`: each of the simulator's {s['attempts']:,} logged attempts run "
        "with the same plan (Hand Position offset, wrist bank and pitch, bar tilt) on setup.res.",
        "",
        "## Positive first scoring, the same plans",
        "",
        "| | ours positive | ours not |",
        "|---|---|---|",
        f"| simulator positive | {p['both']} | {p['simulator only']} |",
        f"| simulator not | {p['ours only']} | {p['neither']} |",
        "",
        f"McNemar (exact) p = {p['mcnemar_p']:.3g}.",
        "",
        "## Segments touching at the first scoring, the same plans",
        "",
        f"Same segment set in {s['same_segment_set']} of {s['attempts']} attempts; median "
        f"Jaccard overlap {s['segment_set_jaccard_median']:.2f}. Contacts per attempt: median "
        f"{s['contacts']['simulator_median']:g} there, {s['contacts']['ours_median']:g} here; "
        f"the same count in {s['contacts']['same']}.",
        "",
        "| segment | simulator | ours | both |",
        "|---|---|---|---|",
    ]
    for name, c in sorted(s["segments"].items(), key=lambda kv: -kv[1]["simulator"]):
        lines.append(f"| {name} | {c['simulator']} | {c['ours']} | {c['both']} |")
    lines += ["", "## Where the palm ends, the same plans", "",
              "| quantity | pairs | ours - simulator, quartiles | within 10 | correlation |",
              "|---|---|---|---|---|"]  # fmt: skip
    for key, label in (("palm_side", "object centre in front of the palm plane"),
                       ("palm_distance", "the simulator's palm distance")):  # fmt: skip
        d = s[key]
        q = d["ours_minus_simulator_quartiles"]
        lines.append(f"| {label} | {d['pairs']} | {q[1]:+.1f} [{q[0]:+.1f}, {q[2]:+.1f}] | "
                     f"{d['within_10']:.2f} | {d['correlation']:.2f} |")  # fmt: skip
    lines += ["", "The palm band of each attempt there | here (counts):", "",
              "| simulator band \\| ours | attempts |", "|---|---|"]  # fmt: skip
    lines += [f"| {k} | {n} |" for k, n in s["band_crosstab"].items()]
    lines += ["", "Positives by the simulator's palm band (the same attempts):", "",
              "| simulator band | attempts | simulator positive | ours positive |",
              "|---|---|---|---|"]  # fmt: skip
    for band, c in s["positive_by_simulator_band"].items():
        lines.append(f"| {band} | {c['attempts']} | {c['simulator']} | {c['ours']} |")
    lines += ["", "## Positives by plan value (simulator / ours / attempts)", ""]
    for col, d in s["positive_by_plan_value"].items():
        lines.append(f"- {col}: " + "; ".join(f"{v}: {a}/{b}/{n}" for v, (a, b, n) in d.items()))
    lines += ["", "## What stopped the approach", "",
              f"- simulator (REACH2's colliding segment): {s['stopped_by']['simulator']}",
              f"- ours (the trial's collided segments): {s['stopped_by']['ours']}"]  # fmt: skip
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--setup", type=Path, default=HERE / "setup.res")
    ap.add_argument("--set", action="append", default=[], metavar="TAG=VALUE")
    ap.add_argument("--readout", choices=("simulator", "ours"), default="simulator")
    ap.add_argument("--out", type=Path, default=HERE)
    ap.add_argument("--attempts", type=Path, help="also write our per-attempt rows (.csv.gz)")
    args = ap.parse_args()
    rows = simulator_attempts()
    ours = replay(rows, args.setup, parse_sets(args.set), args.readout)
    s = summarise(rows, ours)
    args.out.mkdir(parents=True, exist_ok=True)
    if args.attempts:
        args.attempts.parent.mkdir(parents=True, exist_ok=True)
        with gzip.open(args.attempts, "wt", newline="") as f:
            w = csv.DictWriter(f, fieldnames=list(ours[0]))
            w.writeheader()
            w.writerows({**o, "segments": ";".join(o["segments"])} for o in ours)
    command = "python studies/simulator/paired.py" + "".join(f" --set {w}" for w in args.set)
    if args.readout != "simulator":
        command += f" --readout {args.readout}"
    (args.out / "paired.json").write_text(json.dumps(s, indent=1))
    text = markdown(s, command)
    (args.out / "paired.md").write_text(text)
    print(text)


if __name__ == "__main__":
    main()
