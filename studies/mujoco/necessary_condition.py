"""What the physics success model's necessary condition loses (issue 23, item 3).

Question: of the random contact trials that MuJoCo holds (lifted and shaken), how many would
the cheap necessary condition (ilgm.physics.judge.may_hold: two or more contacts, two of them
opposing) have skipped? The issue asks under 1%.

Random plans of the untrained learner in testing mode (as the ceiling diagnostic draws them),
cycling through each experiment's test conditions under the `mujoco` profile; a trial counts
once it touches the object. Each is judged twice: with the condition, and simulated whatever
its contacts (`necessary=False`).

    python studies/mujoco/necessary_condition.py [--trials 2000] [--out FILE.json]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import time
from dataclasses import replace

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.motor import MotorSettings
from ilgm.physics.judge import judge, may_hold
from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested
from ilgm.reproduce.pipeline import source_digest
from ilgm.trial import EvaluationParams

EXPERIMENTS = ("se1b", "se2a", "se2b", "se3", "se4")


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=2000)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    rows = []
    t0 = time.perf_counter()
    per = a.trials // len(EXPERIMENTS)
    for exp in EXPERIMENTS:
        cfg = load_config(exp, {"profile": "mujoco", "seed": str(a.seed)})
        conds = ceiling_conditions(cfg)
        learner = make_learner(cfg)
        rng = np.random.default_rng([a.seed, 23])
        # the criterion's movement and contacts; physics judged here, both ways
        ev_params = replace(EvaluationParams.from_config(cfg), success_model="criterion")
        physics = EvaluationParams.from_config(cfg).physics
        settings = MotorSettings.from_config(cfg)
        n = draws = 0
        while n < per:
            cond = conds[draws % len(conds)]
            draws += 1
            plan = learner.plan(cond.affordance, rng, testing=True)
            ev, _ = trial_as_tested(cfg, plan, cond, ev_params, settings)
            tr = ev.trial
            if not tr.contacts or tr.table_collision:
                continue
            n += 1
            normals = np.array([k.normal for k in tr.contacts]).reshape(-1, 3)
            full = judge(tr.q_final, cond.scene, normals, physics, hand=tr.hand, necessary=False)
            rows.append(
                {
                    "experiment": exp,
                    "n_contacts": len(tr.contacts),
                    "passes": may_hold(normals),
                    "held": full.held,
                    "lifted": full.lifted,
                }
            )
        print(f"{exp}: {n} contact trials ({time.perf_counter() - t0:.0f} s)", flush=True)
    lifted = [r for r in rows if r["lifted"]]
    held = [r for r in rows if r["held"]]
    lost = [r for r in lifted if not r["passes"]]
    lost_held = [r for r in held if not r["passes"]]
    out = {
        "trials": len(rows),
        "pass_the_condition": sum(r["passes"] for r in rows),
        "lifted": len(lifted),
        "lifted_lost": len(lost),
        "held": len(held),
        "held_lost": len(lost_held),
        "by_experiment": {
            e: {
                "trials": sum(r["experiment"] == e for r in rows),
                "pass": sum(r["passes"] for r in rows if r["experiment"] == e),
                "lifted": sum(r["lifted"] for r in rows if r["experiment"] == e),
                "lifted_lost": sum(r["experiment"] == e for r in lost),
            }
            for e in EXPERIMENTS
        },
        "wall_s": round(time.perf_counter() - t0, 1),
        "source_sha256": source_digest(),
        "commit": subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True
        ).stdout.strip(),
    }
    print(json.dumps(out, indent=1))
    if a.out:
        with open(a.out, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=1)


if __name__ == "__main__":
    main()
