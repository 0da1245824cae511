"""One signal policy for every command (issue 25): SIGINT, SIGTERM and SIGHUP end a command
the same way, with one line saying what was kept and how to go on, and with the worker
processes it started (joblib's loky pool) stopped, not left as orphans.

Outside a training or test loop (which turns these signals into a checkpointed stop at the
next trial, ``session.loop``), ``stop_on_signals`` makes each of them raise ``Stopped``, a
``KeyboardInterrupt``: the code in between cleans up as it does for Ctrl-C (atomic writes
remove their temporary files, staged results are not swapped in). Only the first signal
raises; later ones, while that stop is being cleaned up, are ignored so that the cleanup is
not cut short (SIGKILL remains for a process that must die now).
"""

from __future__ import annotations

import contextlib
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator

# Ctrl-C; a scheduler's or `kill`'s stop; the terminal closed (ssh dropped, tmux killed).
STOP_SIGNALS = tuple(
    getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)
)


class Stopped(KeyboardInterrupt):
    """A stop asked by signal ``signum``; the exit status is 128 + signum (130 for Ctrl-C,
    143 for SIGTERM, 129 for SIGHUP)."""

    def __init__(self, signum: int = signal.SIGINT) -> None:
        super().__init__(signal_name(signum))
        self.signum = int(signum)


def signal_name(signum: int) -> str:
    try:
        return signal.Signals(signum).name
    except ValueError:
        return f"signal {signum}"


def exit_status(e: BaseException) -> int:
    return 128 + (e.signum if isinstance(e, Stopped) else int(signal.SIGINT))


@contextlib.contextmanager
def stop_on_signals() -> Iterator[None]:
    """While inside: SIGINT, SIGTERM and SIGHUP raise ``Stopped`` (the first one; later ones
    are ignored while it unwinds). Signal handlers exist only in the main thread; elsewhere
    this does nothing."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    first: list[int] = []

    def handler(signum, frame):
        if not first:
            first.append(signum)
            raise Stopped(signum)

    previous = {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)


def in_worker() -> bool:
    """Is this a worker process of a pool (loky, multiprocessing), not the command itself?"""
    import multiprocessing

    return multiprocessing.parent_process() is not None


def stop_workers(grace_s: float = 3.0) -> list[int]:
    """Stop the loky pool's workers, if this process started any: SIGTERM first (a worker in
    a training or test loop checkpoints at its next trial), SIGKILL after ``grace_s``; wait
    until they are gone. Returns the workers' process ids."""
    module = sys.modules.get("joblib.externals.loky.reusable_executor")
    executor = getattr(module, "_executor", None) if module is not None else None
    if executor is None:
        return []
    procs = list((getattr(executor, "_processes", None) or {}).values())
    pids = [p.pid for p in procs if p.pid is not None]
    for pid in pids:
        with contextlib.suppress(OSError):
            os.kill(pid, signal.SIGTERM)
    deadline = time.monotonic() + grace_s
    while time.monotonic() < deadline and any(p.is_alive() for p in procs):
        time.sleep(0.05)
    # kill_workers: SIGKILL whatever is left, and the pool is not reused by a later call
    with contextlib.suppress(Exception):
        executor.shutdown(wait=False, kill_workers=True)
    deadline = time.monotonic() + grace_s
    while time.monotonic() < deadline and any(p.is_alive() for p in procs):
        time.sleep(0.05)
    return pids


@contextlib.contextmanager
def deferred() -> Iterator[None]:
    """The stop signals held back while inside (a few renames that must happen together):
    one that arrives is delivered, and acted on, when the block ends."""
    can = threading.current_thread() is threading.main_thread() and hasattr(
        signal, "pthread_sigmask"
    )
    if not can:
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, STOP_SIGNALS)
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


@contextlib.contextmanager
def held() -> Iterator[None]:
    """The stop signals recorded, not acted on, while inside (a cluster's start or close,
    which a stop cut halfway would leave as processes nobody stops); the first one is
    delivered again, to the handler in place before, when the block ends. Unlike
    ``deferred`` (a signal mask: the main thread's alone) this holds the signals that the
    engine's own threads receive too, Python running every handler in the main thread."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    got: list[int] = []

    def handler(signum, frame):
        if not got:
            got.append(signum)

    previous = {sig: signal.signal(sig, handler) for sig in STOP_SIGNALS}
    try:
        yield
    finally:
        for sig, old in previous.items():
            signal.signal(sig, old)
        if got:
            signal.raise_signal(got[0])
