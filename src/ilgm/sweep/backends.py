"""The engines that run a sweep's points (DESIGN, "Beyond one machine"): joblib's process
pool on this machine, a Dask cluster or a Ray cluster beyond it. Each yields the points'
results as they finish; the engines do all the scheduling, none is done here.

Dask and Ray are imported only when asked for, so neither is needed for local sweeps.
"""

from __future__ import annotations

import contextlib
import logging
import re
from collections.abc import Iterator, Sequence
from typing import Any

from ilgm.signals import held
from ilgm.sweep.grid import SweepError
from ilgm.sweep.point import PointTask, run_point

__all__ = ["BACKENDS", "check_backend", "execute"]

BACKENDS = ("joblib", "dask", "ray")
_INSTALL = {
    "joblib": "pip install joblib",
    "dask": "pip install 'dask[distributed]'",
    "ray": "pip install ray",
}


def check_backend(backend: str, scheduler: str | None) -> None:
    """Raise SweepError now, before anything runs, if the engine cannot be used."""
    if backend not in BACKENDS:
        raise SweepError(f"backend {backend!r}: choose one of {', '.join(BACKENDS)}")
    if scheduler is not None and backend == "joblib":
        raise SweepError("--scheduler joins a cluster: use it with --backend dask or ray")
    module = {"joblib": "joblib", "dask": "distributed", "ray": "ray"}[backend]
    try:
        __import__(module)
    except ImportError:
        raise SweepError(
            f"backend {backend} needs {module}, which is not installed ({_INSTALL[backend]})"
        ) from None


def _failure(task: PointTask, e: BaseException, why: str | None = None) -> dict[str, Any]:
    # The engine lost the task (a worker died, a cluster went away): as run_point's own.
    return {
        "key": task.key,
        "params": dict(task.params),
        "seed": task.seed,
        "status": "failed",
        "error": why or f"{type(e).__name__}: {e}",
    }


def _local_workers(jobs: int | None, n_tasks: int) -> int:
    from joblib import cpu_count  # loky's: honours CPU affinity and container quotas

    return max(1, min(n_tasks, jobs or cpu_count()))


# A point in flight at this many pool breaks runs alone next, so that a death is its own.
_SUSPECT_AFTER = 2


def _joblib(tasks: Sequence[PointTask], jobs: int | None) -> Iterator[dict[str, Any]]:
    """Local processes (loky, joblib's). One worker: the points run in this process. A
    worker that dies (an OOM kill, a SIGKILL) breaks the pool and every point in flight with
    it: those are run again (each resumes from its checkpoint) in a fresh pool; a point in
    flight at a second break runs alone, and if its worker dies then, it is the one: it is
    recorded as failed with the reason, and every other point still finishes."""
    workers = _local_workers(jobs, len(tasks))
    if workers == 1:
        for t in tasks:
            yield run_point(t)
        return
    try:
        yield from _loky(tasks, jobs)
    except BaseException:  # a stop (GeneratorExit when the sweep closes us), or a crash
        from ilgm.signals import stop_workers

        stop_workers()  # as the signal policy stops them: SIGTERM (they checkpoint), SIGKILL
        raise
    _release_pool()


def _release_pool() -> None:
    """The pool shut down once the sweep is done (its workers idle). loky's executor is one a
    process, and joblib's Parallel reuses it expecting its own kind: left up, a joblib run
    in the same process after a sweep (a reproduction) failed with "'_ReusablePoolExecutor'
    object has no attribute '_temp_folder_manager'"; shut down, joblib makes its own."""
    import sys

    module = sys.modules.get("joblib.externals.loky.reusable_executor")
    executor = getattr(module, "_executor", None) if module is not None else None
    if executor is not None and not hasattr(executor, "_temp_folder_manager"):
        executor.shutdown(wait=True)


def _loky(tasks: Sequence[PointTask], jobs: int | None) -> Iterator[dict[str, Any]]:
    from concurrent.futures import as_completed

    from joblib.externals.loky import get_reusable_executor

    breaks = {t.key: 0 for t in tasks}
    queue = list(tasks)
    while queue:
        suspects = [t for t in queue if breaks[t.key] >= _SUSPECT_AFTER]
        normal = [t for t in queue if breaks[t.key] < _SUSPECT_AFTER]
        queue = []
        for t in suspects:
            executor = get_reusable_executor(max_workers=1)
            try:
                yield executor.submit(run_point, t).result()
            except Exception as e:
                yield _failure(t, e, f"its worker died alone running it ({_died(e)})")
        if not normal:
            continue
        executor = get_reusable_executor(max_workers=_local_workers(jobs, len(normal)))
        futures = {executor.submit(run_point, t): t for t in normal}
        for future in as_completed(futures):
            t = futures[future]
            try:
                yield future.result()
            except Exception:  # run_point never raises: the pool broke under it
                breaks[t.key] += 1
                queue.append(t)


def _died(e: BaseException) -> str:
    text = " ".join(str(e).split())
    m = re.search(r"exit codes?: \{?\s*([^}]*)\}?", text)
    codes = m.group(1) if m else ""
    if "-9" in codes or "SIGKILL" in text:
        return "killed by SIGKILL: out of memory?"
    return f"{type(e).__name__}{': ' + text[:120] if text else ''}"


def _dask(
    tasks: Sequence[PointTask], scheduler: str | None, jobs: int | None
) -> Iterator[dict[str, Any]]:
    from distributed import Client, LocalCluster, as_completed

    cluster = client = None
    try:
        if scheduler is None:
            # The start held from the stop signals (ilgm.signals): one cut halfway left the
            # nannies' half-started workers to the interpreter's exit, with their tracebacks.
            with held():
                # One thread per worker process: the trial code is single-threaded
                # numpy/numba, and processes keep the workers' numba kernels and GIL apart.
                cluster = LocalCluster(
                    n_workers=_local_workers(jobs, len(tasks)),
                    threads_per_worker=1,
                    processes=True,
                    dashboard_address=None,
                    # CRITICAL: a worker still in its handshake when a stop closes the
                    # cluster logs its failed heartbeat as an ERROR with a traceback (a race
                    # in distributed's shutdown, the workers stopped all the same); a point's
                    # own error comes back through its future.
                    silence_logs=logging.CRITICAL,
                )
        client = Client(cluster if cluster is not None else scheduler)
        futures = client.map(run_point, list(tasks), pure=False)
        task_of = {f.key: t for f, t in zip(futures, tasks, strict=True)}
        for future in as_completed(futures):
            try:
                yield future.result()
            except Exception as e:
                yield _failure(task_of[future.key], e)
    finally:
        # On a stop too (the sweep closes this generator before it tables what finished):
        # the workers we started are stopped, not left to outlive us; a joined cluster's
        # workers are its own (our points on it are cancelled with the client).
        with held():
            if client is not None:
                with contextlib.suppress(Exception):
                    client.close(timeout=10)
            if cluster is not None:
                with contextlib.suppress(Exception):
                    cluster.close(timeout=10)


def _ray(
    tasks: Sequence[PointTask], scheduler: str | None, jobs: int | None
) -> Iterator[dict[str, Any]]:
    import ray

    started = False
    try:
        if not ray.is_initialized():
            with held():  # as Dask's: a local Ray's start not cut halfway by a stop
                if scheduler is None:
                    ray.init(
                        num_cpus=_local_workers(jobs, len(tasks)),
                        include_dashboard=False,
                        logging_level=logging.WARNING,
                    )
                else:
                    ray.init(address=scheduler, logging_level=logging.WARNING)
                started = True
        # One CPU per point; no retries: a point re-run must be asked for (it resumes).
        remote = ray.remote(num_cpus=1, max_retries=0)(run_point)
        refs = [remote.remote(t) for t in tasks]
        task_of = dict(zip(refs, tasks, strict=True))
        pending = list(refs)
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                try:
                    yield ray.get(ref)
                except Exception as e:
                    yield _failure(task_of[ref], e)
    finally:
        if started:  # a local Ray's processes stopped (a joined cluster's are its own)
            with held(), contextlib.suppress(Exception):
                ray.shutdown()


def execute(
    tasks: Sequence[PointTask],
    backend: str = "joblib",
    scheduler: str | None = None,
    jobs: int | None = None,
) -> Iterator[dict[str, Any]]:
    """Run ``run_point`` on every task through ``backend``; yield each result as it comes.

    joblib: a local process pool of ``jobs`` workers (default one per core).
    dask: ``scheduler`` (``tcp://host:8786``) joins a running cluster, else a LocalCluster of
    ``jobs`` single-threaded worker processes is started and closed again.
    ray: ``scheduler`` (``auto``, ``host:6379``, ``ray://host:10001``) joins a cluster, else a
    local Ray of ``jobs`` CPUs is started and shut down again.
    """
    check_backend(backend, scheduler)
    if not tasks:
        return iter(())
    if backend == "joblib":
        return _joblib(tasks, jobs)
    if backend == "dask":
        return _dask(tasks, scheduler, jobs)
    return _ray(tasks, scheduler, jobs)
