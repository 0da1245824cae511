"""Sweeps through the default pool, a local Dask cluster and (where installed) Ray give the
same run folders and table rows as the points run one by one with ilgm.session; a sweep
started again runs only what is not done; bad values stop it before anything is written.

Tiny budgets (SE1a, 40 trials, 15 test trials, 2 seeds x 2 eta): a few seconds a point, most
of it the workers' first load of the numba kernels from the on-disk cache.
"""

from __future__ import annotations

import json
import shutil

import numpy as np
import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest
from threadpoolctl import threadpool_limits

from ilgm import session
from ilgm.session import read_test_log, read_trial_log
from ilgm.sweep import measures, run_sweep
from ilgm.sweep.cli import main

EXP = "se1a"
TRIALS = 40
TESTS = 15
SEEDS = [0, 1]
GRID = {"eta": ["0.25", "1.0"]}
KEYS = [f"eta={e}/seed={s}" for e in GRID["eta"] for s in SEEDS]
TIMES = {"wall_s", "train_s", "test_s", "host"}  # differ from run to run


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """Each point trained and tested directly, one by one, with one BLAS thread as the
    sweep's points run (OpenBLAS's last bits depend on its thread count)."""
    root = tmp_path_factory.mktemp("direct")
    dirs = {}
    with threadpool_limits(limits=1):
        _train_all(root, dirs)
    return dirs


def _train_all(root, dirs):
    for eta in GRID["eta"]:
        for seed in SEEDS:
            d = root / f"eta{eta}-seed{seed}"
            session.train(EXP, d, trials=TRIALS, seed=seed, overrides={"eta": eta}, progress=False)
            session.test(d, n=TESTS)
            dirs[f"eta={eta}/seed={seed}"] = d


@pytest.fixture(scope="module")
def pool_sweep(tmp_path_factory):
    lines: list[str] = []
    out = tmp_path_factory.mktemp("pool") / "sweep"
    result = run_sweep(
        EXP, SEEDS, GRID, trials=TRIALS, test_trials=TESTS, out=out, jobs=2, progress=lines.append
    )
    return result, lines


def _weights(path):
    with np.load(path) as f:
        return {k: f[k] for k in f.files}


def assert_matches_direct(result, reference, keys=KEYS):
    """Table rows and run folders equal, exactly, to the points run directly."""
    rows = {r["point"]: r for r in result.table.to_pylist()}
    assert sorted(rows) == sorted(keys)
    for key in keys:
        ref, mine = reference[key], result.out / key
        row = rows[key]
        want = measures(ref, "test-001")
        assert {k: row[k] for k in want if k in row} == {k: want[k] for k in want if k in row}
        assert row["seed"] == int(key.rsplit("=", 1)[1])
        assert row["eta"] == float(key.split("/")[0].split("=")[1])
        assert (row["trials"], row["test_trials"]) == (TRIALS, TESTS)
        assert read_trial_log(mine).equals(read_trial_log(ref))
        assert read_test_log(mine, "sweep").equals(read_test_log(ref, "test-001"))
        assert (mine / "config.toml").read_text() == (ref / "config.toml").read_text()
        w, w_ref = _weights(mine / "weights.npz"), _weights(ref / "weights.npz")
        assert sorted(w) == sorted(w_ref)
        assert all(np.array_equal(w[k], w_ref[k]) for k in w)


def test_pool_sweep_matches_direct_runs(pool_sweep, reference):
    result, lines = pool_sweep
    assert result.complete and sorted(result.ran) == sorted(
        f"eta={e} seed={s}" for e in GRID["eta"] for s in SEEDS
    )
    assert_matches_direct(result, reference)
    # One line per finished point, with its parameters, time and test success.
    point_lines = [x for x in lines if x.startswith("[")]
    assert len(point_lines) == len(KEYS)
    assert all(" s, test success " in x for x in point_lines)
    assert lines[-1].startswith("table ")


def test_table_and_plot_written(pool_sweep):
    result, _ = pool_sweep
    assert result.table_path.is_file() and result.csv_path.is_file()
    assert result.plot_path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert pq.read_table(result.table_path).equals(result.table)
    csv = pacsv.read_csv(result.csv_path)
    assert csv.num_rows == len(KEYS) and csv.column_names == result.table.column_names
    for col in [
        "eta",
        "seed",
        "trials",
        "train_success",
        "train_success_last20",
        "test_success",
        "test_power_share",
        "test_E_min_mean",
        "wall_s",
    ]:
        assert col in result.table.column_names
    settings = json.loads((result.out / "sweep.json").read_text())
    assert settings["seeds"] == SEEDS and settings["grid"] == GRID


@pytest.mark.slow
def test_dask_local_cluster_matches_direct_runs(reference, pool_sweep, tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        result = run_sweep(
            EXP,
            SEEDS,
            GRID,
            trials=TRIALS,
            test_trials=TESTS,
            out=tmp_path / "dask",
            backend="dask",
            scheduler=cluster.scheduler_address,
            progress=False,
        )
    assert result.complete and len(result.ran) == len(KEYS)
    assert_matches_direct(result, reference)
    drop = lambda t: [{k: v for k, v in r.items() if k not in TIMES} for r in t.to_pylist()]  # noqa: E731
    assert drop(result.table) == drop(pool_sweep[0].table)


@pytest.mark.slow
def test_ray_matches_direct_runs(reference, tmp_path):
    pytest.importorskip("ray")
    result = run_sweep(
        EXP,
        SEEDS,
        {"eta": ["1.0"]},
        trials=TRIALS,
        test_trials=TESTS,
        out=tmp_path / "ray",
        backend="ray",
        jobs=2,
        progress=False,
    )
    assert result.complete
    assert_matches_direct(result, reference, keys=[f"eta=1.0/seed={s}" for s in SEEDS])


def test_restart_runs_only_what_is_not_done(pool_sweep, reference, tmp_path, capsys):
    first, _ = pool_sweep
    out = tmp_path / "sweep"
    shutil.copytree(first.out, out)
    gone, half = "eta=1.0/seed=1", "eta=0.25/seed=0"
    shutil.rmtree(out / gone)
    # A point killed mid-training: its folder holds a checkpoint at trial 20 and no summary.
    shutil.rmtree(out / half)
    with threadpool_limits(limits=1):
        session.train(
            EXP,
            out / half,
            trials=TRIALS,
            seed=0,
            overrides={"eta": "0.25"},
            progress=False,
            until=20,
        )
    # A trained point whose test is lost: tested again, not trained again.
    untested = "eta=0.25/seed=1"
    (out / untested / "tests" / "sweep.parquet").unlink()
    parts = {p.name: p.stat().st_mtime_ns for p in (out / untested / "log").iterdir()}
    rerun = (gone, half, untested)
    kept = {k: (out / k / "summary.json").read_bytes() for k in KEYS if k not in rerun}

    argv = [
        EXP,
        "--seeds",
        "0-1",
        "--set",
        "eta=0.25,1.0",
        "--trials",
        str(TRIALS),
        "--test-trials",
        str(TESTS),
        "--out",
        str(out),
        "--jobs",
        "1",
    ]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "1 already done, 3 to run" in text
    ran = [x.split(":")[0].split("] ")[1] for x in text.splitlines() if x.startswith("[")]
    assert sorted(ran) == ["eta=0.25 seed=0", "eta=0.25 seed=1", "eta=1.0 seed=1"]
    for k, before in kept.items():  # not run again: their summaries untouched
        assert (out / k / "summary.json").read_bytes() == before
    run = session.load_run(out / half)
    assert run.meta["resumed"][0]["trial"] == 20  # went on from its checkpoint
    table = pq.read_table(out / "summary.parquet")
    rows = {r["point"]: r for r in table.to_pylist()}
    first_rows = {r["point"]: r for r in first.table.to_pylist()}
    for k in KEYS:
        same = {c: v for c, v in rows[k].items() if c not in TIMES}
        assert same == {c: v for c, v in first_rows[k].items() if c not in TIMES}
        if k in kept:
            assert rows[k]["wall_s"] == first_rows[k]["wall_s"]
    for k in rerun:
        assert read_trial_log(out / k).equals(read_trial_log(reference[k]))
        assert read_test_log(out / k, "sweep").equals(read_test_log(reference[k], "test-001"))
    assert {p.name: p.stat().st_mtime_ns for p in (out / untested / "log").iterdir()} == parts

    # Everything done: nothing runs.
    assert main(argv) == 0
    assert "4 already done, 0 to run" in capsys.readouterr().out


@pytest.mark.parametrize(
    "extra",
    [
        ["--set", "eta=0.5,abc"],  # not a number
        ["--set", "eta=0.5,-1"],  # out of range
        ["--set", "Randomness=0.5,2"],
        ["--set", "etaa=1"],  # no such tag
        ["--set", "seed=1,2"],  # --seeds sets it
        ["--set", "eta=0.5,0.5"],
        ["--seeds", "3-1"],
        ["--backend", "joblib", "--scheduler", "tcp://localhost:1"],
    ],
)
def test_bad_request_fails_before_anything_is_written(extra, tmp_path, capsys):
    out = tmp_path / "sweep"
    argv = [EXP, "--seeds", "0-1", "--trials", "10", "--out", str(out), *extra]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("ilgm sweep: error: ") and err.count("\n") == 1
    assert not out.exists()


def test_folder_of_another_config_is_refused(pool_sweep, tmp_path, capsys):
    out = tmp_path / "sweep"
    shutil.copytree(pool_sweep[0].out, out)
    before = sorted(p.name for p in out.iterdir())
    argv = [
        EXP,
        "--seeds",
        "0-1",
        "--set",
        "eta=0.25,1.0",
        "--trials",
        str(TRIALS + 5),
        "--out",
        str(out),
    ]
    assert main(argv) == 2
    assert "holds a run of another config" in capsys.readouterr().err
    assert sorted(p.name for p in out.iterdir()) == before


def test_a_failed_point_leaves_the_others(tmp_path, monkeypatch, capsys):
    import ilgm.sweep.point as point

    real_test = point.session.test

    def flaky_test(run_dir, *args, **kwargs):
        if str(run_dir).endswith("seed=1"):
            raise RuntimeError("disk on fire")
        return real_test(run_dir, *args, **kwargs)

    # jobs=1 runs the points in this process, where the patch applies.
    monkeypatch.setattr(point.session, "test", flaky_test)
    argv = [EXP, "--seeds", "0-1", "--trials", "20", "--test-trials", "5", "--jobs", "1"]
    assert main([*argv, "--out", str(tmp_path / "s")]) == 1
    cap = capsys.readouterr()
    assert "seed=1: FAILED: RuntimeError: disk on fire" in cap.out
    assert "seed=1: RuntimeError: disk on fire" in cap.err
    table = pq.read_table(tmp_path / "s" / "summary.parquet")
    assert table.column("point").to_pylist() == ["seed=0"]

    monkeypatch.setattr(point.session, "test", real_test)
    assert main([*argv, "--out", str(tmp_path / "s")]) == 0
    assert "1 already done, 1 to run" in capsys.readouterr().out
    assert pq.read_table(tmp_path / "s" / "summary.parquet").num_rows == 2
