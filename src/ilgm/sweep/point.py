"""One point of a sweep, as a worker runs it: train (or resume) its run folder, test it, and
write ``summary.json``, its measures, as the point's last act.

``run_point`` is a top-level function of plain data so that every engine (loky, Dask, Ray)
can pickle it to another process or machine.

A point runs with one BLAS thread: OpenBLAS's results change in the last bits with its thread
count (and the learner's updates carry such differences on into other plans), and each
engine sets a different count in its workers (loky: cores / jobs, Dask and Ray: 1, the
driver process itself with ``jobs=1``: all cores). One thread makes a point's folder the same
whichever engine or machine ran it, and a process per core is already all the parallelism.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from threadpoolctl import threadpool_limits

from ilgm import session
from ilgm.session.callbacks import now_iso
from ilgm.session.run_folder import (
    TESTS_DIR,
    is_run_folder,
    read_test_log,
    read_trial_log,
    write_json_atomic,
)
from ilgm.signals import Stopped, in_worker

__all__ = ["MEASURES", "SUMMARY", "TEST_NAME", "PointTask", "measures", "read_done", "run_point"]

SUMMARY = "summary.json"
TEST_NAME = "sweep"  # a fixed name: a point tested again replaces its test, never adds one
SUMMARY_FORMAT = 1
LAST_SHARE = 0.2  # "late" training success: the last 20% of trials

# The measures of a point (summary.json, the table, the plot): name -> axis label.
MEASURES: dict[str, str] = {
    "train_success": "training success rate, all trials",
    "train_success_last20": "training success rate, last 20%",
    "test_success": "test success rate",
    "test_power_share": "share of power grasps, test successes",
    "test_E_min_mean": "mean E_min, successful test trials",
    "wall_s": "wall time per run (s)",
}


@dataclass(frozen=True)
class PointTask:
    """What a worker needs for one point; paths absolute, so the worker's cwd is irrelevant."""

    key: str  # the folder relative to the sweep's ("eta=0.5/seed=3")
    run_dir: str
    experiment: str  # a shipped name or an absolute resource-file path
    params: tuple[tuple[str, str], ...]
    seed: int
    trials: int | None  # None: the experiment's MAXBABBLE
    total: int  # the resolved MAXBABBLE
    test_trials: int


def _rate(x: np.ndarray) -> float | None:
    return float(x.mean()) if len(x) else None


def measures(run_dir: str | os.PathLike[str], test_name: str | None = TEST_NAME) -> dict[str, Any]:
    """A run's summary measures from its logs: training success overall and over the last
    20% of trials; the test's success rate, share of power grasps among its successes and
    mean E_min over its successes (None where undefined, e.g. no successes)."""
    train = read_trial_log(run_dir, columns=["success"]).column("success")
    ok = np.asarray(train.to_numpy(zero_copy_only=False), dtype=bool)
    last = ok[len(ok) - math.ceil(LAST_SHARE * len(ok)) :] if len(ok) else ok
    log = read_test_log(run_dir, test_name).select(["success", "grasp_class", "E_min"])
    success = np.asarray(log.column("success").to_numpy(zero_copy_only=False), dtype=bool)
    cls = np.asarray(log.column("grasp_class").to_pylist(), dtype=object)
    e_min = np.array([np.nan if e is None else e for e in log.column("E_min").to_pylist()])
    wins = int(success.sum())
    e_ok = e_min[success & np.isfinite(e_min)]
    return {
        "train_trials": len(ok),
        "train_success": _rate(ok),
        "train_success_last20": _rate(last),
        "test_trials_done": len(success),
        "test_successes": wins,
        "test_success": _rate(success),
        "test_power_share": float((cls[success] == "power").mean()) if wins else None,
        "test_E_min_mean": float(e_ok.mean()) if len(e_ok) else None,
    }


def read_done(task: PointTask) -> dict[str, Any] | None:
    """The point's summary if the point is done - its summary.json is there and matches the
    task, its training is complete (``load_run(...).trials_done == total``) and its test log
    exists - else None."""
    d = Path(task.run_dir)
    try:
        s = json.loads((d / SUMMARY).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    want = {
        "format": SUMMARY_FORMAT,
        "params": dict(task.params),
        "seed": task.seed,
        "trials": task.total,
        "test_trials": task.test_trials,
    }
    if any(s.get(k) != v for k, v in want.items()):
        return None
    if not (d / TESTS_DIR / f"{TEST_NAME}.parquet").is_file():
        return None
    try:
        if session.load_run(d).trials_done != task.total:
            return None
    except session.SessionError:
        return None
    if not _files_whole(d, task):
        return None
    return s


def _files_whole(d: Path, task: PointTask) -> bool:
    """The point's log parts and test log each whole (its parquet footer readable, with the
    rows its name says), cheaply, without reading the data: a truncated log beside an intact
    summary.json is not a point done (issue 25); the run then says what is damaged."""
    import pyarrow.parquet as pq

    from ilgm.session.run_folder import log_parts

    try:
        expected = 0
        for start, end, p in log_parts(d):
            if start != expected or pq.read_metadata(p).num_rows != end - start:
                return False
            expected = end
        test = pq.read_metadata(d / TESTS_DIR / f"{TEST_NAME}.parquet")
        return expected == task.total and test.num_rows == task.test_trials
    except (OSError, ValueError):  # pyarrow's ArrowInvalid is a ValueError
        return False


def run_point(task: PointTask) -> dict[str, Any]:
    """Run one point and return its summary (``status`` "complete"), or a record saying why
    not ("interrupted", "failed": ``error``). Never raises for a failed run, so that one bad
    point does not cancel the others in the engine. Runs with one BLAS thread (see above):
    the same as ``session.train``/``test`` under ``threadpool_limits(1)``."""
    with threadpool_limits(limits=1):
        return _run_point(task)


def _run_point(task: PointTask) -> dict[str, Any]:
    start = time.perf_counter()
    out = Path(task.run_dir)
    base = {"key": task.key, "params": dict(task.params), "seed": task.seed}
    try:
        if is_run_folder(out):
            # Killed earlier: go on from the checkpoint (identical to a run straight through).
            summary = session.resume(out, progress=False)
        else:
            summary = session.train(
                task.experiment,
                out,
                trials=task.trials,
                seed=task.seed,
                overrides=dict(task.params),
                progress=False,
            )
        if not summary.complete:
            if summary.status == "interrupted" and not in_worker():
                # In the command's own process the signal was the loop's to take: the sweep
                # stops here too, rather than start the next point.
                raise Stopped(summary.stop_signal or signal.SIGINT)
            return {**base, "status": summary.status, "trials_done": summary.trials_done}
        trained = time.perf_counter()
        result = session.test(out, n=task.test_trials, name=TEST_NAME, force=True)
        if not result.complete:
            if not in_worker():
                raise Stopped(signal.SIGINT)
            return {**base, "status": "interrupted", "trials_done": summary.trials_done}
        done = time.perf_counter()
        record = {
            "format": SUMMARY_FORMAT,
            "status": "complete",
            **base,
            "experiment": task.experiment,
            "trials": task.total,
            "test_trials": task.test_trials,
            **measures(out, TEST_NAME),
            "wall_s": done - start,
            "train_s": trained - start,
            "test_s": done - trained,
            "host": socket.gethostname(),
            "finished": now_iso(),
        }
        write_json_atomic(out / SUMMARY, record)  # last: its presence marks the point done
        return record
    except Exception as e:
        return {
            **base,
            "status": "failed",
            "error": f"{type(e).__name__}: {e}",
            "traceback": traceback.format_exc(),
        }
