"""`ilgm bench`: how fast a learning trial runs, and what it costs to get there.

    ilgm bench [--trials N] [--scenes se1b,se2a] [--no-compile] [--no-physics] [--json]

For each experiment's scene: learning trials per second on one core after warm-up, a trial
being what the session does (TrainingLoop.step): plan generation from the learner
(plan_reach / plan_rotation), the trial (`ilgm.trial.run_trial`: the compiled movement with
the contact list and the virtual palm, the compiled grasp error, the reward), the learning
update; grasp-error evaluations per second for 2, 6 and 16 contacts; the one-time compile
time (the first trial in a fresh process, with an empty numba cache and with a warm one); peak
memory; and, with MuJoCo installed, a physics row: SE4 under the `mujoco` profile (the
success from the lift test, issue 23), its trials per second and the milliseconds of one lift
test. One core: one process, BLAS on one thread.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from typing import TYPE_CHECKING

from ilgm import bounds
from ilgm.argtypes import positive_int

if TYPE_CHECKING:
    import numpy as np

__all__ = [
    "SCENES",
    "add_subparser",
    "bench_physics",
    "bench_scene",
    "bench_stability",
    "compile_times",
    "main",
    "run_bench",
]

# Each experiment's scene: the config it loads (se1b: the sphere; se3: the dowel, affordance on).
SCENES: dict[str, str] = {
    "se1a": "se1a",
    "se1b": "se1b",
    "se2a": "se2a",
    "se2b": "se2b",
    "se3": "se3b",
    "se4": "se4",
}
# The paper's experiments (ilgm.config.SUBEXPERIMENTS) and the scene each one's trials look
# like, for the estimate of the whole paper's training time.
PAPER = {
    "se1a_front": "se1a",
    "se1a_left": "se1a",
    "se1b": "se1b",
    "se2a": "se2a",
    "se2b": "se2b",
    "se3a": "se3",
    "se3b": "se3",
    "se4": "se4",
}


class _Loop:
    """TrainingLoop.step's algorithm without its records: condition, reach and attempt
    counters, plan_reach / plan_rotation, the trial, learn."""

    def __init__(self, config, run_trial):
        from ilgm.experiments.conditions import make_learner, training_conditions
        from ilgm.session.loop import make_streams
        from ilgm.trial import EvaluationParams

        self.conditions = training_conditions(config)
        self.learner = make_learner(config)
        self.rngs = make_streams(config.seed)
        self.max_reach = config.max_reach
        self.max_rotate = config.max_rotate
        self.params = EvaluationParams.from_config(config)
        from ilgm.motor import MotorSettings

        self.settings = MotorSettings.from_config(config)
        self.has_r = self.learner.has_wrist_rotation
        self.reach_target = config.Reach2Target
        self.auto_palm = bool(config.autoPalm)
        self.run_trial = run_trial
        self.condition = -1
        self.reach = 0
        self.attempt = 0

    def step(self):
        from ilgm.motor import MotorPlan

        rng = self.rngs["learner"]
        if self.condition < 0 or (self.attempt >= self.max_rotate and self.reach >= self.max_reach):
            self.condition = int(self.rngs["conditions"].integers(len(self.conditions)))
            self.reach = 0
            self.attempt = self.max_rotate
        cond = self.conditions[self.condition]
        if self.attempt >= self.max_rotate:
            self.reach += 1
            self.attempt = 0
            if self.has_r:
                self.learner.plan_reach(cond.affordance, rng)
        if self.has_r:
            plan = self.learner.plan_rotation(rng)
        else:
            plan = self.learner.plan_reach(cond.affordance, rng)
        ev = self.run_trial(
            MotorPlan(plan.v, plan.h, plan.r),
            cond.scene,
            reach_target=self.reach_target,
            auto_palm=self.auto_palm,
            params=self.params,
            settings=self.settings,
            start_arm_deg=cond.start_arm_deg,
        )
        self.learner.learn(ev.reward)
        self.attempt += 1
        return ev


def bench_scene(name: str, trials: int = 3000) -> dict:
    """Figures for one experiment's scene (see the module docstring)."""
    from threadpoolctl import threadpool_limits

    from ilgm.config import load_config
    from ilgm.trial import run_trial

    n = bounds.count(trials, "trials")  # a rate of no trials is no rate
    config = load_config(SCENES.get(name, name))
    out: dict = {"config": SCENES.get(name, name)}
    with threadpool_limits(limits=1):
        # Warm-up: compile or load the kernels, fill the caches (a session of its own).
        warm = _Loop(config, run_trial)
        for _ in range(50):
            warm.step()
        loop = _Loop(config, run_trial)
        t1 = time.perf_counter()
        for _ in range(n):
            loop.step()
        t_n = time.perf_counter() - t1
    out["trials"] = n
    out["trials_per_s"] = n / t_n
    out["us_per_trial"] = 1e6 * t_n / n
    return out


PHYSICS_SCENE = "se4"  # the scene where the most trials reach the physics (SE4's locations)


def bench_physics(trials: int = 2000) -> dict:
    """The learning trial under the `mujoco` profile (successModel physics, issue 23) in SE4's
    scene, on one core after warm-up: trials per second, and the milliseconds of one lift
    test (the trials that pass the necessary condition) with the share that reach it."""
    from threadpoolctl import threadpool_limits

    import ilgm.physics_engine.lift as lift
    from ilgm.config import load_config
    from ilgm.physics_engine.judge import forget_verdicts
    from ilgm.trial import run_trial

    config = load_config(PHYSICS_SCENE, {"profile": "mujoco"})
    test = lift.lift_test
    spent = [0.0, 0]

    def timed(*args, **kwargs):
        t = time.perf_counter()
        try:
            return test(*args, **kwargs)
        finally:
            spent[0] += time.perf_counter() - t
            spent[1] += 1

    out: dict = {"config": f"{PHYSICS_SCENE}, profile mujoco"}
    with threadpool_limits(limits=1):
        warm = _Loop(config, run_trial)
        for _ in range(100):
            warm.step()
        loop = _Loop(config, run_trial)
        n = max(1, int(trials))
        lift.lift_test = timed  # judge imports it when called: the timer sees every test
        forget_verdicts()  # the physics itself is timed, not judge's memory of the warm-up
        try:
            t1 = time.perf_counter()
            for _ in range(n):
                loop.step()
            t_n = time.perf_counter() - t1
        finally:
            lift.lift_test = test
    out["trials"] = n
    out["trials_per_s"] = n / t_n
    out["us_per_trial"] = 1e6 * t_n / n
    out["lift_tests"] = spent[1]
    out["ms_per_lift_test"] = 1e3 * spent[0] / spent[1] if spent[1] else None
    out["se4_training_s"] = 10_000 * t_n / n  # SE4's budget at this rate
    return out


def _contact_set(m: int, rng: np.random.Generator, radius: float = 100.0):
    """Random realistic contacts (as benchmarks/bench_stability.py): points on a sphere with
    a cap left free, inward normals tilted up to 20 degrees, pushes up to 40 from them."""
    import numpy as np  # here, not at the top: the CLI builds its parser without numpy

    def tilt(v, max_deg):
        out = np.empty_like(v)
        for i, a in enumerate(v):
            axis = np.cross(a, rng.normal(size=3))
            axis /= np.linalg.norm(axis)
            th = np.deg2rad(rng.uniform(0.0, max_deg))
            out[i] = a * np.cos(th) + np.cross(axis, a) * np.sin(th)
        return out / np.linalg.norm(out, axis=1, keepdims=True)

    pts = rng.normal(size=(m, 3))
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    pts[:, 2] = np.minimum(pts[:, 2], 0.5)
    pts /= np.linalg.norm(pts, axis=1, keepdims=True)
    normals = tilt(-pts, 20.0)
    return (np.ascontiguousarray(pts * radius), normals, tilt(normals, 40.0), np.zeros(3))


def bench_stability(sizes=(2, 6, 16), sets: int = 300, repeat: int = 3) -> dict:
    """Grasp-error evaluations per second (the compiled kernel a trial calls), best of
    `repeat` passes over `sets` random contact sets of each size."""
    import numpy as np

    from ilgm.stability import grasp_error_kernel as _grasp_error

    rng = np.random.default_rng(0)
    out = {}
    for m in sizes:
        data = [_contact_set(m, rng) for _ in range(sets)]
        for d in data[:5]:
            _grasp_error(*d, 0.5, 0.1, 1.0, 100.0)
        best = math.inf
        for _ in range(repeat):
            t0 = time.perf_counter()
            for d in data:
                _grasp_error(*d, 0.5, 0.1, 1.0, 100.0)
            best = min(best, time.perf_counter() - t0)
        out[str(m)] = sets / best
    return out


_FIRST_TRIAL = """
import time
t0 = time.perf_counter()
from ilgm.bench import _Loop
from ilgm.config import load_config
from ilgm.trial import run_trial
t1 = time.perf_counter()
loop = _Loop(load_config("se2a"), run_trial)
for _ in range(3):
    loop.step()
print(t1 - t0, time.perf_counter() - t1)
"""


def compile_times() -> dict:
    """The time to the first trials in a fresh process (import, then three learning trials of
    SE2a) with an empty numba cache (every kernel compiles) and again with that cache warm."""
    out = {}
    with tempfile.TemporaryDirectory(prefix="ilgm-bench-cache-") as cache:
        env = dict(os.environ, NUMBA_CACHE_DIR=cache, OPENBLAS_NUM_THREADS="1")
        for key in ("cold", "warm"):
            t0 = time.perf_counter()
            res = subprocess.run(
                [sys.executable, "-c", _FIRST_TRIAL],
                env=env,
                capture_output=True,
                text=True,
                check=False,
            )
            wall = time.perf_counter() - t0
            if res.returncode != 0:
                out[f"{key}_error"] = res.stderr.strip().splitlines()[-1:]
                continue
            imp, first = (float(x) for x in res.stdout.split())
            out[f"{key}_s"] = wall
            out[f"{key}_first_trials_s"] = first
            out[f"{key}_import_s"] = imp
    out["child_peak_rss_mib"] = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024.0
    return out


def _paper_estimate(scenes: dict) -> dict | None:
    """Training time of the paper's experiments (MAXBABBLE each) at the measured rates, on
    one core and spread over two."""
    from ilgm.config import load_config

    total = 0.0
    trials = 0
    for sub, scene in PAPER.items():
        if scene not in scenes:
            return None
        n = int(load_config(sub).MAXBABBLE)
        trials += n
        total += n / scenes[scene]["trials_per_s"]
    return {"trials": trials, "one_core_s": total, "two_cores_s": total / 2.0}


def run_bench(scenes=None, trials: int = 3000, compile: bool = True, physics: bool = True) -> dict:
    """Every figure of `ilgm bench` as a dict (what --json prints). ``physics``: the
    physics row too, when MuJoCo is installed."""
    names = list(SCENES) if scenes is None else list(scenes)
    bounds.count(trials, "trials")  # here, before the compile measurement's minutes
    result: dict = {
        "machine": {
            "python": platform.python_version(),
            "cpu": platform.processor() or platform.machine(),
            "cores": os.cpu_count(),
            "load_before": list(os.getloadavg()),
        },
        "scenes": {},
    }
    for name in names:
        result["scenes"][name] = bench_scene(name, trials)
    if physics:
        try:
            import mujoco  # noqa: F401
        except ImportError:
            result["physics"] = {"skipped": "MuJoCo is not installed (pip install 'ilgm[physics]')"}
        else:
            ph = result["physics"] = bench_physics(max(1, trials // 2))
            # the lift test's cost in kinematic trials of the same scene (issue 29)
            kin = result["scenes"].get(PHYSICS_SCENE) or bench_scene(PHYSICS_SCENE, trials)
            if ph["ms_per_lift_test"] is not None:
                ph["kinematic_us_per_trial"] = kin["us_per_trial"]
                ph["lift_test_over_trial"] = 1e3 * ph["ms_per_lift_test"] / kin["us_per_trial"]
    result["stability_evals_per_s"] = bench_stability()
    est = _paper_estimate(result["scenes"])
    if est is not None:
        result["paper"] = est
    # this process's peak (the kernels loaded, every scene run)
    result["peak_rss_mib"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    if compile:
        result["compile"] = compile_times()
    result["machine"]["load_after"] = list(os.getloadavg())
    return result


def _print(result: dict) -> None:
    m = result["machine"]
    print(
        f"ilgm bench: Python {m['python']}, {m['cores']} cores, load "
        f"{m['load_before'][0]:.2f} before, {m['load_after'][0]:.2f} after"
    )
    print(f"{'scene':6s} {'trials/s':>9s} {'us/trial':>9s}")
    for name, s in result["scenes"].items():
        print(f"{name:6s} {s['trials_per_s']:9.0f} {s['us_per_trial']:9.1f}")
    ph = result.get("physics")
    if ph and "skipped" in ph:
        print(f"physics: skipped ({ph['skipped']})")
    elif ph:
        lift_ms = ph["ms_per_lift_test"]
        lift_text = "none reached the lift test" if lift_ms is None else (
            f"{ph['lift_tests']} of {ph['trials']} reached the lift test (with the six "
            f"directions), {lift_ms:.1f} ms each, {ph['lift_test_over_trial']:.0f} x a "
            f"kinematic {PHYSICS_SCENE} trial ({ph['kinematic_us_per_trial']:.0f} us)"
        )  # fmt: skip
        print(
            f"physics ({ph['config']}): {ph['trials_per_s']:.0f} trials/s, "
            f"{ph['us_per_trial']:.0f} us/trial; {lift_text}; SE4's 10,000 training trials "
            f"{ph['se4_training_s']:.0f} s on one core"
        )
    st = result["stability_evals_per_s"]
    print("grasp error evaluations/s: " + ", ".join(f"{k} contacts {v:.0f}" for k, v in st.items()))
    if "paper" in result:
        p = result["paper"]
        print(
            f"the paper's {p['trials']} training trials: {p['one_core_s']:.0f} s on one core, "
            f"{p['two_cores_s']:.0f} s on two"
        )
    if "compile" in result:
        c = result["compile"]
        if "cold_s" in c and "warm_s" in c:
            print(
                f"first trials in a fresh process: {c['cold_s']:.1f} s with an empty numba "
                f"cache, {c['warm_s']:.1f} s with a warm one"
            )
        else:
            print(f"compile time: failed ({c})")
    peak = f"peak memory: {result['peak_rss_mib']:.0f} MiB"
    if "compile" in result:
        peak += f" ({result['compile']['child_peak_rss_mib']:.0f} MiB compiling every kernel)"
    print(peak)


def _cmd_bench(args: argparse.Namespace) -> int:
    scenes = None
    if args.scenes:
        scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
        bad = [s for s in scenes if s not in SCENES]
        if bad:
            print(
                f"ilgm bench: unknown scene(s) {', '.join(bad)}; choose from {', '.join(SCENES)}",
                file=sys.stderr,
            )
            return 2
    result = run_bench(scenes, args.trials, not args.no_compile, not args.no_physics)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        _print(result)
    return 0


def add_subparser(subparsers) -> argparse.ArgumentParser:
    """Register `ilgm bench` on the CLI's subparsers."""
    b = subparsers.add_parser(
        "bench",
        help="measure trials per second, compile time, memory",
        description=__doc__.split("\n\n")[2].strip(),
    )
    b.add_argument(
        "--trials",
        type=positive_int,
        default=3000,
        metavar="N",
        help="timed learning trials per scene (default 3000)",
    )
    b.add_argument("--scenes", metavar="LIST", help=f"a subset of {','.join(SCENES)} (default all)")
    b.add_argument(
        "--no-compile",
        action="store_true",
        help="skip the compile-time measurement (two fresh processes)",
    )
    b.add_argument(
        "--no-physics",
        action="store_true",
        help="skip the physics row (SE4 under the mujoco profile: trials/s, ms a lift test)",
    )
    b.add_argument("--json", action="store_true", help="print the figures as JSON")
    b.set_defaults(func=_cmd_bench)
    return b


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="ilgm bench")
    sub = p.add_subparsers(dest="command", required=True)
    add_subparser(sub)
    args = p.parse_args(["bench", *(sys.argv[1:] if argv is None else argv)])
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
