"""Everything after a reproduction's runs: the runs' data loaded, claims measured, figures,
ceilings and the physics check, the report written into the staging folder and swapped in;
``rebuild`` does it again from a finished reproduction (``--report-only``).
"""

from __future__ import annotations

import json
import os
import shutil
import time
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from ilgm.reproduce.base import Figure
from ilgm.reproduce.data import RunData
from ilgm.reproduce.measures import (
    EXPERIMENTS,
    draw,
    measure,
)
from ilgm.reproduce.out_folder import (
    _STAGING,
    FIGURES,
    TOOL,
    ReproduceError,
    _one_writer,
    _swap_in,
    _tidy,
    _write_json,
)
from ilgm.reproduce.run_meta import (
    _now,
    _outcomes_from_meta,
    _record_provenance,
)
from ilgm.reproduce.runner import RunOutcome
from ilgm.reproduce.specs import Budget


@dataclass
class Reproduction:
    """What ``reproduce`` wrote and measured."""

    out: Path
    records: list[dict[str, Any]]
    figures: list[Figure]
    outcomes: list[RunOutcome]
    wall_s: float

    @property
    def report(self) -> Path:
        return self.out / "report.html"

    @property
    def measurements(self) -> Path:
        return self.out / "measurements.json"


def _report(
    out: Path,
    meta: dict[str, Any],
    outcomes: Sequence[RunOutcome],
    keys: Sequence[str],
    seed_list: Sequence[int],
    budget: Budget,
    log: Callable[[str], None],
    t0: float,
    runs_s: float,
    rebuilt: bool = False,
    work: Path | None = None,
) -> Reproduction:
    """Measure, draw and write: everything after the runs, staged (``STAGED_FILES``) and
    swapped in when complete; ``work``: a rerun's runs and extras, swapped in with them."""
    stage = out / f"{_STAGING}{os.getpid()}"
    shutil.rmtree(stage, ignore_errors=True)
    (stage / FIGURES).mkdir(parents=True)
    try:
        return _report_staged(
            out, stage, meta, outcomes, keys, seed_list, budget, log, t0, runs_s, rebuilt, work
        )
    finally:
        shutil.rmtree(stage, ignore_errors=True)


def _load_data(
    out: Path, outcomes: Sequence[RunOutcome], seed_list: Sequence[int], work: Path | None = None
):
    """Every run's test logs and extras (a rerun's from ``work``, the runs it kept from
    ``out``); a damaged file is named, with what to do."""
    import zipfile

    from ilgm.session import SessionError

    data: dict[int, dict[str, RunData]] = {s: {} for s in seed_list}
    for o in outcomes:
        root = work if work is not None and o.run_dir.parent == work / "runs" else out
        try:
            data[o.spec.seed][o.spec.key] = RunData.load(
                o.spec,
                o.run_dir,
                root / "extras",
                ok=o.ok,
                error=o.error,
                train_s=o.train_s,
                test_s=o.test_s,
                train_success=o.train_success,
            )
        except (zipfile.BadZipFile, EOFError, OSError, ValueError, KeyError, SessionError) as e:
            folder = out / "extras" / o.spec.folder
            bad = [p for p in sorted(folder.glob("*.npz")) if not zipfile.is_zipfile(p)]
            where = getattr(e, "filename", None) or (bad[0] if bad else o.run_dir)
            raise ReproduceError(
                f"{where}: cannot read run {o.spec.folder}'s test data "
                f"({type(e).__name__}: {' '.join(str(e).split())[:160]}); the previous report "
                f"is kept; rerun that experiment (--only {o.spec.experiment}) to make it again"
            ) from None
    return data


def _report_staged(
    out: Path,
    stage: Path,
    meta: dict[str, Any],
    outcomes: Sequence[RunOutcome],
    keys: Sequence[str],
    seed_list: Sequence[int],
    budget: Budget,
    log: Callable[[str], None],
    t0: float,
    runs_s: float,
    rebuilt: bool,
    work: Path | None = None,
) -> Reproduction:
    from ilgm.baselines.report import load_for_report as load_baselines
    from ilgm.reproduce.ablation_table import load_for_report
    from ilgm.reproduce.report import write_report

    data = _load_data(out, outcomes, seed_list, work)
    t_meas = time.perf_counter()
    records = measure(keys, data, seed_list)
    t_figs = time.perf_counter()
    figures = draw(keys, data[seed_list[0]], stage / FIGURES, log, all_seeds=data)
    figs_s = time.perf_counter() - t_figs
    t_ceil = time.perf_counter()
    ceilings = _ceilings(keys, data, seed_list, budget, log) if meta.get("ceilings", True) else []
    ceil_s = time.perf_counter() - t_ceil
    t_phys = time.perf_counter()
    physics = _physics(out, meta, log, work)
    phys_s = time.perf_counter() - t_phys
    wall = time.perf_counter() - t0
    stages = {
        "runs": round(runs_s, 2),
        "measures": round(t_figs - t_meas, 2),
        "figures": round(figs_s, 2),
        "ceiling": round(ceil_s, 2),
        "physics": round(phys_s, 2),
    }
    if rebuilt:  # the reproduction's own wall time stays; the rebuild's is beside it
        meta.update(rebuilt=_now(), rebuild_s=round(wall, 2), rebuild_stages_s=stages)
    else:
        meta.update(status="complete", finished=_now(), wall_s=round(wall, 2), stages_s=stages)
    meta.update(
        outcomes=[
            {
                "folder": o.spec.folder,
                "ok": o.ok,
                "trials": o.trials,
                "train_s": round(o.train_s, 2),
                "test_s": round(o.test_s, 2),
                "train_success": o.train_success if o.ok else None,
                "error": o.error,
            }
            for o in outcomes
        ]
    )
    _write_json(stage / "measurements.json", records)
    _write_json(stage / "ceiling.json", [c.to_dict() for c in ceilings])
    write_report(
        stage / "report.html",
        records=records,
        figures=figures,
        meta=meta,
        experiments=[EXPERIMENTS[k] for k in keys],
        budget=budget,
        ceilings=ceilings,
        ablations=load_for_report(out),
        physics=physics,
        baselines=load_baselines(out),
    )
    _swap_in(out, stage, meta, work)
    if work is not None:  # the runs are in out/runs now
        outcomes = [
            replace(o, run_dir=out / "runs" / o.spec.folder)
            if o.run_dir.parent == work / "runs"
            else o
            for o in outcomes
        ]
    _record_provenance(out, meta)
    log(
        f"wrote {out / 'report.html'}, {out / 'measurements.json'} ({len(records)} claims, "
        f"{len(figures)} figures) in {wall:.1f} s"
    )
    return Reproduction(out, records, figures, list(outcomes), wall)


def _physics(
    out: Path, meta: Mapping[str, Any], log: Callable[[str], None], work: Path | None = None
) -> list:
    """The physics check (``ilgm.reproduce.physics_check``) when asked for (meta "physics": the
    number of random contact trials an experiment), else the one already in ``out``; a
    failure is said and leaves the report without it."""
    try:
        from ilgm.reproduce.physics_check import load_physics, physics_of_reproduction

        n = meta.get("physics")
        if n is None:
            return load_physics(out)
        # a rerun's runs are in work (its run.json beside them); kept runs are not there
        # then, and go without (physics.json swapped in with the rest)
        return physics_of_reproduction(work or out, n_random=int(n), log=log)
    except Exception as e:
        log(f"physics check failed: {type(e).__name__}: {e}\n{traceback.format_exc(limit=5)}")
        return []


def _ceilings(keys, data, seeds, budget: Budget, log: Callable[[str], None]) -> list:
    """The ceiling diagnostic of every run (``ceiling.reproduction_ceilings``); a failure is
    said and leaves the report without it, never without the claims."""
    from ilgm.reproduce.ceiling import reproduction_ceilings

    try:
        return reproduction_ceilings(keys, data, seeds, budget.name)
    except Exception as e:
        log(f"ceiling diagnostic failed: {type(e).__name__}: {e}\n{traceback.format_exc(limit=5)}")
        return []


def rebuild(
    out: str | os.PathLike[str],
    log: Callable[[str], None] = print,
    physics: int | None = None,
) -> Reproduction:
    """Measure, draw and write the report again from a finished reproduction's run folders and
    extras (no training, no tests): for a changed figure or report."""
    out = Path(out)
    if not (out / "run.json").is_file():
        raise ReproduceError(f"{out}: no run.json: not a reproduction folder")
    with _one_writer(out):
        return _rebuild(out, log, physics)


def _rebuild(out: Path, log: Callable[[str], None], physics: int | None) -> Reproduction:
    try:
        meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError) as e:
        raise ReproduceError(f"{out}: no readable run.json ({e})") from None
    if meta.get("tool") != TOOL or "outcomes" not in meta:
        raise ReproduceError(f"{out}: not a finished `{TOOL}` folder")
    t0 = time.perf_counter()
    b = meta["budget"]
    budget = Budget(b["name"], b["scale"], b["min_trials"], b["test_scale"], b["min_tests"])
    outcomes = _outcomes_from_meta(out, meta)
    meta.pop("physics", None)  # a rebuild reads physics.json unless asked to run it again
    if physics is not None:
        meta["physics"] = int(physics)
    _tidy(out)
    return _report(
        out, meta, outcomes, meta["experiments"], meta["seeds"], budget, log, t0, 0.0, rebuilt=True
    )
