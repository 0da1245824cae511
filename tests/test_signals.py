"""One signal policy for every command (issue 25, class 3): SIGINT, SIGTERM and SIGHUP end a
command with one line saying what was kept and how to go on; a test interrupted leaves its
partial log marked partial, never taken silently as "the latest test". (The kill test of
`reproduce` with its workers is tests/reproduce/test_kill_reproduce.py.)"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

from ilgm import session
from ilgm.config import load_config
from ilgm.session import Callback


def test_every_stop_signal_raises_one_stop():
    from ilgm.signals import STOP_SIGNALS, Stopped, stop_on_signals

    assert {signal.SIGINT, signal.SIGTERM, signal.SIGHUP} <= set(STOP_SIGNALS)
    before = {s: signal.getsignal(s) for s in STOP_SIGNALS}
    for sig in (signal.SIGTERM, signal.SIGHUP, signal.SIGINT):
        with pytest.raises(Stopped) as e, stop_on_signals():
            try:
                os.kill(os.getpid(), sig)
                pytest.fail("no stop")
            finally:
                # a second signal while the first one's stop unwinds: ignored, not raised
                os.kill(os.getpid(), signal.SIGTERM)
        assert e.value.signum == sig
        assert isinstance(e.value, KeyboardInterrupt)  # the code between cleans up as for ^C
    assert {s: signal.getsignal(s) for s in STOP_SIGNALS} == before


def test_held_signals_are_acted_on_when_the_block_ends():
    """``held`` (a cluster's start, the results' swap): a stop signal inside is recorded and
    raised once the block is done, even when another thread takes it (a signal mask, as
    ``deferred`` uses, holds the main thread's alone; joblib's and Dask's threads took it)."""
    import threading
    import time

    from ilgm.signals import Stopped, held, stop_on_signals

    done = []
    with pytest.raises(Stopped) as e, stop_on_signals():
        with held():
            t = threading.Thread(target=lambda: os.kill(os.getpid(), signal.SIGTERM))
            t.start()
            t.join()
            time.sleep(0.05)  # the handler has run by now: recorded, not raised
            done.append("the block finished")
    assert done == ["the block finished"] and e.value.signum == signal.SIGTERM


def test_the_loop_takes_sighup_as_its_stop():
    from ilgm.session.loop import STOP_SIGNALS

    assert signal.SIGHUP in STOP_SIGNALS  # `run` and `test` checkpoint on it too


class _StopAt(Callback):
    """Ctrl-C at trial k, as the loop's dispatcher sees it."""

    def __init__(self, k: int) -> None:
        self.k = k

    def on_trial(self, record) -> None:
        if record.trial + 1 == self.k:
            raise KeyboardInterrupt


@pytest.fixture(scope="module")
def trained(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("signals") / "run"
    session.train(load_config("se1a", {"MAXBABBLE": 60, "seed": 3}), out, progress=False)
    return out


def test_partial_tests_are_marked_and_never_the_latest(trained: Path, tmp_path: Path):
    import shutil

    run = tmp_path / "run"
    shutil.copytree(trained, run)
    partial = session.test(run, 40, name="cut", callbacks=[_StopAt(7)])
    assert not partial.complete and partial.trials == 7
    from ilgm.session.run_folder import latest_test, read_test_log

    with pytest.raises(session.SessionError, match=r"no complete test log, only cut \(partial"):
        latest_test(run)
    done = session.test(run, 12, name="full")
    os.utime(run / "tests" / "cut.parquet")  # the partial one the newer: still not taken
    assert latest_test(run) == "full"
    assert read_test_log(run).num_rows == done.trials == 12
    text = str(session.summarize(run))
    assert "cut (partial: 7 of 40 trials)" in text and "full," not in text
    assert "full" in text.splitlines()[-1]


def test_physics_takes_the_latest_complete_test(trained: Path, tmp_path: Path):
    pytest.importorskip("mujoco")
    import shutil

    from ilgm.physics.run import physics_run

    run = tmp_path / "run"
    shutil.copytree(trained, run)
    session.test(run, 5, name="full")
    session.test(run, 40, name="cut", callbacks=[_StopAt(3)])
    assert physics_run(run, limit=1).test == "full"


def test_cli_test_on_sighup_keeps_a_marked_partial_log(trained: Path, tmp_path: Path):
    """The signal is sent from inside at trial 30 (no race with the start-up), as a closed
    terminal would: before, the process died of it (rc -1) with nothing written."""
    import shutil

    run = tmp_path / "run"
    shutil.copytree(trained, run)
    script = textwrap.dedent(
        f"""
        import os, signal, sys
        from ilgm.session import loop
        step = loop.TestLoop.step
        def at_30(self):
            if self.trial == 30:
                os.kill(os.getpid(), signal.SIGHUP)
            return step(self)
        loop.TestLoop.step = at_30
        from ilgm.cli import main
        sys.exit(main(["test", {str(run)!r}, "--trials", "100000", "--quiet", "--name", "t"]))
        """
    )
    p = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    err = p.stderr.strip().splitlines()
    assert p.returncode == 130, (p.returncode, p.stderr)
    assert len(err) == 1 and "Traceback" not in p.stderr, p.stderr
    assert err[0].startswith("ilgm test: stopped at trial 31 of 100000: the partial log")
    assert "marked partial" in err[0] and f"ilgm test {run}" in err[0]
    meta = json.loads((run / "tests" / "t.json").read_text(encoding="utf-8"))
    assert meta["complete"] is False and meta["trials"] == 31
