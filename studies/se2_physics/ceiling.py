"""Why no random SE2 plan opposes two contacts on the cube (issue 31, item 4).

Random plans of the untrained learner in testing mode (uniform layers: every plan equally
likely, as the ceiling diagnostic draws them) for SE2a (cube on the table) and SE2b (under
it), `paper` mechanics (the `mujoco` profile's). Per trial: how it ended and on what (the
transport, the approach, a digit on the table in the enclosure, or a contact), whether the arm
or the hand hit the board, the faces the contacts touch, the best-opposed pair, what stopped
each digit, where the thumb's tip ended. Counts over --trials trials; pictures of --pictures
random contact trials of each, annotated.

    python studies/se2_physics/ceiling.py [--trials 3000] [--pictures 20] [--set K=V ...]
        [--out studies/se2_physics/results]
"""

from __future__ import annotations

import argparse
import collections
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).parent))
from anatomy import digit_ends, face_of, pair_kind, thumb_place  # noqa: E402

from ilgm.body.arm_hand import JOINT_INDEX  # noqa: E402
from ilgm.config import load_config  # noqa: E402
from ilgm.experiments.conditions import make_learner  # noqa: E402
from ilgm.motor import MotorSettings  # noqa: E402
from ilgm.physics_engine.judge import may_hold  # noqa: E402
from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested  # noqa: E402
from ilgm.trial import EvaluationParams  # noqa: E402

EXPERIMENTS = ("se2a", "se2b")
ARM = ("upper_arm", "forearm")


def phase_of(reason: str) -> str:
    if "on the way to the via point" in reason:
        return "transport"
    if "during the approach" in reason:
        return "approach"
    if "enclosure reflex" in reason and "table" in reason:
        return "enclosure"
    return "contact" if "closed" in reason else "none"


def record(k: int, plan, ev, scene) -> dict:
    tr = ev.trial
    ph = phase_of(tr.reason) if tr.outcome != "no contact" else "no contact"
    row = {
        "trial": k,
        "v": round(plan.v, 3),
        "h": [round(x, 1) for x in plan.h],
        "r": [round(x, 1) for x in plan.r],
        "ended": ph,
        "arm_hit": any(s in ARM for s in tr.collided_segments),
        "table_segments": list(tr.collided_segments),
        "contacts": [[c.segment, face_of(c.normal)] for c in tr.contacts],
    }
    if tr.contacts:
        normals = np.array([c.normal for c in tr.contacts])
        ends = digit_ends(tr.q_final, scene, tr.hand)
        row |= {
            "pair": pair_kind(normals),
            "may_hold": may_hold(normals),
            "stops": {d.digit: d.stop for d in ends},
            "thumb_tip": thumb_place(ends[-1].tip, scene),
            "thumb_rotation_deg": round(
                float(np.degrees(tr.q_final[JOINT_INDEX["thumb_rotation"]])), 1
            ),
            "thumb_flexion": round(ends[-1].flexion, 2),
        }
    return row


def run(exp: str, n: int, seed: int, overrides: dict[str, str]):
    cfg = load_config(exp, {"profile": "paper", "seed": str(seed), **overrides})
    cond = ceiling_conditions(cfg)[0]
    learner = make_learner(cfg)
    rng = np.random.default_rng([seed, 31, 4])
    params = EvaluationParams.from_config(cfg)
    settings = MotorSettings.from_config(cfg)
    rows, kept = [], []
    for k in range(n):
        plan = learner.plan(cond.affordance, rng, testing=True)
        ev, _ = trial_as_tested(cfg, plan, cond, params, settings)
        rows.append(record(k, plan, ev, cond.scene))
        if ev.trial.outcome == "contact":
            kept.append((k, plan, ev))
    return cfg, cond, rows, kept


def counts(rows: list[dict]) -> dict:
    c = collections.defaultdict(collections.Counter)
    for r in rows:
        c["ended"][r["ended"]] += 1
        c[f"ended at elevation {r['h'][1] + 0.0:.0f}"][r["ended"]] += 1
        if r["ended"] in ("transport", "approach"):
            c[f"{r['ended']}: the arm on the board"][str(r["arm_hit"])] += 1
        for seg, face in r["contacts"]:
            c[f"faces ({r['ended']})"][face] += 1
            c[f"segment on face ({r['ended']})"][f"{seg} {face}"] += 1
        if r["ended"] != "contact" or "pair" not in r:
            continue
        c["contacts a trial"][str(len(r["contacts"]))] += 1
        c["best pair"][r["pair"]] += 1
        c["necessary condition"][str(r["may_hold"])] += 1
        for d, s in r["stops"].items():
            c[f"{d} stopped by"][s] += 1
        c["thumb tip"][r["thumb_tip"]] += 1
        c["thumb rotation (deg, tens)"][f"{r['thumb_rotation_deg']:.0f}"[:-1] + "0"] += 1
    return {k: dict(v.most_common()) for k, v in c.items()}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=3000)
    ap.add_argument("--pictures", type=int, default=20)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--set", action="append", default=[], metavar="K=V")
    ap.add_argument("--out", default="studies/se2_physics/results")
    ap.add_argument("--tag", default="paper", help="names the output files")
    a = ap.parse_args()
    overrides = dict(s.split("=", 1) for s in a.set)
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    result = {"overrides": overrides, "trials": a.trials, "seed": a.seed}
    for exp in EXPERIMENTS:
        t0 = time.perf_counter()
        cfg, cond, rows, kept = run(exp, a.trials, a.seed, overrides)
        result[exp] = counts(rows) | {"wall_s": round(time.perf_counter() - t0, 1)}
        print(exp, json.dumps(result[exp], indent=1), flush=True)
        if a.pictures:
            from pictures import approach_figure, trials_figure

            pick = np.random.default_rng([a.seed, 31, 5]).permutation(len(kept))[: a.pictures]
            shown = [kept[i] for i in sorted(pick)]
            info = [rows[k] for k, _, _ in shown]
            p = trials_figure(out / f"{exp}-{a.tag}-trials.png", exp, cfg, cond, shown, info)
            print("wrote", p)
            print("wrote", approach_figure(out / f"{exp}-{a.tag}-approach.png", exp, rows))
    path = out / f"counts-{a.tag}.json"
    path.write_text(json.dumps(result, indent=1) + "\n", encoding="utf-8")
    print("wrote", path)


if __name__ == "__main__":
    main()
