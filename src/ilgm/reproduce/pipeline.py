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
"""

from __future__ import annotations

import contextlib
import json
import os
import platform
import shutil
import sys
import time
import traceback
from collections.abc import Callable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

from ilgm import bounds, provenance
from ilgm.provenance import code_commit, source_digest
from ilgm.reproduce import se1a, se1b, se2, se3, se4
from ilgm.reproduce.base import Experiment, Figure
from ilgm.reproduce.claims import aggregate, not_evaluated
from ilgm.reproduce.data import RunData
from ilgm.reproduce.runner import RunOutcome, run_all
from ilgm.reproduce.specs import FULL, Budget, RunSpec
from ilgm.viz.figures import write_message_figure

__all__ = ["COMPARISONS", "EXPERIMENTS", "ReproduceError", "Reproduction", "rebuild", "reproduce"]

EXPERIMENTS: dict[str, Experiment] = {
    e.key: e
    for e in (
        se1a.EXPERIMENT,
        se1b.EXPERIMENT,
        se2.EXPERIMENT_2A,
        se2.EXPERIMENT_2B,
        se3.EXPERIMENT_3A,
        se3.EXPERIMENT_3B,
        se4.EXPERIMENT,
    )
}
COMPARISONS: tuple[Experiment, ...] = (se3.COMPARISON,)
TOOL = "ilgm reproduce"


class ReproduceError(Exception):
    """A bad request (unknown experiment, an output folder that is not ours)."""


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


def _write_json(path: Path, data: Any) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(data, indent=2, allow_nan=False) + "\n", encoding="utf-8")
    tmp.replace(path)


def _check_ours(out: Path) -> None:
    """An output folder that does not exist, is empty, or was written by ``ilgm reproduce``
    (its run.json says so): anything else is refused, never emptied (nor written to)."""
    from ilgm.session.run_folder import LOCK

    if out.exists() and not out.is_dir():
        raise ReproduceError(f"{out}: exists and is not a folder")
    if out.is_dir() and any(p.name != LOCK for p in out.iterdir()):
        meta = out / "run.json"
        try:
            ours = json.loads(meta.read_text(encoding="utf-8")).get("tool") == TOOL
        except (OSError, ValueError, AttributeError):
            ours = False
        if not ours:
            raise ReproduceError(
                f"{out}: exists, is not empty and was not written by `{TOOL}`; choose another --out"
            )


@contextlib.contextmanager
def _one_writer(out: Path) -> Iterator[None]:
    """``out`` checked ours, made, and locked for the whole of a reproduction or rebuild (the
    run folders' lock, ``RUN/.lock``): a second ``reproduce --out X`` at once is refused with
    the first one's PID instead of writing half a report beside it (issue 25)."""
    from ilgm.session.run_folder import LOCK, RunLock

    try:
        _check_ours(out)
    except ReproduceError:
        if (out / LOCK).is_file():  # another reproduction starting here: say that instead
            with RunLock(out):  # "in use by PID N" while it holds it
                pass
        raise
    out.mkdir(parents=True, exist_ok=True)
    with RunLock(out):
        _check_ours(out)  # again under the lock: what another writer left meanwhile
        yield


def _prepare(out: Path) -> None:
    _tidy(out)
    # figures/ stays as it is: the earlier report points at it until the new one replaces both
    (out / "runs").mkdir(exist_ok=True)
    (out / "extras").mkdir(exist_ok=True)


# The results written together and replaced together (issue 25): a rebuild writes them into
# OUT/.staging-PID and swaps them in when all are written, so that a failing or interrupted
# rebuild leaves the previous complete result (report, its figures, its measurements).
STAGED_FILES = ("measurements.json", "ceiling.json", "report.html")
FIGURES = "figures"
_STAGING, _REPLACED = ".staging-", ".replaced-"
# A rerun into a finished reproduction trains its runs here (runs/, extras/), not over the
# finished ones: they are swapped in with the report, so that until the new result is
# complete the previous one stays whole (its runs too: --report-only still works).
_RERUN = ".rerun"


def _pid_alive(name: str, prefix: str) -> bool:
    try:
        os.kill(int(name.removeprefix(prefix)), 0)
    except (ValueError, ProcessLookupError):
        return False
    except PermissionError:  # another user's: alive
        return True
    return int(name.removeprefix(prefix)) != os.getpid()


def _tidy(out: Path) -> None:
    """What a killed (SIGKILL) rebuild left: its staging folder is removed; old figures moved
    aside mid-swap go back if the new ones never arrived."""
    for p in out.glob(_STAGING + "*"):
        if not _pid_alive(p.name, _STAGING):
            shutil.rmtree(p, ignore_errors=True)
    shutil.rmtree(out / _RERUN, ignore_errors=True)  # under the lock: no one else's
    for p in out.glob(_REPLACED + "*"):
        if _pid_alive(p.name, _REPLACED):
            continue
        if not (out / FIGURES).exists():
            os.replace(p, out / FIGURES)
        else:
            shutil.rmtree(p, ignore_errors=True)


def _swap_runs(out: Path, work: Path) -> None:
    """A rerun's run folders and extras (``work``) in place of the earlier ones, folder by
    folder (an earlier experiment that --only kept stays); the earlier ones removed after."""
    aside = work / "earlier"
    for sub in ("runs", "extras"):
        (out / sub).mkdir(exist_ok=True)
        (aside / sub).mkdir(parents=True, exist_ok=True)
        if not (work / sub).is_dir():
            continue
        for new in sorted((work / sub).iterdir()):
            if (out / sub / new.name).exists():
                os.replace(out / sub / new.name, aside / sub / new.name)
            os.replace(new, out / sub / new.name)
    if (work / "physics.json").is_file():
        os.replace(work / "physics.json", out / "physics.json")


def _swap_in(out: Path, stage: Path, meta: Mapping[str, Any], work: Path | None = None) -> None:
    """The staged figures and files into ``out`` (and a rerun's runs, ``work``), run.json
    last; signals held back meanwhile (a few renames), and the old figures put back if a
    rename fails. ``held``, not a signal mask: joblib's threads would take the signal."""
    from ilgm.signals import held

    aside = out / f"{_REPLACED}{os.getpid()}"
    with held():
        if work is not None:
            _swap_runs(out, work)
        moved = False
        try:
            if (out / FIGURES).exists():
                os.replace(out / FIGURES, aside)
                moved = True
            os.replace(stage / FIGURES, out / FIGURES)
        except OSError:
            if moved and not (out / FIGURES).exists():
                os.replace(aside, out / FIGURES)
            raise
        for name in STAGED_FILES:
            os.replace(stage / name, out / name)
        _write_json(out / "run.json", meta)
    shutil.rmtree(aside, ignore_errors=True)


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in ("ilgm", "numpy", "numba", "scipy", "matplotlib", "pyarrow", "joblib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _machine() -> dict[str, Any]:
    return {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or None,
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
    }


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _budget_dict(budget: Budget) -> dict[str, Any]:
    return {
        "name": budget.name,
        "scale": budget.scale,
        "min_trials": budget.min_trials,
        "test_scale": budget.test_scale,
        "min_tests": budget.min_tests,
        "description": budget.describe(),
    }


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


def _finished(out: Path) -> bool:
    """Does ``out`` hold a finished reproduction (its run.json ours, with outcomes)?"""
    try:
        meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(meta, dict) and meta.get("tool") == TOOL and "outcomes" in meta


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


def _outcomes_from_meta(out: Path, meta: Mapping[str, Any]) -> list[RunOutcome]:
    """The runs of a finished reproduction as its run.json records them."""
    from ilgm.reproduce.specs import spec_from_dict

    by_folder = {o["folder"]: o for o in meta["outcomes"]}
    outcomes = []
    for d in meta["runs"]:
        spec = spec_from_dict(d)
        o = by_folder.get(spec.folder, {"ok": False, "error": "no outcome recorded"})
        outcomes.append(
            RunOutcome(
                spec,
                out / "runs" / spec.folder,
                bool(o["ok"]),
                float(o.get("train_s", 0.0)),
                float(o.get("test_s", 0.0)),
                int(o.get("trials", 0)),
                float("nan") if o.get("train_success") is None else float(o["train_success"]),
                o.get("error"),
            )
        )
    return outcomes


def _kept_outcomes(
    out: Path, keys: Sequence[str], seeds: Sequence[int], budget: Budget, overrides: dict
) -> list[RunOutcome]:
    """The earlier runs to keep when ``out`` holds a finished reproduction with experiments
    this one does not rerun (``--only`` adds to it). Refused, with the reason, when the two
    would not measure alike (another budget, other seeds, other overrides): mixing them
    would make one report of two different things, and replacing them would delete results
    the user did not ask to delete."""
    try:
        meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    if not isinstance(meta, dict) or meta.get("tool") != TOOL:
        return []  # not ours: _prepare refuses it
    others = [k for k in meta.get("experiments", []) if k not in keys]
    if not others:
        return []  # every earlier experiment is rerun: nothing to keep
    if "outcomes" not in meta:
        raise ReproduceError(
            f"{out} holds an unfinished reproduction of {', '.join(meta['experiments'])}; "
            "--only would add to it and cannot: finish it (its command again) or choose "
            "another --out"
        )
    differ = []
    if meta.get("budget", {}).get("description") != budget.describe():
        differ.append(f"budget {meta.get('budget', {}).get('description')!r}")
    if list(meta.get("seeds", [])) != list(seeds):
        differ.append(f"seeds {meta.get('seeds')}")
    if dict(meta.get("overrides", {})) != overrides:
        differ.append(f"overrides {meta.get('overrides')}")
    if differ:
        raise ReproduceError(
            f"{out} holds a reproduction of {', '.join(meta['experiments'])} with "
            f"{'; '.join(differ)}; adding {', '.join(keys)} with other settings would mix two "
            "measurements in one report, and replacing it would delete its results: give the "
            "same budget, seeds, --profile and --set, or another --out"
        )
    return [o for o in _outcomes_from_meta(out, meta) if o.spec.experiment in others]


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


def _record_provenance(out: Path, meta: Mapping[str, Any]) -> None:
    """OUT/provenance.json: which code made each result (issue 24). A rebuild by other code
    than the runs' keeps the runs' digest, so that its numbers are listed stale, not current."""
    made = provenance.stamp(str(meta.get("command", TOOL)))
    runs_by = meta.get("source_sha256")
    if runs_by and runs_by != made["source_sha256"]:
        made["report_source_sha256"] = made["source_sha256"]
        made["source_sha256"] = runs_by
        made["commit"] = meta.get("commit")
    # only what the reproduction wrote: an ablation or a physics table copied in beside it
    # keeps its own record
    made_here = (*STAGED_FILES, "run.json") + (("physics.json",) if meta.get("physics") else ())
    names = [n for n in made_here if (out / n).is_file()]
    figures = sorted(f.relative_to(out) for f in (out / FIGURES).rglob("*") if f.is_file())
    provenance.record(out, made["command"], files=[*names, *figures], made_by=made)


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


def _observe(exp: Experiment, runs: dict[str, RunData]) -> tuple[dict, str | None]:
    try:
        return exp.observe(runs), None
    except Exception as e:  # a measurement bug must not lose the other claims: say it
        return {}, f"measurement failed: {type(e).__name__}: {e}"


def measure(
    keys: Sequence[str], data: dict[int, dict[str, RunData]], seeds: Sequence[int]
) -> list[dict[str, Any]]:
    """One record per claim of the selected experiments (and of the comparisons touching them)."""
    records: list[dict[str, Any]] = []
    chosen = [EXPERIMENTS[k] for k in keys]
    for cmp in COMPARISONS:
        touched = [k for k in cmp.claims[0].needs if k in keys]
        if touched:
            chosen.append(cmp)
    for exp in chosen:
        needs = exp.claims[0].needs if exp.claims and exp.claims[0].needs else (exp.key,)
        missing = [k for k in needs if k not in keys]
        if missing:
            for c in exp.claims:
                records.append(
                    not_evaluated(
                        c,
                        seeds,
                        f"needs {' and '.join(needs)}; "
                        f"{', '.join(missing)} was not run (--only "
                        f"{','.join(needs)} runs both)",
                    )
                )
            continue
        per_seed: dict[int, dict] = {}
        errors: dict[int, str] = {}
        for s in seeds:
            obs, err = _observe(exp, data[s])
            per_seed[s] = obs
            if err:
                errors[s] = err
            failed = [r for r in data[s].values() if r.spec.experiment in needs and not r.ok]
            if failed:
                errors[s] = (
                    f"run {failed[0].spec.folder} failed: "
                    + ((failed[0].error or "").splitlines()[0])
                )
        for c in exp.claims:
            rec = aggregate(c, {s: per_seed[s].get(c.id) for s in seeds})
            if errors and rec["holds"] is None and c.test is not None:
                rec["note"] = "; ".join(
                    filter(None, [rec["note"], *dict.fromkeys(errors.values())])
                )
            records.append(rec)
    return records


def draw(
    keys: Sequence[str],
    runs: dict[str, RunData],
    fig_dir: Path,
    log: Callable[[str], None] = print,
    *,
    all_seeds: Mapping[int, dict[str, RunData]] | None = None,
) -> list[Figure]:
    """The figures of the selected experiments, from one seed's runs (and, for an experiment
    with ``figures_all``, from ``all_seeds``). A figure that fails is replaced by a PNG saying
    so (and the error is printed): the report never points at nothing."""
    figures: list[Figure] = []
    chosen = [EXPERIMENTS[k] for k in keys]
    chosen += [c for c in COMPARISONS if any(k in keys for k in c.claims[0].needs)]
    for exp in chosen:
        try:
            if exp.figures_all is not None:
                figures += exp.figures_all(all_seeds or {0: runs}, fig_dir)
            figures += exp.figures(runs, fig_dir)
        except Exception as e:
            name = f"{exp.key}_failed.png"
            write_message_figure(
                fig_dir / name, f"{exp.title}: figures failed", f"{type(e).__name__}: {e}"
            )
            log(
                f"figures of {exp.key} failed: {type(e).__name__}: {e}\n"
                f"{traceback.format_exc(limit=5)}"
            )
            figures.append(
                Figure(
                    f"{exp.key}_failed",
                    exp.key.upper(),
                    f"{exp.title}: figures failed",
                    f"figures/{name}",
                    "",
                    f"{type(e).__name__}: {e}",
                )
            )
    return figures
