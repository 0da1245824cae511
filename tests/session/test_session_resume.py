"""Determinism and resumption: same seed, same log bit for bit; stop-and-resume (by a trial
limit, by a callback's KeyboardInterrupt, by a real SIGINT, after a crash past a checkpoint)
equals a run made straight through."""

from __future__ import annotations

import os
import shutil
import signal

import numpy as np
import pytest
from session_helpers import CKPT_SE3, N_SE3, assert_same_weights, se3_config, weights_of

from ilgm import session
from ilgm.config import load_config


class StopAt(session.Callback):
    """Raises KeyboardInterrupt after trial index ``k - 1`` (k trials done), as Ctrl-C would."""

    def __init__(self, k: int) -> None:
        self.k = k

    def on_trial(self, record) -> None:
        if record.trial + 1 == self.k:
            raise KeyboardInterrupt


class SigintAt(session.Callback):
    """Sends this process a real SIGINT after ``k`` trials."""

    def __init__(self, k: int) -> None:
        self.k = k

    def on_trial(self, record) -> None:
        if record.trial + 1 == self.k:
            os.kill(os.getpid(), signal.SIGINT)


def test_same_seed_same_log_bit_for_bit(se3_straight, tmp_path):
    out = tmp_path / "again"
    session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3)
    a, b = session.read_trial_log(se3_straight), session.read_trial_log(out)
    assert a.num_rows == N_SE3
    assert a.equals(b)
    assert_same_weights(weights_of(se3_straight), weights_of(out))


def test_another_seed_another_log(se3_straight, tmp_path):
    out = tmp_path / "other"
    session.train(se3_config(trials=30, seed=12), out, progress=False)
    a = session.read_trial_log(se3_straight).slice(0, 30)
    assert not a.equals(session.read_trial_log(out))


def test_checkpoint_interval_does_not_change_the_log(se3_straight, tmp_path):
    out = tmp_path / "every50"
    session.train(se3_config(), out, progress=False, checkpoint_every=50)
    assert session.read_trial_log(se3_straight).equals(session.read_trial_log(out))


@pytest.mark.parametrize("stops", [(23,), (17, 34, 61)])
def test_until_then_resume_equals_straight(se3_straight, tmp_path, stops):
    # 23 and 61 fall inside a reach (MAXROTATE 5), 34 inside a condition's second reach.
    out = tmp_path / "stopped"
    s = session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3, until=stops[0])
    assert (s.status, s.trials_done) == ("stopped", stops[0])
    assert not (out / "weights.npz").exists()
    for k in stops[1:]:
        s = session.resume(out, progress=False, until=k)
        assert (s.status, s.trials_done) == ("stopped", k)
    s = session.resume(out, progress=False)
    assert s.status == "complete" and s.trials_done == N_SE3
    assert session.read_trial_log(se3_straight).equals(session.read_trial_log(out))
    assert_same_weights(weights_of(se3_straight), weights_of(out))
    # Weight snapshots too (weightSave 30).
    for name in ("trial-00000030.npz", "trial-00000060.npz", "trial-00000090.npz"):
        a = np.load(se3_straight / "weights" / name)
        b = np.load(out / "weights" / name)
        assert_same_weights(dict(a), dict(b))


def test_keyboard_interrupt_from_a_callback_checkpoints_and_resumes(se3_straight, tmp_path):
    out = tmp_path / "interrupted"
    s = session.train(
        se3_config(), out, progress=False, checkpoint_every=CKPT_SE3, callbacks=[StopAt(41)]
    )
    assert (s.status, s.trials_done) == ("interrupted", 41)
    assert session.load_run(out).meta["status"] == "interrupted"
    assert session.read_trial_log(out).num_rows == 41  # logged up to the interruption
    session.resume(out, progress=False)
    assert session.read_trial_log(se3_straight).equals(session.read_trial_log(out))
    assert_same_weights(weights_of(se3_straight), weights_of(out))


def test_real_sigint_stops_at_the_trial_boundary(se3_straight, tmp_path):
    out = tmp_path / "sigint"
    handler = signal.getsignal(signal.SIGINT)
    s = session.train(se3_config(), out, progress=False, callbacks=[SigintAt(12)])
    assert signal.getsignal(signal.SIGINT) is handler  # restored
    assert (s.status, s.trials_done) == ("interrupted", 12)
    session.resume(out, progress=False)
    assert session.read_trial_log(se3_straight).equals(session.read_trial_log(out))


def test_resume_after_a_crash_past_the_checkpoint(se3_straight, tmp_path):
    """A run killed after writing a log part but before its checkpoint: resume drops the
    part and the temporary files, and logs those trials once."""
    out = tmp_path / "crashed"
    session.train(se3_config(), out, progress=False, checkpoint_every=CKPT_SE3, until=34)
    log = out / "log"
    shutil.copy(log / "train-00000017-00000034.parquet", log / "train-00000034-00000051.parquet")
    (log / "train-00000051-00000068.parquet.tmp").write_bytes(b"half a file")
    session.resume(out, progress=False)
    assert not list(out.rglob("*.tmp"))
    assert session.read_trial_log(se3_straight).equals(session.read_trial_log(out))


def test_resume_a_complete_run_does_nothing(se3_straight, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(se3_straight, out)
    s = session.resume(out, progress=False)
    assert s.complete and s.session_trials == 0
    assert session.read_trial_log(out).equals(session.read_trial_log(se3_straight))


def test_without_wrist_rotation_layer(tmp_path):
    """SE1a (no R layer, MAXREACH and MAXROTATE N/A): one trial per reach and per condition
    presentation; resume equals straight through."""
    cfg = load_config("se1a", {"MAXBABBLE": 40, "seed": 5})
    a, b = tmp_path / "a", tmp_path / "b"
    session.train(cfg, a, progress=False, checkpoint_every=15)
    session.train(cfg, b, progress=False, checkpoint_every=15, until=22)
    session.resume(b, progress=False)
    la, lb = session.read_trial_log(a), session.read_trial_log(b)
    assert la.equals(lb)
    assert_same_weights(weights_of(a), weights_of(b))
    rows = la.to_pylist()
    assert [r["visit"] for r in rows] == list(range(40))
    assert all(r["reach"] == 0 and r["attempt"] == 0 for r in rows)
    assert all(r["r_index"] is None and r["r_bank"] is None for r in rows)
