"""Kills at random moments of a small run, each followed by a resume, end in the folder of
the run made straight through (issue 10): SIGKILLs (anywhere: in a trial, in a log part's
write, in the checkpoint's), double Ctrl-C a few milliseconds apart, and two resumes of one
folder at once. The short battery runs in CI; the issue's full one (30 SIGKILLs, 10 double
SIGINTs) is marked slow (about two minutes: each kill costs a process start)."""

from __future__ import annotations

import json
import random
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from session_helpers import SE3_SMALL

from ilgm import session
from ilgm.config import load_config

# enough trials that the battery's kills land before the run ends (600 finished after 18 of
# its 40 on a quiet machine once the trials got faster, 2026-12-25)
TRIALS = 1500
EVERY = 17  # a checkpoint every 17 trials: many commits for a kill to land in


def _config():
    return load_config("se3b", {**SE3_SMALL, "MAXBABBLE": TRIALS, "seed": 3})


def _ilgm(*args: str) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, "-m", "ilgm.cli", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )


def _status(out: Path) -> str | None:
    try:
        return json.loads((out / "run.json").read_text())["status"]
    except (OSError, ValueError, KeyError):
        return None


def _wait_started(p: subprocess.Popen, out: Path, since_ns: int) -> bool:
    """Until the child has written run.json after ``since_ns`` (it is in its loop)."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline:
        try:
            if (out / "run.json").stat().st_mtime_ns >= since_ns:
                return True
        except OSError:
            pass
        if p.poll() is not None:
            return False
        time.sleep(0.002)
    raise AssertionError("the child never started")


def _arrays(path: Path) -> dict[str, np.ndarray]:
    with np.load(path) as f:
        return {k: f[k] for k in f.files}


def assert_same_folder(a: Path, b: Path) -> None:
    """Everything a run determines: the config, the whole log, the final weights, the
    checkpoint, every snapshot and its loop state (run.json holds times, and the log's part
    boundaries follow the interruptions; its rows do not)."""
    assert (a / "config.toml").read_bytes() == (b / "config.toml").read_bytes()
    assert session.read_trial_log(a).equals(session.read_trial_log(b))
    for name in ["weights.npz", "checkpoint.npz"] + [
        p.relative_to(a).as_posix() for p in sorted((a / "weights").iterdir())
    ]:
        if name.endswith(".json"):
            assert (a / name).read_bytes() == (b / name).read_bytes(), name
            continue
        x, y = _arrays(a / name), _arrays(b / name)
        assert sorted(x) == sorted(y), name
        for k in x:
            assert np.array_equal(x[k], y[k]), (name, k)
    assert sorted(p.name for p in (a / "weights").iterdir()) == sorted(
        p.name for p in (b / "weights").iterdir()
    )
    assert not list(b.rglob("*.tmp"))
    assert _status(b) == "complete"


def run_battery(tmp_path: Path, kills: int, double_sigints: int, seed: int) -> dict[str, int]:
    cfg = _config()
    straight = tmp_path / "straight"
    session.train(cfg, straight, progress=False, checkpoint_every=EVERY)
    toml = tmp_path / "config.toml"
    cfg.to_toml(toml)
    out = tmp_path / "killed"
    rng = random.Random(seed)
    plan = ["kill"] * kills + ["sigint2"] * double_sigints
    rng.shuffle(plan)
    seen = {"kill": 0, "sigint2": 0, "finished_first": 0}
    first = True
    for action in plan:
        t0 = time.time_ns()
        if first:
            args = ["run", str(toml), "--out", str(out), "--quiet", "--checkpoint-every", "17"]
        else:
            args = ["resume", str(out), "--quiet"]
        p = _ilgm(*args)
        if not _wait_started(p, out, t0):
            p.wait()
            assert p.returncode == 0, p.stderr.read()
            seen["finished_first"] += 1
            break
        first = False
        time.sleep(rng.uniform(0.0, 0.4))  # the run takes a few seconds after its start
        if action == "kill":
            p.send_signal(signal.SIGKILL)
            p.wait()
        else:
            p.send_signal(signal.SIGINT)
            time.sleep(rng.uniform(0.0, 0.005))  # a second Ctrl-C, 0-5 ms later
            p.send_signal(signal.SIGINT)
            p.wait()
            err = p.stderr.read()
            # A clean stop (130: checkpointed) or the run had already finished (0).
            assert p.returncode in (0, 130), (p.returncode, err)
            assert "Traceback" not in err, err
        seen[action] += 1
        if _status(out) == "complete":
            break
    if not out.exists():  # every kill landed before the folder was begun
        p = _ilgm("run", str(toml), "--out", str(out), "--quiet", "--checkpoint-every", "17")
    else:
        # Two resumes at once: one goes on, the other is refused (or finds it complete).
        p = _ilgm("resume", str(out), "--quiet")
        q = _ilgm("resume", str(out), "--quiet")
        q.wait()
        err_q = q.stderr.read()
        assert q.returncode in (0, 2), err_q
        if q.returncode == 2:
            assert "in use by PID" in err_q and "Traceback" not in err_q
    p.wait()
    err = p.stderr.read()
    assert p.returncode in (0, 2), err
    if p.returncode == 2:  # refused because the other one held it: finish now
        assert "in use by PID" in err
        assert session.resume(out, progress=False).complete
    assert_same_folder(straight, out)
    return seen


@pytest.mark.slow
def test_kill_battery_short(tmp_path):
    """In CI: 4 SIGKILLs and 2 double Ctrl-C at random moments, two concurrent resumes."""
    seen = run_battery(tmp_path, kills=4, double_sigints=2, seed=1)
    assert seen["kill"] + seen["sigint2"] >= 1


@pytest.mark.slow
def test_kill_battery_full(tmp_path):
    """The issue's battery: 30 SIGKILLs and 10 double Ctrl-C, each resumed."""
    seen = run_battery(tmp_path, kills=30, double_sigints=10, seed=2)
    assert seen["kill"] + seen["sigint2"] >= 20
