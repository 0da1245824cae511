"""Which physics verdict should the `mujoco` profile train and test with (issue 29)?

SE1b (the sphere), SE3b and SE4 trained at the paper's budgets under the `mujoco` profile with
physicsTest lift (the lift test) and six (the six-direction grip test), seeds 100-102 (the
tuning seeds, D19), each tested 1000 trials at its training conditions. Both verdicts are in
every test log whatever the switch says; for each run: the test success by its own switch,
the share of its test trials that lifted, that gripped, and of the lifted ones the share that
are grips.

    python studies/physics_test/choose.py OUT.json [--jobs 2]
"""

import json
import sys
import tempfile

import numpy as np
from joblib import Parallel, delayed

EXPERIMENTS = ("se1b", "se3b", "se4")
SEEDS = (100, 101, 102)
TESTS = ("lift", "six")


def one(exp: str, seed: int, test: str) -> dict:
    from ilgm.session.api import load_run, train
    from ilgm.session.api import test as run_test

    with tempfile.TemporaryDirectory() as d:
        run = f"{d}/run"
        train(
            exp,
            run,
            seed=seed,
            overrides={"profile": "mujoco", "physicsTest": test},
            progress=False,
        )
        run_test(run, 1000, name="t")
        log = {
            k: np.array(v, dtype=object) for k, v in load_run(run).test_log("t").to_pydict().items()
        }
    lifted = np.array([bool(x) for x in log["lifted"]])
    grip = np.array([bool(x) for x in log["grip"]])
    return dict(
        experiment=exp,
        seed=seed,
        test=test,
        success=float(np.mean([bool(x) for x in log["success"]])),
        lifted=float(lifted.mean()),
        grip=float(grip.mean()),
        grips_of_lifted=float(grip[lifted].mean()) if lifted.any() else None,
        simulated=int(sum(x is not None for x in log["slip_mm"])),
    )


if __name__ == "__main__":
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 2
    todo = [(e, s, t) for e in EXPERIMENTS for s in SEEDS for t in TESTS]
    rows = Parallel(n_jobs=jobs, verbose=10)(delayed(one)(*x) for x in todo)
    json.dump(rows, open(sys.argv[1], "w"), indent=1)
    for e in EXPERIMENTS:
        for t in TESTS:
            rs = [r for r in rows if r["experiment"] == e and r["test"] == t]
            m = {
                k: np.mean([r[k] for r in rs if r[k] is not None])
                for k in ("success", "lifted", "grip", "grips_of_lifted")
            }
            print(f"{e} physicsTest={t}: " + ", ".join(f"{k} {v:.3f}" for k, v in m.items()))
