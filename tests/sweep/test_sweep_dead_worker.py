"""A sweep survives a dead worker (issue 10, defect 8): one point's worker SIGKILLed (as an
OOM kill does) again and again is recorded as failed with its reason, every other point
finishes, and the same command run again retries only the failed point. (Before issue 10
the first kill aborted the whole sweep with joblib's TerminatedWorkerError.)"""

from __future__ import annotations

import os
import signal
import threading
import time

import pyarrow.parquet as pq
import pytest

from ilgm.sweep import run_sweep
from ilgm.sweep.cli import main

TRIALS = 1500


def _killer(folder, times: int, stop: threading.Event, killed: list[int]) -> None:
    """SIGKILL the process that holds ``folder``'s lock, each new one, ``times`` times."""
    lock = folder / ".lock"
    while not stop.is_set() and len(killed) < times:
        try:
            pid = int(lock.read_text().strip() or 0)
        except (OSError, ValueError):
            pid = 0
        if pid and pid != os.getpid() and pid not in killed:
            try:
                os.kill(pid, signal.SIGKILL)
                killed.append(pid)
            except ProcessLookupError:
                pass
        time.sleep(0.005)


@pytest.mark.slow
def test_a_dead_worker_fails_its_point_alone(tmp_path):
    out = tmp_path / "sweep"
    victim = out / "seed=1"
    stop, killed = threading.Event(), []
    watcher = threading.Thread(target=_killer, args=(victim, 3, stop, killed), daemon=True)
    watcher.start()
    try:
        result = run_sweep(
            "se1b", "0-2", trials=TRIALS, test_trials=5, out=out, jobs=2, progress=False
        )
    finally:
        stop.set()
        watcher.join()
    assert len(killed) == 3  # in the pool, in the fresh pool, and alone
    assert list(result.failed) == ["seed=1"]
    assert "its worker died alone" in result.failed["seed=1"]
    assert "SIGKILL" in result.failed["seed=1"]
    assert sorted(result.table.column("point").to_pylist()) == ["seed=0", "seed=2"]
    # The same command again: only the failed point runs (it resumes from its checkpoint).
    argv = ["se1b", "--seeds", "0-2", "--trials", str(TRIALS), "--test-trials", "5"]
    assert main([*argv, "--jobs", "2", "--out", str(out), "--quiet"]) == 0
    table = pq.read_table(out / "summary.parquet")
    assert sorted(table.column("point").to_pylist()) == ["seed=0", "seed=1", "seed=2"]


def test_sweep_refuses_a_folder_that_is_not_a_sweep(tmp_path, capsys):
    """Defect 9: as `ilgm run` refuses a folder that is not a run."""
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("mine")
    argv = ["se1a", "--seeds", "0", "--trials", "5", "--test-trials", "2", "--out", str(out)]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert "is not a sweep folder" in err and len(err.splitlines()) == 1
    assert sorted(p.name for p in out.iterdir()) == ["notes.txt"]
