"""The comparison at equal trial budgets: each learner, each seed, trained in chunks with a
test between chunks (the learning curve), on one experiment's environment.

A run of one learner and seed is a task (a plain function of plain arguments, so that joblib
runs tasks in parallel processes, the package's engine for independent runs); it returns a
JSON-able record: the test successes after 0, 1/K, ..., K/K of the budget, and the final
test's successful grasps (class, digits, approach direction) for the repertoire.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ilgm.baselines.learner import Baseline
from ilgm.baselines.names import ILGM_PROFILES, LEARNERS
from ilgm.gym.env import GraspEnv, make_config, trial_info
from ilgm.session.loop import blas_on_one_thread

__all__ = ["Task", "paper_budget", "run_task", "run_tasks"]


@dataclass(frozen=True)
class Task:
    """One learner and seed on an experiment. ``trials``: the training budget; tests of
    ``test_trials`` trials (conditions in turn) after each of ``checkpoints`` equal chunks."""

    experiment: str
    learner: str
    seed: int
    trials: int
    checkpoints: int = 10
    test_trials: int = 200
    profile: str = "paper"
    object_type: str | None = None

    @property
    def task_profile(self) -> str:
        """The profile of the task the learner meets: ILGM's own for the two ILGM learners."""
        return ILGM_PROFILES.get(self.learner, self.profile)


def paper_budget(experiment: str, profile: str = "paper", object_type: str | None = None) -> int:
    """The paper's MAXBABBLE for an experiment (Appendix 3, the shipped resource file)."""
    return int(make_config(experiment, profile=profile, object_type=object_type).MAXBABBLE)


def _learner(task: Task, env: GraspEnv, chunk: int) -> Baseline:
    if task.learner not in LEARNERS:
        raise ValueError(f"unknown learner {task.learner!r} (learners: {', '.join(LEARNERS)})")
    if task.learner in ("random",):
        from ilgm.baselines.random_plans import RandomPlans

        return RandomPlans(env, task.seed)
    if task.learner == "cmaes":
        from ilgm.baselines.cmaes import CMAES

        return CMAES(env, task.seed)
    if task.learner in ("ppo", "sac"):
        from ilgm.baselines.sb3 import PPOBaseline, SACBaseline

        cls = PPOBaseline if task.learner == "ppo" else SACBaseline
        return cls(env, task.seed, chunk=chunk)
    from ilgm.baselines.ilgm_learner import ILGM

    return ILGM(env, task.seed)


def _chunks(total: int, k: int) -> list[int]:
    """``total`` trials in ``k`` chunks as equal as whole numbers allow."""
    edges = [round(total * i / k) for i in range(k + 1)]
    return [b - a for a, b in zip(edges[:-1], edges[1:], strict=True)]


def _test(learner: Baseline, env: GraspEnv, n: int, rng: np.random.Generator) -> list[dict]:
    out = []
    with blas_on_one_thread():
        for i in range(n):
            c = i % env.n_conditions
            info = trial_info(env.evaluate(learner.test_plan(c, rng), c))
            info["condition"] = c
            out.append(info)
    return out


def run_task(task: Task) -> dict[str, Any]:
    """Train and test one learner and seed; the record (see the module's doc)."""
    if task.trials < 0 or task.checkpoints < 1 or task.test_trials < 1:
        raise ValueError(
            f"need trials >= 0, checkpoints >= 1 and test_trials >= 1, got {task.trials}, "
            f"{task.checkpoints}, {task.test_trials}"
        )
    t0 = time.perf_counter()
    env = GraspEnv(task.experiment, profile=task.task_profile, object_type=task.object_type)
    env.reset(seed=task.seed)
    chunks = _chunks(task.trials, task.checkpoints)
    learner = _learner(task, env, max(chunks[0], 1))
    curve = []
    tests: list[dict] = []
    for k in range(task.checkpoints + 1):
        if k:
            learner.train(chunks[k - 1])
        rng = np.random.default_rng([task.seed, 20040716, k])  # the test's own stream
        tests = _test(learner, env, task.test_trials, rng)
        curve.append([learner.trials_done, sum(t["success"] for t in tests), len(tests)])
    wins = [t for t in tests if t["success"]]
    return {
        "experiment": task.experiment,
        "object_type": task.object_type,
        "learner": task.learner,
        "profile": task.task_profile,
        "seed": task.seed,
        "trials": task.trials,
        "checkpoints": task.checkpoints,
        "test_trials": task.test_trials,
        "curve": curve,
        "final": {
            "successes": len(wins),
            "trials": len(tests),
            "classes": [t["grasp_class"] for t in wins],
            "digits": [list(t["digits"]) for t in wins],
            "approach": [[float(t["plan"][1]), float(t["plan"][2])] for t in wins],
            "conditions": [t["condition"] for t in wins],
        },
        "wall_s": time.perf_counter() - t0,
    }


def run_tasks(
    tasks: Sequence[Task],
    jobs: int = 1,
    progress: Callable[[dict[str, Any]], None] | None = None,
) -> list[dict[str, Any]]:
    """Every task, in parallel processes when ``jobs`` > 1 (joblib), in the tasks' order."""
    if jobs <= 1 or len(tasks) <= 1:
        out = []
        for t in tasks:
            out.append(run_task(t))
            if progress:
                progress(out[-1])
        return out
    from joblib import Parallel, delayed

    out = []
    parallel = Parallel(n_jobs=jobs, return_as="generator")
    for record in parallel(delayed(run_task)(t) for t in tasks):
        out.append(record)
        if progress:
            progress(record)
    return out
