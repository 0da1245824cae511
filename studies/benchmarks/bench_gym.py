"""Trials per second through the Gymnasium environments (issue 13): the trial alone
(``GraspEnv.evaluate``), one ``gymnasium.make`` environment (reset + step, with Gymnasium's
wrappers), Gymnasium's ``SyncVectorEnv`` over GraspEnv copies and ``GraspVectorEnv`` (the
registered vector entry point). Random actions, the same for every form; best of --rounds.

    python studies/benchmarks/bench_gym.py [--experiments se2a,se4] [--trials 4000] [--envs 16]
"""

from __future__ import annotations

import argparse
import json
import time

import gymnasium
import numpy as np

from ilgm.gym import ENV_IDS, GraspEnv


def _rate(fn, trials: int, rounds: int) -> float:
    best = 0.0
    for _ in range(rounds):
        t0 = time.perf_counter()
        fn()
        best = max(best, trials / (time.perf_counter() - t0))
    return best


def bench(experiment: str, trials: int, envs: int, rounds: int) -> dict[str, float]:
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1, 1, (trials, 7)).astype(np.float32)
    env = GraspEnv(experiment)
    made = gymnasium.make(ENV_IDS[experiment])
    vec = gymnasium.make_vec(ENV_IDS[experiment], envs, vectorization_mode="vector_entry_point")
    sync = gymnasium.vector.SyncVectorEnv(
        [lambda: GraspEnv(experiment) for _ in range(envs)],
        autoreset_mode=gymnasium.vector.AutoresetMode.SAME_STEP,
    )
    batches = actions[: trials - trials % envs].reshape(-1, envs, 7)

    def trial_alone():
        for i, a in enumerate(actions):
            env.evaluate(env.plan(a), i % env.n_conditions)

    def single():
        made.reset(seed=0)
        for a in actions:
            made.step(a)
            made.reset()

    def vector(v):
        def go():
            v.reset(seed=0)
            for b in batches:
                v.step(b)

        return go

    trial_alone()  # loads the compiled kernels
    n_vec = len(batches) * envs
    return {
        "trial alone": _rate(trial_alone, trials, rounds),
        "gymnasium.make env": _rate(single, trials, rounds),
        f"SyncVectorEnv x{envs}": _rate(vector(sync), n_vec, rounds),
        f"GraspVectorEnv x{envs}": _rate(vector(vec), n_vec, rounds),
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--experiments", default="se2a,se4")
    p.add_argument("--trials", type=int, default=4000)
    p.add_argument("--envs", type=int, default=16)
    p.add_argument("--rounds", type=int, default=3)
    a = p.parse_args()
    out = {e: bench(e, a.trials, a.envs, a.rounds) for e in a.experiments.split(",")}
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
