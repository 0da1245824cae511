"""`ilgm sweep` under SIGTERM (issue 25, class 3): before, rc -15, nothing printed and the two
loky workers orphaned for minutes. Now one line (the finished points kept, the same command
goes on), exit 143, no worker left 10 s after the parent's end, and the same command then
finishes the sweep with the straight sweep's table."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pyarrow.parquet as pq
import pytest

from process_helpers import alive, descendants


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
def test_sweep_stopped_by_sigterm(tmp_path: Path):
    out = tmp_path / "sweep"
    argv = [sys.executable, "-m", "ilgm.cli", "sweep", "se1a", "--seeds", "0-5", "--trials",
            "3000", "--test-trials", "20", "--jobs", "2", "--out", str(out)]  # fmt: skip
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    err_path = tmp_path / "stderr.txt"
    workers: set[int] = set()
    with err_path.open("w") as err_file:
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=err_file, text=True, env=env)
    try:
        for line in p.stdout:
            if line.startswith("[1/"):  # a point done, others in flight
                break
        workers = descendants(p.pid)
        assert workers, "no worker processes seen"
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=60)
        ended = time.monotonic()
        while time.monotonic() - ended < 10 and any(alive(w) for w in workers):
            time.sleep(0.2)
        orphans = [w for w in workers if alive(w)]
    finally:
        for w in workers:
            if alive(w):
                os.kill(w, signal.SIGKILL)
        p.kill()
        p.stdout.close()
    err = err_path.read_text()
    assert p.returncode == 143, (p.returncode, err)
    last = err.strip().splitlines()[-1]
    assert last.startswith("ilgm sweep: stopped by SIGTERM: the finished points kept in"), err
    assert not orphans, f"workers {orphans} outlived the parent by 10 s"
    done = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    straight = tmp_path / "straight"
    argv_straight = [*argv[:-1], str(straight)]
    assert subprocess.run(argv_straight, capture_output=True, timeout=600).returncode == 0
    cols = ["seed", "test_success"]
    assert pq.read_table(out / "summary.parquet", columns=cols).equals(
        pq.read_table(straight / "summary.parquet", columns=cols)
    )
