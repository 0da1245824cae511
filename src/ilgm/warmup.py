"""The kernels' one-time compile, done up front and said so: a first start on a machine (or
after any change to the compiled sources) compiles the mechanics for about a minute, and a
user who sees nothing for that long thinks the program hangs. The time is measured apart, so
that no run's training time includes it.

    >>> from ilgm.warmup import compile_kernels
    >>> seconds = compile_kernels()          # doctest: +SKIP  (0.x s once cached)
"""

from __future__ import annotations

import hashlib
import itertools
import sys
import threading
import time
from pathlib import Path
from typing import TextIO

from ilgm._numba_cache import _COMPILED, _PACKAGE, cache_folder, part_cache

__all__ = ["compile_kernels", "kernels_cached"]

MESSAGE = (
    "compiling the kernels once (1-2 minutes on 2 cores; later starts load them from the "
    "cache in {folder}) ..."
)


def _locator_folders(package_dir: Path) -> list[Path]:
    # ilgm._numba_locator's folder for a compiled part (keyed to the code), and numba's own
    # user-wide one, "<name>_<sha1 of its path>" (a numba that ignores the locator variable)
    path_keyed = f"{package_dir.name}_{hashlib.sha1(str(package_dir).encode()).hexdigest()}"
    ours = part_cache(package_dir)
    return [*([ours] if ours is not None else []), cache_folder() / path_keyed]


def kernels_cached() -> bool:
    """Whether compiled code for every compiled part of these sources is in the cache (a
    heuristic on numba's file names: a wrong answer only shows or hides the message)."""
    import os

    if os.environ.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0"):
        return True  # nothing to compile
    for part in _COMPILED:
        folders = _locator_folders(_PACKAGE / part)
        if part in ("motor", "stability") and not any(any(f.glob("*.nbc")) for f in folders):
            return False
    return True


# Experiments whose first trials reach different compiled code: SE1a (the automatic palm
# orientation, no Wrist Rotation layer), SE2a (the table), SE3b (the dowel), SE4 (the location
# code); each in both profiles (their switches take other branches).
WARM_EXPERIMENTS = ("se1a", "se2a", "se3b", "se4")
_WARMED = False  # compile_kernels ran in this process


def _warm_trials() -> None:
    from ilgm.bench import _Loop
    from ilgm.config import load_config
    from ilgm.trial import run_trial

    for profile in ("paper", "original"):
        for name in WARM_EXPERIMENTS:
            loop = _Loop(load_config(name, {"profile": profile}), run_trial)
            for _ in range(2):
                loop.step()
    # The grasp error's two kernels compile on the first trial with two contacts, which a few
    # trials may not reach: called here on a contact set of three.
    import numpy as np

    from ilgm.stability.grasp_error import solved_grasp_error, solved_simulator_cost

    p = np.array([[100.0, 0.0, 0.0], [-100.0, 0.0, 0.0], [0.0, 100.0, 0.0]])
    n = np.ascontiguousarray(-p / 100.0)
    solved_grasp_error(p, n, n.copy(), np.zeros(3), 0.5, 0.1, 1.0, 100.0)
    solved_simulator_cost(p, n, n.copy(), np.zeros(3, dtype=np.bool_), np.zeros(3), 0.1, 1.0)


class _Spinner:
    """A line that turns while the compile runs (only on a terminal; elsewhere one line)."""

    def __init__(self, stream: TextIO, text: str) -> None:
        self.stream, self.text = stream, text
        self.stop = threading.Event()
        self.tty = bool(getattr(stream, "isatty", lambda: False)())
        self.thread = threading.Thread(target=self._run, daemon=True)

    def _run(self) -> None:
        t0 = time.perf_counter()
        for c in itertools.cycle("|/-\\"):
            if self.stop.wait(0.25):
                return
            self.stream.write(f"\r{c} {time.perf_counter() - t0:4.0f} s")
            self.stream.flush()

    def __enter__(self) -> _Spinner:
        self.stream.write(self.text + "\n")
        self.stream.flush()
        if self.tty:
            self.thread.start()
        return self

    def __exit__(self, *exc) -> None:
        self.stop.set()
        if self.tty:
            self.thread.join()
            self.stream.write("\r")


def compile_kernels(
    *, stream: TextIO | None = None, quiet: bool = False, load: bool = False
) -> float:
    """Compile every kernel a session uses, when the cache lacks them; returns the seconds it
    took (0 when cached). Cold, it says so first on ``stream`` (stderr), with a spinner on a
    terminal, and the time at the end. ``load``: also when cached, load them into this
    process (about 2 s), so that the next timed work does not include it (a reproduction's
    worker before its first run)."""
    global _WARMED
    if _WARMED:  # this process has them
        return 0.0
    out = sys.stderr if stream is None else stream
    cold = not kernels_cached()
    if not cold and not load:  # a warm start: the first trials load them in about a second
        return 0.0
    t0 = time.perf_counter()
    if cold and not quiet:
        with _Spinner(out, MESSAGE.format(folder=cache_folder())):
            _warm_trials()
    else:
        _warm_trials()
    seconds = time.perf_counter() - t0
    _WARMED = True
    if cold and not quiet:
        print(f"compiled the kernels in {seconds:.0f} s (not counted as training time)", file=out)
    return seconds
