"""Executing runs: one training and its tests per worker process (joblib), each writing its own
run folder, plus, per test, the per-trial quantities the logs do not keep (``extras``): the
final wrist position and bank, and the hand-dowel orientation difference over the reach.

The extras are computed from the executed trial while the test runs (a callback), so nothing is
executed twice; they are saved beside the run folders (``extras/<run>/<test>.npz``) so that the
report can be rebuilt from a finished reproduction without running anything.
"""

from __future__ import annotations

import signal
import time
import traceback
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ilgm import session
from ilgm.analysis.orientation import (
    is_constant,
    mismatch_score,
    orientation_difference_curve,
    sample_curve,
)
from ilgm.body.arm_hand import WRIST_JOINT
from ilgm.body.kinematics import forward_kinematics
from ilgm.experiments.conditions import location_label, off_grid_conditions
from ilgm.reproduce.specs import RunSpec, TestSpec
from ilgm.session import Callback
from ilgm.signals import Stopped, in_worker

__all__ = [
    "CURVE_T",
    "SCORE_T",
    "ExtrasCollector",
    "RunOutcome",
    "execute_run",
    "location_label",
    "off_grid_conditions",
    "run_all",
]

CURVE_T = np.linspace(0.0, 1.0, 101)  # normalised reach time at which curves are kept
SCORE_T = (0.0, 0.5, 1.0)  # Fig. 9b's three points of the reach


class ExtrasCollector(Callback):
    """Per test trial: the wrist's final position (joint wrist_bank's origin) and bank angle,
    the palm centre, the least d . N over the contacts (push direction . inward normal), and
    for a dowel the orientation difference curve (sampled at CURVE_T), its
    class (constant or not, on the full curve) and Lockman's score at SCORE_T."""

    def __init__(self) -> None:
        self.rows: list[dict[str, np.ndarray | float | bool]] = []

    def on_trial(self, record) -> None:
        ev = record.evaluation
        tr = ev.trial
        _, pos = forward_kinematics(tr.q_final)
        # The least d . N over the contacts: below 0 a contact's push direction points out of
        # the object (it could only pull), which eq. 1's sum f (d . N) N still balances.
        dn = [float(np.dot(c.direction, c.normal)) for c in ev.contacts]
        row: dict = {
            "wrist_pos": np.asarray(pos[WRIST_JOINT], dtype=float),
            "wrist_bank_deg": float(np.degrees(tr.q_final[WRIST_JOINT])),
            "palm_center": np.asarray(tr.palm_center, dtype=float),
            "min_dn": min(dn) if dn else float("nan"),
        }
        tilt = record.condition.tilt
        if tilt is not None:
            t, diff = orientation_difference_curve(tr, float(tilt))
            row["curve"] = sample_curve(t, diff, CURVE_T)
            row["constant"] = is_constant(diff)
            row["score"] = mismatch_score(sample_curve(t, diff, SCORE_T)).astype(float)
        else:
            row["curve"] = np.full(CURVE_T.shape, np.nan)
            row["constant"] = False
            row["score"] = np.full(len(SCORE_T), np.nan)
        self.rows.append(row)

    def arrays(self) -> dict[str, np.ndarray]:
        keys = (
            "wrist_pos",
            "wrist_bank_deg",
            "palm_center",
            "min_dn",
            "curve",
            "constant",
            "score",
        )
        if not self.rows:
            return {
                "wrist_pos": np.zeros((0, 3)),
                "wrist_bank_deg": np.zeros(0),
                "min_dn": np.zeros(0),
                "palm_center": np.zeros((0, 3)),
                "curve": np.zeros((0, CURVE_T.size)),
                "constant": np.zeros(0, dtype=bool),
                "score": np.zeros((0, len(SCORE_T))),
            }
        return {k: np.array([r[k] for r in self.rows]) for k in keys}

    def save(self, path: Path) -> Path:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_name(path.name + ".tmp.npz")
        np.savez(tmp, **self.arrays())
        tmp.replace(path)
        return path


@dataclass(frozen=True)
class RunOutcome:
    """What a worker reports back: small, picklable."""

    spec: RunSpec
    run_dir: Path
    ok: bool
    train_s: float
    test_s: float
    trials: int
    train_success: float
    error: str | None = None

    @property
    def wall_s(self) -> float:
        return self.train_s + self.test_s


def _test_conditions(spec: RunSpec, test: TestSpec, run_dir: Path):
    if test.points is not None:
        from ilgm.experiments.conditions import conditions_at

        return conditions_at(session.load_run(run_dir).config, list(test.points))
    if test.locations is not None:
        return off_grid_conditions(session.load_run(run_dir).config, test.locations)
    return None if test.conditions is None else list(test.conditions)


def _stop_if_interrupted(interrupted: bool, signum: int | None) -> None:
    """A loop run in the command's own process (--jobs 1) took the signal as its stop: the
    reproduction stops too, rather than test a half-trained run and start the next. In a
    worker the parent has the signal as well and stops the pool."""
    if interrupted and not in_worker():
        raise Stopped(signum or signal.SIGINT)


def execute_run(spec: RunSpec, runs_dir: str | Path, extras_dir: str | Path) -> RunOutcome:
    """Train ``spec`` into ``runs_dir/<folder>`` (replacing an earlier run there), then run its
    tests, saving each test's extras. Errors are caught and reported, not raised: one failed
    run must not lose the others' results."""
    from ilgm.warmup import compile_kernels

    run_dir = Path(runs_dir) / spec.folder
    # A worker's first run loads the compiled kernels (compiled by the parent, or compiles
    # what it lacks): before the clock starts, so that train_s is the training alone.
    compile_kernels(quiet=True, load=True)
    t0 = time.perf_counter()
    train_s = 0.0
    try:
        summary = session.train(
            spec.config,
            run_dir,
            trials=spec.trials,
            seed=spec.seed,
            overrides=dict(spec.overrides) or None,
            name=spec.key,
            progress=False,
            force=True,
        )
        train_s = time.perf_counter() - t0
        _stop_if_interrupted(summary.status == "interrupted", summary.stop_signal)
        for test in spec.tests:
            collector = ExtrasCollector()
            tested = session.test(
                run_dir,
                test.n,
                _test_conditions(spec, test, run_dir),
                name=test.name,
                seed=spec.test_seed(test),
                weights=test.weights,
                callbacks=[collector],
                force=True,
            )
            _stop_if_interrupted(not tested.complete, None)
            collector.save(Path(extras_dir) / spec.folder / f"{test.name}.npz")
    except Exception as e:  # reported in the outcome; the report says which run failed
        return RunOutcome(
            spec,
            run_dir,
            False,
            train_s or time.perf_counter() - t0,
            time.perf_counter() - t0 - train_s,
            0,
            float("nan"),
            f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=4)}",
        )
    return RunOutcome(
        spec,
        run_dir,
        True,
        train_s,
        time.perf_counter() - t0 - train_s,
        summary.trials_done,
        summary.success_rate,
    )


def run_all(
    specs: Sequence[RunSpec],
    runs_dir: Path,
    extras_dir: Path,
    *,
    jobs: int = 2,
    on_done: Callable[[RunOutcome, int, int], None] | None = None,
) -> list[RunOutcome]:
    """Execute runs in parallel, the longest first (so that the two cores finish together);
    ``on_done(outcome, k, n)`` is called as each finishes."""
    order = sorted(specs, key=lambda s: -s.trials)
    outcomes: list[RunOutcome] = []
    for k, outcome in enumerate(_parallel(order, runs_dir, extras_dir, jobs), start=1):
        outcomes.append(outcome)
        if on_done is not None:
            on_done(outcome, k, len(order))
    return outcomes


def _parallel(
    specs: Sequence[RunSpec], runs_dir: Path, extras_dir: Path, jobs: int
) -> Iterator[RunOutcome]:
    if jobs <= 1 or len(specs) <= 1:
        for s in specs:
            yield execute_run(s, runs_dir, extras_dir)
        return
    # Each run is a separate process writing its own run folder (DESIGN, "Beyond one machine"):
    # joblib (the project's engine), or the standard library's pool where joblib is missing.
    try:
        from joblib import Parallel, delayed
    except ImportError:
        from concurrent.futures import ProcessPoolExecutor, as_completed

        with ProcessPoolExecutor(max_workers=jobs) as pool:
            futures = [pool.submit(execute_run, s, runs_dir, extras_dir) for s in specs]
            for f in as_completed(futures):
                yield f.result()
        return
    par = Parallel(n_jobs=jobs, return_as="generator_unordered", batch_size=1)
    yield from par(delayed(execute_run)(s, runs_dir, extras_dir) for s in specs)
