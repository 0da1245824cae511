"""What `session.loop.condition_trial` (the issue 13 merge's wrapper, through which the
training and test loops now call `run_trial`) costs a trial: (1) the same plan and condition
run by a direct `run_trial` call and through the wrapper, alternated, best of 7 rounds of
2,000 calls (process CPU time); (2) the bare cost of such a wrapper's extra Python call, with a
no-op in place of the trial (timeit, best of 5 x 200,000). Usage:
python studies/benchmarks/benchmarks_condition_trial.py"""

import time
import timeit

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner, training_conditions
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.session.loop import condition_trial, make_streams
from ilgm.trial import EvaluationParams, run_trial


def compare(scene: str) -> None:
    cfg = load_config(scene)
    cond = training_conditions(cfg)[0]
    p = make_learner(cfg).plan(cond.affordance, make_streams(0, ("test",))["test"])
    plan = MotorPlan(p.v, p.h, p.r)
    params, settings = EvaluationParams.from_config(cfg), MotorSettings.from_config(cfg)

    def direct():
        return run_trial(
            plan,
            cond.scene,
            reach_target=cfg.Reach2Target,
            auto_palm=bool(cfg.autoPalm),
            params=params,
            settings=settings,
            start_arm_deg=cond.start_arm_deg,
        )

    def wrapped():
        return condition_trial(plan, cond, cfg, params, settings)

    best = {"direct": np.inf, "wrapped": np.inf}
    for _ in range(7):
        for name, f in (("direct", direct), ("wrapped", wrapped)):
            t = time.process_time()
            for _ in range(2000):
                f()
            best[name] = min(best[name], (time.process_time() - t) / 2000 * 1e6)
    print(scene, {k: round(v, 1) for k, v in best.items()}, "us a trial")


for name in ("se2a", "se4"):
    compare(name)


def noop(a, b, *, reach_target, auto_palm, params, settings, start_arm_deg):
    return a


class _C:
    Reach2Target, autoPalm, scene, start_arm_deg = "MIDDLE0", True, None, None


c = _C()


def wrap(plan, cond, config, params, settings):
    return noop(
        plan,
        cond.scene,
        reach_target=config.Reach2Target,
        auto_palm=bool(config.autoPalm),
        params=params,
        settings=settings,
        start_arm_deg=cond.start_arm_deg,
    )


def bare_direct():
    return noop(
        1,
        c.scene,
        reach_target=c.Reach2Target,
        auto_palm=bool(c.autoPalm),
        params=2,
        settings=3,
        start_arm_deg=c.start_arm_deg,
    )


def bare_wrapped():
    return wrap(1, c, c, 2, 3)


d = min(timeit.repeat(bare_direct, number=200_000, repeat=5)) / 200_000 * 1e9
w = min(timeit.repeat(bare_wrapped, number=200_000, repeat=5)) / 200_000 * 1e9
print(f"the call alone: direct {d:.0f} ns, through a wrapper {w:.0f} ns (+{w - d:.0f} ns)")
