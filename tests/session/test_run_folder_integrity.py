"""The run folder as a store nothing can break (issue 10, defects 1-4): signals during the
commit, SIGTERM, two writers at once, a kill before the first checkpoint. Each test fails on
the code before the issue and passes after; the random kill battery is test_kill_battery.py."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import time

import pytest
from session_helpers import CKPT_SE3, N_SE3, assert_same_weights, se3_config, weights_of

import ilgm.session.callbacks as callbacks_module
from ilgm import session
from ilgm.session import SessionError


def _same_run(a, b) -> None:
    assert session.read_trial_log(a).equals(session.read_trial_log(b))
    assert_same_weights(weights_of(a), weights_of(b))


class SigintAt(session.Callback):
    def __init__(self, k: int) -> None:
        self.k = k

    def on_trial(self, record) -> None:
        if record.trial + 1 == self.k:
            os.kill(os.getpid(), signal.SIGINT)


# -- defect 1: a second Ctrl-C during the commit ------------------------------------------


@pytest.mark.parametrize("where", ["log", "checkpoint"])
def test_double_sigint_during_the_commit_waits_for_it(se3_straight, tmp_path, monkeypatch, where):
    """The first Ctrl-C asks for a stop; the second arrives while the stop's log part (or
    checkpoint) is being written. The commit completes: the log holds every trial the
    checkpoint covers, and the folder resumes to the straight run. (Before issue 10 the
    second signal cut the log part short, the checkpoint was written past it, and the
    folder could not be resumed: "trial log has a gap".)"""
    name = "write_parquet_atomic" if where == "log" else "save_checkpoint"
    real = getattr(callbacks_module, name)
    sent = []

    def with_a_second_sigint(*args, **kwargs):
        if not sent:
            sent.append(True)
            os.kill(os.getpid(), signal.SIGINT)  # delivered here, inside the commit
        return real(*args, **kwargs)

    out = tmp_path / "twice"
    s = session.train(
        se3_config(), out, progress=False, checkpoint_every=50, callbacks=[SigintAt(12)]
    )
    assert (s.status, s.trials_done) == ("interrupted", 12)
    # Now the stop's commit with a second Ctrl-C inside it.
    monkeypatch.setattr(callbacks_module, name, with_a_second_sigint)
    s = session.resume(out, progress=False, callbacks=[SigintAt(30)])
    monkeypatch.undo()
    assert sent and s.status == "interrupted" and s.trials_done == 30
    assert session.read_trial_log(out).num_rows == 30  # the log covers the checkpoint
    session.resume(out, progress=False)
    _same_run(se3_straight, out)


def test_keyboard_interrupt_inside_a_writer_never_commits_past_it(se3_straight, tmp_path):
    """A writer cut short by a KeyboardInterrupt (as a callback may raise) stops the
    checkpoint event there: the checkpoint is not written past the log; the stop's own
    checkpoint then writes both."""

    out = tmp_path / "cut"
    real = callbacks_module.write_parquet_atomic
    state = {"n": 0}

    def cut_once(*args, **kwargs):
        state["n"] += 1
        if state["n"] == 1:
            raise KeyboardInterrupt
        return real(*args, **kwargs)

    callbacks_module.write_parquet_atomic = cut_once
    try:
        s = session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3)
    finally:
        callbacks_module.write_parquet_atomic = real
    assert s.status == "interrupted" and s.trials_done == CKPT_SE3
    assert session.read_trial_log(out).num_rows == CKPT_SE3
    session.resume(out, progress=False)
    _same_run(se3_straight, out)


# -- defect 4: SIGTERM ----------------------------------------------------------------------

_SIGTERM_SCRIPT = """
import os, signal, sys
sys.path.insert(0, {helpers!r})
from session_helpers import se3_config
from ilgm import session

class TermAt(session.Callback):
    def on_trial(self, record):
        if record.trial + 1 == 12:
            os.kill(os.getpid(), signal.SIGTERM)

s = session.train(se3_config(), {out!r}, progress=False, callbacks=[TermAt()])
print(s.status, s.trials_done, s.stop_signal)
"""


def test_sigterm_checkpoints_like_ctrl_c(se3_straight, tmp_path):
    """SIGTERM (a cluster scheduler's stop) ends the run at the trial boundary with a
    checkpoint and run.json "interrupted"; resumed, the run equals the straight one. (Before
    issue 10 the process died: no checkpoint, run.json "running", trials lost.)"""
    out = tmp_path / "term"
    script = _SIGTERM_SCRIPT.format(helpers=os.path.dirname(__file__), out=str(out))
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert p.returncode == 0, p.stderr[-2000:]
    assert p.stdout.split() == ["interrupted", "12", str(int(signal.SIGTERM))]
    meta = json.loads((out / "run.json").read_text())
    assert meta["status"] == "interrupted" and meta["trials_done"] == 12
    assert session.read_trial_log(out).num_rows == 12
    session.resume(out, progress=False)
    _same_run(se3_straight, out)


def test_cli_exit_status_names_the_signal():
    from ilgm.cli import _report

    base = dict(
        run_dir="r",
        experiment="e",
        seed=0,
        status="interrupted",
        trials_done=1,
        total=2,
        session_trials=0,
        session_successes=0,
        elapsed_s=0.0,
        success_rate=0.0,
        recent_success_rate=0.0,
        weights=None,
    )
    assert _report(session.RunSummary(**base, stop_signal=int(signal.SIGTERM))) == 143
    assert _report(session.RunSummary(**base, stop_signal=int(signal.SIGINT))) == 130


# -- defect 2: one writer at a time ---------------------------------------------------------

_HOLDER_SCRIPT = """
import sys, time
sys.path.insert(0, {helpers!r})
from pathlib import Path
from session_helpers import se3_config
from ilgm import session

class Hold(session.Callback):
    def on_trial(self, record):
        if record.trial + 1 == 5:
            Path({marker!r}).write_text("x")
            time.sleep(60)

session.train(se3_config(), {out!r}, progress=False, checkpoint_every=17, callbacks=[Hold()])
"""


def test_a_second_writer_is_refused_with_the_first_ones_pid(se3_straight, tmp_path):
    """While one process trains a folder, resume, run --force and test of it are refused
    with a one-line error naming that process; once it is killed (the OS drops its lock)
    the folder resumes to the straight run. (Before issue 10 a second resume ran alongside
    the first, both writing the same temporary files.)"""
    out, marker = tmp_path / "busy", tmp_path / "marker"
    script = _HOLDER_SCRIPT.format(
        helpers=os.path.dirname(__file__), out=str(out), marker=str(marker)
    )
    holder = subprocess.Popen([sys.executable, "-c", script])
    try:
        deadline = time.monotonic() + 120
        while not marker.exists():
            assert holder.poll() is None, "the holder died"
            assert time.monotonic() < deadline
            time.sleep(0.05)
        before = sorted(p.name for p in out.rglob("*"))
        with pytest.raises(SessionError, match=f"in use by PID {holder.pid}"):
            session.resume(out, progress=False)
        with pytest.raises(SessionError, match=f"in use by PID {holder.pid}"):
            session.train(se3_config(), out, progress=False, force=True)
        with pytest.raises(SessionError, match="in use by PID|not complete"):
            session.test(out, 3, weights="checkpoint.npz")
        assert sorted(p.name for p in out.rglob("*")) == before  # nothing touched
    finally:
        holder.kill()
        holder.wait()
    session.resume(out, progress=False)
    _same_run(se3_straight, out)


def test_lock_is_exclusive_and_released(tmp_path):
    from ilgm.session.run_folder import RunLock

    with RunLock(tmp_path) as lock:
        assert lock.held
        with pytest.raises(SessionError, match=f"in use by PID {os.getpid()}"):
            RunLock(tmp_path).acquire()
    with RunLock(tmp_path):  # released: free again
        pass


def test_temporary_names_are_unique_to_each_writer(tmp_path):
    from ilgm.session.run_folder import _tmp

    names = {_tmp(tmp_path / "checkpoint.npz").name for _ in range(50)}
    assert len(names) == 50
    assert all(n.startswith(f"checkpoint.npz.{os.getpid()}-") for n in names)
    assert all(n.endswith(".tmp") for n in names)


# -- defect 3: killed before the first checkpoint --------------------------------------------


def _killed_before_first_checkpoint(out, with_meta: bool = True):
    """The folder as a kill between config.toml and the first checkpoint leaves it."""
    session.train(se3_config(), out, progress=False, until=0)
    (out / "checkpoint.npz").unlink()
    shutil.rmtree(out / "weights")
    for p in (out / "log").iterdir():
        p.unlink()
    if not with_meta:
        (out / "run.json").unlink()


def test_folder_killed_before_its_first_checkpoint_resumes(se3_straight, tmp_path):
    out = tmp_path / "early"
    _killed_before_first_checkpoint(out)
    run = session.load_run(out)
    assert run.trials_done == 0
    s = session.resume(out, progress=False)
    assert s.complete and s.trials_done == N_SE3
    _same_run(se3_straight, out)


@pytest.mark.parametrize("with_meta", [True, False])
def test_run_restarts_a_folder_killed_before_its_first_checkpoint(
    se3_straight, tmp_path, with_meta
):
    """`run` into it starts again without --force (nothing is lost: the config alone
    determined it), as a sweep's point does."""
    out = tmp_path / "early"
    _killed_before_first_checkpoint(out, with_meta)
    if not with_meta:
        with pytest.raises(SessionError, match="stopped before it began"):
            session.resume(out, progress=False)
    session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3)
    _same_run(se3_straight, out)


def test_a_started_run_still_needs_force(tmp_path):
    out = tmp_path / "started"
    session.train(se3_config(), out, progress=False, until=5)
    with pytest.raises(SessionError, match="force=True replaces it"):
        session.train(se3_config(), out, progress=False)
    # And a folder with anything else in it is not taken for an unstarted run.
    other = tmp_path / "other"
    _killed_before_first_checkpoint(other)
    (other / "notes.txt").write_text("mine")
    with pytest.raises(SessionError):
        session.train(se3_config(), other, progress=False)
    assert (other / "notes.txt").read_text() == "mine"


def test_resume_checks_the_whole_log_before_training(tmp_path):
    """A damaged log part is named before a single trial is made (before issue 10 resume
    trained to the end, then failed reading it, and had marked the folder complete)."""
    out = tmp_path / "damaged"
    session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3, until=40)
    part = out / "log" / "train-00000017-00000034.parquet"
    part.write_bytes(part.read_bytes()[:200])
    meta = (out / "run.json").read_bytes()
    t0 = time.perf_counter()
    with pytest.raises(SessionError, match="train-00000017-00000034.parquet: log part is damaged"):
        session.resume(out, progress=False)
    assert time.perf_counter() - t0 < 30
    assert (out / "run.json").read_bytes() == meta
    assert session.load_run(out).trials_done == 40
