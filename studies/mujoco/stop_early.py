"""Does stopping the lift test early change its verdict? (issue 23, item 3)

The physics success model stops the settling once everything is at rest and the hold, lift
and shake as soon as the object has slipped past the limit. This replays random contact
trials that pass the necessary condition (the `mujoco` profile's SE4 and SE1b conditions)
through the test both ways and counts the verdicts that differ, with the time each took.

    python studies/mujoco/stop_early.py [--trials 300]
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.motor import MotorSettings
from ilgm.physics.judge import may_hold, out_of_the_object
from ilgm.physics.lift import lift_test
from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested
from ilgm.trial import EvaluationParams


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=300)
    a = ap.parse_args()
    out = {"trials": 0, "differ": 0, "lifted_full": 0, "lifted_early": 0, "s_full": 0.0}
    out["s_early"] = 0.0
    for exp in ("se4", "se1b"):
        cfg = load_config(exp, {"profile": "mujoco", "successModel": "criterion"})
        conds = ceiling_conditions(cfg)
        learner = make_learner(cfg)
        rng = np.random.default_rng(2)
        params = EvaluationParams.from_config(cfg)
        physics = params.physics
        settings = MotorSettings.from_config(cfg)
        n = draws = 0
        while n < a.trials // 2:
            cond = conds[draws % len(conds)]
            draws += 1
            ev, _ = trial_as_tested(cfg, learner.plan(cond.affordance, rng, testing=True), cond,
                                    params, settings)  # fmt: skip
            tr = ev.trial
            normals = np.array([k.normal for k in tr.contacts]).reshape(-1, 3)
            if tr.table_collision or not may_hold(normals):
                continue
            n += 1
            q, _, _ = out_of_the_object(tr.q_final, cond.scene, physics, tr.hand)
            verdict = {}
            for early in (False, True):
                t = time.perf_counter()
                r = lift_test(q, cond.scene, physics, lift=True, hand=tr.hand, arm_holds=False,
                              stop_early=early)  # fmt: skip
                out["s_early" if early else "s_full"] += time.perf_counter() - t
                verdict[early] = (r.held and r.opposed, bool(r.lifted and r.opposed))
            out["trials"] += 1
            out["differ"] += verdict[False] != verdict[True]
            out["lifted_full"] += verdict[False][1]
            out["lifted_early"] += verdict[True][1]
    out["ms_full"] = round(1000 * out.pop("s_full") / out["trials"], 1)
    out["ms_early"] = round(1000 * out.pop("s_early") / out["trials"], 1)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
