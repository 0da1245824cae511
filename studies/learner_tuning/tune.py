"""Tuning the `mujoco` profile's learner (issue 31, item 3) on seeds 100 and above and on
validation locations of our own, never the paper's 100 test locations nor seeds 0-9 (D19).

Each VARIANT ("name:TAG=VALUE,TAG=VALUE", or "name:" for the profile as it is) trains SE4
under `--profile mujoco` (plus the overrides) at the paper's budget, then tests it in testing
mode at VALIDATION: 100 points drawn uniformly on the grid's patch (PAR and MER in -45..45,
numpy's default_rng(31)), K = 3 trials each; the score is the validation success x 100 (the
same scale as SE4's "of 100"). One JSON line a (variant, seed) to OUT (appended), with the
training time, its success and the test's.

    python studies/learner_tuning/tune.py OUT.jsonl --seeds 100,101,102 --jobs 2 VARIANT ...
"""

import json
import sys
import tempfile
import time

import numpy as np
from joblib import Parallel, delayed

K = 3
VALIDATION = [
    (float(p), float(m)) for p, m in np.random.default_rng(31).uniform(-45, 45, size=(100, 2))
]


def one(variant: str, seed: int) -> dict:
    from ilgm import session
    from ilgm.experiments.conditions import off_grid_conditions
    from ilgm.session.loop import TestLoop

    name, _, spec = variant.partition(":")
    ov = {"profile": "mujoco"}
    for kv in filter(None, spec.split(",")):
        k, v = kv.split("=")
        ov[k] = v
    with tempfile.TemporaryDirectory() as d:
        t0 = time.process_time()
        w0 = time.time()
        session.train("se4", d + "/run", seed=seed, overrides=ov, progress=False)
        train_cpu = time.process_time() - t0
        run = session.load_run(d + "/run")
        conds = off_grid_conditions(run.config, VALIDATION)
        loop = TestLoop(
            run.config, run.learner, [(-1, c) for c in conds], K * len(conds), 5000 + seed
        )
        ok = np.zeros(len(conds))
        for _ in range(loop.total):
            i = loop.trial % len(conds)
            ok[i] += loop.step().evaluation.success
        log = run.log.column("success").to_pylist()
    return dict(
        variant=name,
        overrides=ov,
        seed=seed,
        score=float(100 * ok.sum() / (K * len(conds))),
        locations_any=int((ok > 0).sum()),
        train_cpu_s=round(train_cpu, 1),
        wall_s=round(time.time() - w0, 1),
        train_success=float(np.mean(log)),
        last_2000_success=float(np.mean(log[-2000:])),
    )


if __name__ == "__main__":
    args = sys.argv[1:]
    out = args.pop(0)
    seeds, jobs = (100, 101, 102), 2
    if "--seeds" in args:
        i = args.index("--seeds")
        seeds = tuple(int(s) for s in args[i + 1].split(","))
        del args[i : i + 2]
    if "--jobs" in args:
        i = args.index("--jobs")
        jobs = int(args[i + 1])
        del args[i : i + 2]
    todo = [(v, s) for v in args for s in seeds]
    for r in Parallel(n_jobs=jobs, return_as="generator_unordered")(delayed(one)(*x) for x in todo):
        print(json.dumps(r), flush=True)
        with open(out, "a") as f:
            f.write(json.dumps(r) + "\n")
