"""Every plan of SE2's layers (10 V x 49 H x 81 R units = 39,690 plans), executed once: how
many put two opposing contacts on the cube (the necessary condition), per Reach2Target point
and mechanics switch (issue 31, item 4). The ceiling over the whole plan space, not a sample.

    python studies/se2_physics/grid.py [--set K=V ...] [--targets INDEX2,INDEX1,...]
        [--out studies/se2_physics/results/grid-TAG.json] [--tag TAG]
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
from anatomy import pair_kind  # noqa: E402

from ilgm.config import load_config  # noqa: E402
from ilgm.experiments.conditions import make_learner  # noqa: E402
from ilgm.motor import MotorSettings  # noqa: E402
from ilgm.motor.plan import MotorPlan  # noqa: E402
from ilgm.physics_engine.judge import judge, may_hold  # noqa: E402
from ilgm.reproduce.ceiling import ceiling_conditions  # noqa: E402
from ilgm.session.loop import condition_trial  # noqa: E402
from ilgm.trial import EvaluationParams  # noqa: E402


def plans(learner):
    """Every (v, h, r) the layers' units decode to (eq. 15: a unit's population vector)."""
    V, H, R = learner._V, learner._H, learner._R
    for i in range(V.size):
        for j in range(H.size):
            for k in range(R.size):
                yield (
                    (i, j, k),
                    MotorPlan(float(V.value(i)[0]), tuple(H.value(j)), tuple(R.value(k))),
                )


def grid(exp: str, overrides: dict[str, str]) -> dict:
    cfg = load_config(exp, {"profile": "paper", **overrides})
    cond = ceiling_conditions(cfg)[0]
    learner = make_learner(cfg)
    params = EvaluationParams.from_config(cfg)
    settings = MotorSettings.from_config(cfg)
    physics = EvaluationParams.from_config(load_config(exp, {"profile": "mujoco", **overrides}))
    physics = physics.physics
    c = collections.Counter()
    passing, held = [], []
    for idx, plan in plans(learner):
        tr = condition_trial(plan, cond, cfg, params, settings).trial
        c[tr.outcome] += 1
        if tr.outcome != "contact":
            continue
        normals = np.array([x.normal for x in tr.contacts]).reshape(-1, 3)
        c[pair_kind(normals)] += 1
        if may_hold(normals):
            passing.append(idx)
            verdict = judge(tr.q_final, cond.scene, normals, physics, hand=tr.hand)
            c["held (the hold)"] += verdict.held
            c["lifted (the mujoco profile's success)"] += verdict.lifted
            if verdict.lifted:
                held.append(idx)
    return {"counts": dict(c), "pass": len(passing), "passing_plans": passing, "lifted": held}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--set", action="append", default=[], metavar="K=V")
    ap.add_argument("--targets", default="INDEX2")
    ap.add_argument("--tag", default="paper")
    ap.add_argument("--out", default="studies/se2_physics/results")
    a = ap.parse_args()
    base = dict(s.split("=", 1) for s in a.set)
    out = {"overrides": base}
    for target in a.targets.split(","):
        for exp in ("se2a", "se2b"):
            t0 = time.perf_counter()
            r = grid(exp, base | {"Reach2Target": target})
            r["wall_s"] = round(time.perf_counter() - t0, 1)
            out[f"{exp} {target}"] = r
            print(exp, target, r["counts"], f"{r['wall_s']} s", flush=True)
    path = Path(a.out) / f"grid-{a.tag}.json"
    path.write_text(json.dumps(out, indent=1) + "\n", encoding="utf-8")
    print("wrote", path)


if __name__ == "__main__":
    main()
