"""`ilgm reproduce` under SIGTERM and SIGHUP (issue 25, class 3), end to end: one line saying
what was kept and how to go on, exit 128 + the signal, the pool's workers gone within 10 s of
the parent's end (before: rc -15, nothing printed, two loky workers and the resource
trackers orphaned for minutes), the previous complete report left as it was, and the
command run again gives the measurements of an uninterrupted reproduction."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from process_helpers import alive, descendants


@pytest.mark.slow
@pytest.mark.skipif(not Path("/proc/self/stat").exists(), reason="needs /proc")
@pytest.mark.parametrize("sig", [signal.SIGTERM, signal.SIGHUP], ids=["SIGTERM", "SIGHUP"])
def test_reproduce_stopped_by_a_signal(tiny_reproduction: Path, tmp_path: Path, sig):
    out = tmp_path / "out"
    shutil.copytree(tiny_reproduction, out)  # a finished reproduction, rerun and stopped
    report = (out / "report.html").read_bytes()
    figures = {p.name: p.read_bytes() for p in (out / "figures").iterdir()}
    argv = [sys.executable, "-m", "ilgm.cli", "reproduce", "--tiny", "--out", str(out)]
    env = {**os.environ, "PYTHONUNBUFFERED": "1"}
    err_path = tmp_path / "stderr.txt"
    workers: set[int] = set()
    # stderr to a file: an orphaned worker holding a pipe open would hide the parent's end
    with err_path.open("w") as err_file:
        p = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=err_file, text=True, env=env)
    try:
        for line in p.stdout:  # the first run finished: the pool is up, others in flight
            if line.startswith("[1/"):
                break
        workers = descendants(p.pid)
        assert workers, "no worker processes seen"
        p.send_signal(sig)
        p.wait(timeout=60)
        ended = time.monotonic()
        while time.monotonic() - ended < 10 and any(alive(w) for w in workers):
            time.sleep(0.2)
        orphans = [w for w in workers if alive(w)]
    finally:
        for w in workers:  # never leave them behind, whatever failed
            if alive(w):
                os.kill(w, signal.SIGKILL)
        p.kill()
        p.stdout.close()
    err = err_path.read_text()
    assert p.returncode == 128 + sig, (p.returncode, err)
    lines = err.strip().splitlines()
    assert "Traceback" not in err, err
    name = signal.Signals(sig).name
    assert lines[-1].startswith(f"ilgm reproduce: stopped by {name}: {out}: the previous report")
    assert "again" in lines[-1]
    assert not orphans, f"workers {orphans} outlived the parent by 10 s"
    assert (out / "report.html").read_bytes() == report
    assert {p.name: p.read_bytes() for p in (out / "figures").iterdir()} == figures
    # the same command again: the measurements of the uninterrupted reproduction
    rc = subprocess.run(argv, capture_output=True, text=True, timeout=600)
    assert rc.returncode == 0, rc.stderr
    again = json.loads((out / "measurements.json").read_text(encoding="utf-8"))
    straight = json.loads((tiny_reproduction / "measurements.json").read_text(encoding="utf-8"))
    assert again == straight
