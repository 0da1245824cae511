"""The compiled trial against the reference on random plans, one core, after warm-up.

    OPENBLAS_NUM_THREADS=1 python benchmarks/bench_fast.py [--plans 2000] [--reference 200]

Median and mean wall time of one `ilgm.motor.fast.execute_fast` and one
`ilgm.trial_fast.run_trial_fast` per scene (the scenes and plans of bench_motor.py), the
reference's `execute` and `run_trial` on the first plans of the same list, and the work the
compiled trial does per plan (ilgm.motor.fast.trial_stats).
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from bench_motor import SCENES, random_plan

from ilgm.motor import execute
from ilgm.motor.fast import execute_fast, trial_stats
from ilgm.trial import EvaluationParams, run_trial
from ilgm.trial_fast import run_trial_fast

PARAMS = EvaluationParams()


def _times(fn, plans, scene) -> list[float]:
    out = []
    for plan in plans:
        t0 = time.perf_counter()
        fn(plan, scene, reach_target="INDEX1")
        out.append(time.perf_counter() - t0)
    return out


def _eval(fn):
    return lambda plan, scene, reach_target: fn(
        plan, scene, reach_target=reach_target, params=PARAMS
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--plans", type=int, default=2000)
    ap.add_argument("--reference", type=int, default=200)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print(
        f"{'scene':<14} {'what':<16} {'median us':>10} {'mean us':>9} {'ref mean us':>12} "
        f"{'ratio':>6}  per plan: checks, queries, sdf"
    )
    for name, scene in SCENES.items():
        plans = [random_plan(rng) for _ in range(args.plans)]
        for label, fast, ref in (
            ("execute", execute_fast, execute),
            ("trial + eval", _eval(run_trial_fast), _eval(run_trial)),
        ):
            for p in plans[:20]:  # warm-up: load the kernels, fill the caches
                fast(p, scene, reach_target="INDEX1")
            trial_stats(reset=True)
            tf = _times(fast, plans, scene)
            st = trial_stats(reset=True)
            tr = _times(ref, plans[: args.reference], scene) if args.reference else [np.nan]
            mean_ref = statistics.fmean(tr) * 1e6
            mean_fast = statistics.fmean(tf[: len(tr)]) * 1e6
            n = max(1, st["trials"])
            work = (
                f"{(st['full_checks'] + st['subtree_checks']) / n:.0f}, "
                f"{st['capsule_queries'] / n:.0f}, {st['sdf_calls'] / n:.0f}"
            )
            print(
                f"{name:<14} {label:<16} {statistics.median(tf) * 1e6:>10.1f} "
                f"{statistics.fmean(tf) * 1e6:>9.1f} {mean_ref:>12.0f} "
                f"{mean_ref / mean_fast:>6.1f}  {work}"
            )


if __name__ == "__main__":
    main()
