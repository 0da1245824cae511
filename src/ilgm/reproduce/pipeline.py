"""``reproduce``: run the selected experiments (in parallel), measure every claim, draw the
figures and write the report.

Output folder layout::

    OUT/run.json            the command, seeds, budgets, machine, versions, wall times
    OUT/measurements.json   one record per claim (see claims.RECORD_KEYS)
    OUT/ceiling.json        the ceiling diagnostic per run (ceiling.Ceiling.to_dict)
    OUT/ablation/*.json     ablations to show in the report (copied in; `ilgm ablate`'s
                            ablation.json and its .png beside it), read by --report-only too
    OUT/baselines/*/        `ilgm baselines` output folders to show in the report (copied
                            in: results.json, curves.png), read by --report-only too
    OUT/report.html         figures beside the paper's captions, the table, the differences
    OUT/figures/*.png
    OUT/runs/<key>-seed<S>/ the run folders (config, log, weights, tests)
    OUT/extras/<key>-seed<S>/<test>.npz   per-trial quantities the logs do not keep

The pipeline is split by concept: the runs and their orchestration here (``reproduce``);
what is measured and drawn in ``measures``; the output folder, its lock and the staged
results swapped in, in ``out_folder``; run.json's records and provenance in ``run_meta``;
the report built after the runs, and ``rebuild``, in ``results``. This module keeps their
names where callers import them.
"""

from __future__ import annotations

import os
import shutil
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import replace
from pathlib import Path
from typing import Any

from ilgm import bounds
from ilgm.provenance import code_commit, source_digest
from ilgm.reproduce.measures import (  # noqa: F401  (this module's old names)
    COMPARISONS,
    EXPERIMENTS,
    _observe,
    draw,
    measure,
)
from ilgm.reproduce.out_folder import (  # noqa: F401  (this module's old names)
    _REPLACED,
    _RERUN,
    _STAGING,
    FIGURES,
    STAGED_FILES,
    TOOL,
    ReproduceError,
    _check_ours,
    _one_writer,
    _pid_alive,
    _prepare,
    _swap_in,
    _swap_runs,
    _tidy,
    _write_json,
)
from ilgm.reproduce.results import (  # noqa: F401  (this module's old names)
    Reproduction,
    _ceilings,
    _load_data,
    _physics,
    _rebuild,
    _report,
    _report_staged,
    rebuild,
)
from ilgm.reproduce.run_meta import (  # noqa: F401  (this module's old names)
    _budget_dict,
    _finished,
    _kept_outcomes,
    _machine,
    _now,
    _outcomes_from_meta,
    _record_provenance,
    _versions,
)
from ilgm.reproduce.runner import RunOutcome, run_all
from ilgm.reproduce.specs import FULL, Budget, RunSpec

__all__ = ["COMPARISONS", "EXPERIMENTS", "ReproduceError", "Reproduction", "rebuild", "reproduce"]


def parse_only(only: str | Sequence[str] | None) -> list[str]:
    """Experiment keys from ``--only`` ("se2a,se3b"; "se3" means both SE3 runs, "se2" both)."""
    if only is None:
        return list(EXPERIMENTS)
    items = only.split(",") if isinstance(only, str) else list(only)
    keys: list[str] = []
    for raw in items:
        k = raw.strip().lower()
        if not k:
            continue
        group = [e for e in EXPERIMENTS if e.startswith(k)] if k in ("se1", "se2", "se3") else [k]
        for g in group:
            if g not in EXPERIMENTS:
                raise ReproduceError(
                    f"unknown experiment {raw.strip()!r} (known: {', '.join(EXPERIMENTS)})"
                )
            if g not in keys:
                keys.append(g)
    if not keys:
        raise ReproduceError("--only names no experiment")
    return [k for k in EXPERIMENTS if k in keys]  # the paper's order


def reproduce(
    out: str | os.PathLike[str] = "reproduction",
    *,
    budget: Budget = FULL,
    seeds: int = 1,
    only: str | Sequence[str] | None = None,
    jobs: int = 2,
    command: str | None = None,
    log: Callable[[str], None] = print,
    overrides: Mapping[str, str] | None = None,
    physics: int | None = None,
    ceilings: bool = True,
) -> Reproduction:
    """Run the selected experiments with ``seeds`` seeds (0..seeds-1) at ``budget``, measure
    every claim, draw the figures (from seed 0) and write run.json, measurements.json and
    report.html into ``out`` (the last two atomically, at the end). ``overrides``: tags or
    switches set in every run on top of its experiment's (``{"profile": "original"}``:
    ``--profile``, ``--set``); checked before anything runs. ``physics``: the lift test in
    MuJoCo too (``--physics N``), with N random contact trials an experiment. ``ceilings``
    False leaves the ceiling diagnostic out (a study that reads only the claims: under
    successModel physics it costs as much as the runs)."""
    t0 = time.perf_counter()
    keys = parse_only(only)
    try:
        bounds.count(seeds, "seeds")
        bounds.count(jobs, "jobs")
    except bounds.BoundError as e:
        raise ReproduceError(f"--{e}") from None
    extra = tuple((str(k), str(v)) for k, v in (overrides or {}).items())
    seed_list = list(range(seeds))
    specs: list[RunSpec] = [
        replace(s, overrides=s.overrides + extra) if extra else s
        for seed in seed_list
        for k in keys
        for s in EXPERIMENTS[k].runs(budget, seed)
    ]
    if extra:
        from ilgm.config import load_config

        for s in {(s.config, s.overrides) for s in specs}:  # a bad value stops it here
            load_config(s[0], dict(s[1]), override_source="--set")
    out = Path(out)
    with _one_writer(out):
        kept = _kept_outcomes(out, keys, seed_list, budget, dict(extra))
        finished = _finished(out)
        _prepare(out)
        work = out / _RERUN if finished else None  # where the runs go (see _RERUN)
        try:
            return _reproduce(
                out, work, kept, keys, seed_list, specs, budget, jobs, command, log, extra,
                physics, ceilings, t0,
            )  # fmt: skip
        finally:
            if work is not None:
                shutil.rmtree(work, ignore_errors=True)


def _reproduce(
    out, work, kept, keys, seed_list, specs, budget, jobs, command, log, extra, physics,
    ceilings, t0,
) -> Reproduction:  # fmt: skip
    root = out if work is None else work  # the runs' and extras' folder
    if work is not None:
        (work / "runs").mkdir(parents=True)
        (work / "extras").mkdir()
    if kept:
        log(
            f"{TOOL}: keeping the earlier results of "
            f"{', '.join(sorted({o.spec.experiment for o in kept}))} in {out} "
            "(--only adds to them)"
        )
    meta: dict[str, Any] = {
        "tool": TOOL,
        "command": command or f"{TOOL} (Python API)",
        "status": "running",
        "started": _now(),
        "experiments": keys,
        "seeds": seed_list,
        "budget": _budget_dict(budget),
        "jobs": jobs,
        "overrides": dict(extra),
        "runs": [s.to_dict() for s in specs],
        "machine": _machine(),
        "versions": _versions(),
        "source_sha256": source_digest(),
        "commit": code_commit(),
    }
    if physics is not None:
        meta["physics"] = int(physics)
    if not ceilings:
        meta["ceilings"] = False
    # "running" where the runs are: the previous run.json, complete, stays until the
    # new result is swapped in whole
    _write_json(root / "run.json", meta)
    total_trials = sum(s.trials for s in specs)
    log(
        f"{TOOL}: {len(specs)} runs ({total_trials} training trials), {budget.describe()}; "
        f"seeds {', '.join(map(str, seed_list))}; {jobs} jobs -> {out}"
    )

    def done(o: RunOutcome, k: int, n: int) -> None:
        status = (
            f"{o.trials} trials, train success {100 * o.train_success:.1f}%"
            if o.ok
            else f"FAILED: {(o.error or '').splitlines()[0]}"
        )
        log(
            f"[{k}/{n}] {o.spec.folder}: {o.wall_s:.1f} s (train {o.train_s:.1f} s, tests "
            f"{o.test_s:.1f} s); {status}"
        )

    from ilgm.warmup import compile_kernels

    # Compiled here, once, before the workers start: no run's training time includes it (the
    # workers load the compiled code from the cache).
    meta["compile_s"] = round(compile_kernels(stream=_LogStream(log)), 2)
    t_runs = time.perf_counter()
    outcomes = run_all(specs, root / "runs", root / "extras", jobs=jobs, on_done=done)
    runs_s = time.perf_counter() - t_runs
    if kept:
        outcomes = kept + list(outcomes)
        earlier = {o.spec.experiment for o in kept}
        keys = [k for k in EXPERIMENTS if k in keys or k in earlier]
        meta["experiments"] = keys
        meta["runs"] = [o.spec.to_dict() for o in outcomes]
        meta["kept_from_earlier"] = sorted(o.spec.folder for o in kept)
    return _report(out, meta, outcomes, keys, seed_list, budget, log, t0, runs_s, work=work)


class _LogStream:
    """A text stream onto ``log`` (the compile message goes where the progress lines go)."""

    def __init__(self, log: Callable[[str], None]) -> None:
        self.log, self.buf = log, ""

    def write(self, text: str) -> int:
        self.buf += text.replace("\r", "")
        while "\n" in self.buf:
            line, self.buf = self.buf.split("\n", 1)
            if line.strip():
                self.log(line)
        return len(text)

    def flush(self) -> None:
        pass

    def isatty(self) -> bool:
        return False
