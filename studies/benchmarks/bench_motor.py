"""Median wall time of one plan execution (MG steps 1-7), one core, over random plans.

NUMBA_NUM_THREADS=1 python studies/benchmarks/bench_motor.py [--plans 300]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np

from ilgm.motor import MotorPlan, execute
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table

SCENES = {
    "sphere": Scene(Sphere(132.0, (0.0, -376.0, 284.0))),
    "cube on table": Scene(Cube(66.0, (0.0, -376.0, 284.0)), Table(top=-376.0 - 33.0)),
    "dowel 45": Scene(Cylinder(100.0, 700.0, (0.0, -376.0, 284.0), 45.0)),
}


def random_plan(rng: np.random.Generator) -> MotorPlan:
    return MotorPlan(
        float(rng.uniform(0, 1)),
        (float(rng.uniform(-180, 180)), float(rng.uniform(-90, 90)), float(rng.uniform(200, 600))),
        (float(rng.uniform(-180, 80)), float(rng.uniform(-90, 90)), float(rng.uniform(-20, 80))),
    )


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--plans", type=int, default=300)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    print(f"{'scene':<16} {'median ms':>10} {'p90 ms':>8} {'trials/s':>9}")
    for name, scene in SCENES.items():
        execute(random_plan(rng), scene)  # warm-up (numba cache load)
        times = []
        for _ in range(args.plans):
            plan = random_plan(rng)
            t0 = time.perf_counter()
            execute(plan, scene, reach_target="INDEX1")
            times.append(time.perf_counter() - t0)
        med = statistics.median(times) * 1e3
        p90 = float(np.percentile(times, 90)) * 1e3
        print(f"{name:<16} {med:>10.2f} {p90:>8.2f} {1e3 / med:>9.0f}")


if __name__ == "__main__":
    main()
