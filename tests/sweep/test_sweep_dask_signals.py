"""A sweep on a local Dask cluster it started, stopped by a signal (issue 25, class 3): the
cluster's nannies and workers are stopped with it (none outlives it by 10 s), and the one
line of the signal policy is the last thing said. Before, a signal while the cluster was
starting cut its start halfway: the half-started workers were left to the interpreter's
exit, which printed their tracebacks ("Nanny failed to start") after our line. Ray is not
installed here; its path has the same shape (ilgm.sweep.backends._ray)."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from process_helpers import alive, descendants

pytest.importorskip("distributed")


def _stopped(tmp_path: Path, sig: signal.Signals, after_s: float) -> tuple[int, str, list[int]]:
    out = tmp_path / "sweep"
    # points long enough (minutes) that the signal falls mid-run on any machine: with 2,000
    # trials a point a quiet machine finished the sweep before the SIGHUP at 12 s
    argv = [sys.executable, "-m", "ilgm.cli", "sweep", "se1a", "--seeds", "0-3", "--trials",
            "200000", "--test-trials", "10", "--jobs", "2", "--backend", "dask", "--out",
            str(out)]  # fmt: skip
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    err_path = tmp_path / "stderr.txt"
    workers: set[int] = set()
    with err_path.open("w") as err_file:
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=err_file, text=True, env=env)
    try:
        for line in p.stdout:
            if "to run on dask" in line:  # the cluster starts now
                break
        time.sleep(after_s)
        workers = descendants(p.pid)
        assert p.poll() is None, "the sweep ended before the signal: make its points longer"
        p.send_signal(sig)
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
    return p.returncode, err_path.read_text(), orphans


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
@pytest.mark.parametrize(("sig", "after_s"), [(signal.SIGTERM, 1.5), (signal.SIGHUP, 12.0)])
def test_dask_sweep_stopped_by_a_signal(tmp_path: Path, sig: signal.Signals, after_s: float):
    rc, err, orphans = _stopped(tmp_path, sig, after_s)
    assert rc == 128 + sig, (rc, err)
    assert "Traceback" not in err, err
    last = err.strip().splitlines()[-1]
    assert last.startswith(f"ilgm sweep: stopped by {sig.name}: the finished points kept"), err
    assert not orphans, f"Dask processes {orphans} outlived the parent by 10 s"
