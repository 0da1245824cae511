"""Same results under any BLAS thread count (issue 10, defect 5): the layers' tables were
built before the one-thread limit applied, and SE1b's Wrist Rotation values differed in the
last bits (5.7e-14) with two threads, so a sweep's point (one thread) differed from `ilgm
run` with the same seed and config, and OPENBLAS_NUM_THREADS=1 and =2 runs diverged."""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pyarrow as pa
from threadpoolctl import threadpool_limits

from ilgm import session
from ilgm.config import load_config
from ilgm.session.loop import TrainingLoop
from ilgm.sweep.point import PointTask, run_point

SE1B = {"MAXBABBLE": 300, "seed": 4, "weightSave": 100}


def test_layer_tables_do_not_depend_on_the_blas_threads():
    cfg = load_config("se1b")
    with threadpool_limits(limits=1):
        one = TrainingLoop(cfg).learner
    with threadpool_limits(limits=2):
        two = TrainingLoop(cfg).learner
    for name in ("_V", "_H", "_R"):
        a, b = getattr(one, name), getattr(two, name)
        assert np.array_equal(a.value_table, b.value_table), name
        assert np.array_equal(a.code_table, b.code_table), name


def _log_bytes(run_dir) -> bytes:
    sink = pa.BufferOutputStream()
    # the data a run determines; the schema's metadata names the run (its id) and differs
    table = session.read_trial_log(run_dir).replace_schema_metadata(None)
    with pa.ipc.new_stream(sink, table.schema) as w:
        w.write_table(table)
    return sink.getvalue().to_pybytes()


def test_run_and_sweep_point_and_thread_counts_give_the_same_bytes(tmp_path):
    cfg = load_config("se1b", SE1B)
    toml = tmp_path / "se1b.toml"
    cfg.to_toml(toml)
    logs = {}
    for threads in ("1", "2"):
        out = tmp_path / f"threads{threads}"
        env = {**os.environ, "OPENBLAS_NUM_THREADS": threads, "OMP_NUM_THREADS": threads}
        p = subprocess.run(
            [sys.executable, "-m", "ilgm.cli", "run", str(toml), "--out", str(out), "--quiet"],
            env=env,
            capture_output=True,
            text=True,
        )
        assert p.returncode == 0, p.stderr[-2000:]
        logs[threads] = _log_bytes(out)
    # In this process, BLAS as it comes (all cores), and a sweep's point (one thread).
    with threadpool_limits(limits=2):
        session.train(cfg, tmp_path / "here", progress=False)
    logs["here"] = _log_bytes(tmp_path / "here")
    task = PointTask(
        key="seed=4",
        run_dir=str(tmp_path / "point"),
        experiment=str(toml),
        params=(),
        seed=4,
        trials=None,
        total=300,
        test_trials=5,
    )
    assert run_point(task)["status"] == "complete"
    logs["sweep"] = _log_bytes(tmp_path / "point")
    assert logs["1"] == logs["2"] == logs["here"] == logs["sweep"]
