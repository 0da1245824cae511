"""Speed of the learner's hot path: plan + learn per second for the paper's layer sizes.

Run: ``python -m ilgm.learn.bench [--n N] [--repeat K]``. The reported figure is the best of
K runs of N trials (each trial: a full plan, then learn), one process, one thread.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from .affordance import existence, location_code, tilt_code
from .learner import Learner

# Appendix 3 layer sizes: (A, H shape, R shape or None, MAXROTATE, randomness).
CASES: dict[
    str, tuple[np.ndarray, tuple[int, int, int], tuple[int, int, int] | None, int | None]
] = {
    "SE1a": (existence(), (10, 10, 10), None, None),
    "SE1b": (existence(), (6, 6, 1), (11, 11, 6), 55),
    "SE2": (existence(), (7, 7, 1), (9, 9, 1), 7),
    "SE3b": (tilt_code(45.0), (5, 5, 5), (12, 7, 1), 25),
    "SE4": (location_code(0.0, 0.0, (-45, 45), (-45, 45)), (10, 10, 1), (10, 7, 5), 30),
}


def make_learner(case: str, randomness: float = 1.0) -> tuple[Learner, np.ndarray]:
    """A learner with the layer sizes of ``case`` and that case's affordance vector."""
    a, h_shape, r_shape, max_rotate = CASES[case]
    learner = Learner(
        n_affordance=a.size,
        hand_position_shape=h_shape,
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=r_shape,
        randomness=randomness,
        max_rotate=max_rotate,
    )
    return learner, a


def trials_per_second(case: str, n: int = 20000, repeat: int = 3, seed: int = 0) -> float:
    """Best-of-``repeat`` rate of full plan + learn trials for ``case``."""
    best = float("inf")
    for k in range(repeat):
        learner, a = make_learner(case, randomness=0.5)
        rng = np.random.default_rng(seed + k)
        rewards = np.where(rng.random(n) < 0.2, 0.8, -0.05)
        t0 = time.perf_counter()
        for i in range(n):
            learner.plan(a, rng)
            learner.learn(rewards[i])
        best = min(best, time.perf_counter() - t0)
    return n / best


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--n", type=int, default=20000, help="trials per run")
    parser.add_argument("--repeat", type=int, default=3, help="runs; the best is reported")
    parser.add_argument("cases", nargs="*", default=list(CASES))
    args = parser.parse_args(argv)
    for case in args.cases:
        learner, _ = make_learner(case)
        sizes = f"V={learner.virtual_finger.size} H={learner.hand_position.size}"
        sizes += f" R={learner.wrist_rotation.size if learner.has_wrist_rotation else 'N/A'}"
        sizes += f" A={learner.n_affordance}"
        rate = trials_per_second(case, args.n, args.repeat)
        print(f"{case:5s} {sizes:28s} {rate:10.0f} plan+learn/s ({1e6 / rate:.1f} us each)")


if __name__ == "__main__":
    main()
