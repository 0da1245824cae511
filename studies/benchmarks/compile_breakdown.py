"""Where a cold start's compile time goes: numba's ``numba:compile`` events over the bench's
first-trial work (import, then three SE2a learning trials), exclusive and inclusive seconds per
function. Run it with an empty cache, e.g.

    rm -rf /tmp/nc
    NUMBA_CACHE_DIR=/tmp/nc OPENBLAS_NUM_THREADS=1 python studies/benchmarks/compile_breakdown.py

(docs/benchmarks.md, "Cold compile", has its figures)."""

from __future__ import annotations

import time

from numba.core import event


class _CompileTimes(event.Listener):
    """Per dispatcher: compilations, seconds without its callees' compiles, seconds with."""

    def __init__(self) -> None:
        self.stack: list[tuple[str, float, list[float]]] = []
        self.times: dict[str, list[float]] = {}

    def on_start(self, ev) -> None:
        f = ev.data["dispatcher"].py_func
        self.stack.append((f"{f.__module__}.{f.__qualname__}", time.perf_counter(), [0.0]))

    def on_end(self, ev) -> None:
        name, t0, inner = self.stack.pop()
        dt = time.perf_counter() - t0
        if self.stack:
            self.stack[-1][2][0] += dt
        rec = self.times.setdefault(name, [0, 0.0, 0.0])
        rec[0] += 1
        rec[1] += dt - inner[0]
        rec[2] += dt


def main(top: int = 40) -> None:
    listener = _CompileTimes()
    event.register("numba:compile", listener)
    t0 = time.perf_counter()
    from ilgm.bench import _Loop
    from ilgm.config import load_config
    from ilgm.trial import run_trial

    loop = _Loop(load_config("se2a"), run_trial)
    for _ in range(3):
        loop.step()
    total = time.perf_counter() - t0
    rows = sorted(listener.times.items(), key=lambda kv: -kv[1][1])
    print(f"import and three trials: {total:.1f} s")
    print(f"{'excl s':>7} {'incl s':>7} {'n':>3}  function")
    for name, (n, excl, incl) in rows[:top]:
        print(f"{excl:7.2f} {incl:7.2f} {n:3d}  {name}")
    n_compiles = sum(int(r[0]) for r in listener.times.values())
    print(
        f"{len(rows)} functions, {n_compiles} compilations, "
        f"{sum(r[1] for r in listener.times.values()):.1f} s in them"
    )


if __name__ == "__main__":
    main()
