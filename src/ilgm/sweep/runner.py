"""``run_sweep``: check every point, skip those already done, run the rest through an engine,
then write the table and the figure.

    OUT/
      sweep.json                  what was asked (experiment, seeds, grid, trials, backend)
      summary.parquet, .csv       one row per point: its parameters, seed and measures
      summary.png                 each measure against each swept parameter
      eta=0.5/seed=3/             a run folder (ilgm.session), plus summary.json and
                                  tests/sweep.parquet
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pyarrow as pa
import pyarrow.csv as pacsv

from ilgm.config import SimulationConfig, load_config
from ilgm.session import SessionError, resolve_config
from ilgm.session.callbacks import now_iso
from ilgm.session.loop import TrainingLoop
from ilgm.session.run_folder import (
    CONFIG,
    LOCK,
    RunLock,
    is_run_folder,
    is_unstarted,
    write_json_atomic,
    write_parquet_atomic,
)
from ilgm.sweep.backends import check_backend, execute
from ilgm.sweep.grid import Point, SweepError, check_grid, expand, parse_seeds, typed_values
from ilgm.sweep.plot import plot_sweep, t_interval
from ilgm.sweep.point import SUMMARY, PointTask, read_done

__all__ = ["SweepResult", "run_sweep", "sweep_table"]

TABLE = "summary.parquet"
CSV = "summary.csv"
PLOT = "summary.png"
SETTINGS = "sweep.json"

_FLOAT_COLUMNS = [
    "train_success",
    "train_success_last20",
    "test_success",
    "test_power_share",
    "test_E_min_mean",
    "wall_s",
    "train_s",
    "test_s",
]


@dataclass(frozen=True)
class SweepResult:
    """A sweep's outcome: the table of every done point (the ones run now and before) and
    where it was written; the points run by this call, skipped as done, and failed (label
    -> error) or left unfinished (interrupted)."""

    out: Path
    table: pa.Table
    table_path: Path
    csv_path: Path
    plot_path: Path | None
    ran: list[str] = field(default_factory=list)
    skipped: list[str] = field(default_factory=list)
    failed: dict[str, str] = field(default_factory=dict)
    elapsed_s: float = 0.0

    @property
    def complete(self) -> bool:
        return not self.failed


def _experiment_arg(experiment: str | os.PathLike[str]) -> tuple[str, str]:
    """(what workers load, the name to show): a file as its absolute path, so a worker in
    another folder finds it (on a cluster the path must be on a shared file system)."""
    p = Path(experiment)
    name = p.name.removesuffix(".res").removesuffix(".toml")
    if p.is_file():
        return str(p.resolve()), name
    return str(experiment), name


def _write_atomic(path: Path, write: Callable[[Path], object]) -> None:
    # As the run folder's files: a reader sees the old file or the new, never half of one.
    tmp = path.with_name(f"{path.name}.{os.getpid()}-{os.urandom(4).hex()}.tmp")
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def _check_point_folder(path: Path, config: SimulationConfig) -> None:
    if not path.exists():
        return
    if not path.is_dir():
        raise SweepError(f"{path}: exists and is not a folder")
    if is_run_folder(path):
        try:
            there = SimulationConfig.from_toml(path / CONFIG)
        except Exception as e:  # a damaged folder: say which, rather than run into it
            raise SweepError(f"{path}: cannot read its {CONFIG}: {e}") from None
        if there != config:
            raise SweepError(
                f"{path}: holds a run of another config (other --trials or experiment?); "
                "use another --out or remove that folder"
            )
    elif not is_unstarted(path) and any(p.name != SUMMARY for p in path.iterdir()):
        # (A point killed before its first checkpoint is started again: nothing is lost.)
        raise SweepError(f"{path}: exists, is not empty and is not a run folder")


def _tasks(
    experiment: str,
    points: Sequence[Point],
    grid: Mapping[str, Sequence[str]],
    out: Path,
    trials: int | None,
    test_trials: int,
) -> list[PointTask]:
    """Every point's task, its config built first (load_config with its overrides), so that a
    bad value stops the sweep before anything is written."""
    tasks = []
    built: set[tuple[tuple[str, str], ...]] = set()
    for p in points:
        base = load_config(experiment, p.overrides, override_source="--set")
        cfg = resolve_config(base, trials=trials, seed=p.seed, sources={"trials": "--trials"})
        if p.params not in built:  # the scenes and layers too, once per grid combination
            built.add(p.params)
            try:
                TrainingLoop(cfg)
            except ValueError as e:
                raise SessionError(f"{p.label}: cannot set up the session: {e}") from None
        run_dir = out / p.key
        _check_point_folder(run_dir, cfg)
        tasks.append(
            PointTask(
                key=p.key,
                run_dir=str(run_dir),
                experiment=experiment,
                params=p.params,
                seed=p.seed,
                trials=trials,
                total=int(cfg.MAXBABBLE),
                test_trials=test_trials,
            )
        )
    return tasks


def sweep_table(
    records: Iterable[Mapping[str, Any]], grid: Mapping[str, Sequence[str]], experiment: str
) -> pa.Table:
    """The sweep's table from the points' summaries: the swept tags (typed as
    ``typed_values``), seed, trials, the measures, times, host and the point's folder."""
    rows = list(records)
    cols: dict[str, pa.Array] = {
        "experiment": pa.array([experiment] * len(rows), pa.string()),
    }
    for tag, values in grid.items():
        typed = dict(zip(values, typed_values(list(values)), strict=True))
        cols[tag] = pa.array([typed[r["params"][tag]] for r in rows])
    for name, kind in [
        ("seed", pa.int64()),
        ("trials", pa.int64()),
        ("test_trials", pa.int64()),
        ("test_successes", pa.int64()),
    ]:
        cols[name] = pa.array([r[name] for r in rows], kind)
    for name in _FLOAT_COLUMNS:
        cols[name] = pa.array([r.get(name) for r in rows], pa.float64())
    cols["host"] = pa.array([r.get("host") for r in rows], pa.string())
    cols["point"] = pa.array([r["key"] for r in rows], pa.string())
    return pa.table(cols)


def _pct(x: float | None) -> str:
    return "n/a" if x is None else f"{100 * x:.1f}%"


def _line(done: int, total: int, label: str, r: Mapping[str, Any]) -> str:
    head = f"[{done}/{total}] {label}:"
    if r["status"] == "complete":
        return f"{head} {r['wall_s']:.1f} s, test success {_pct(r['test_success'])}"
    if r["status"] == "failed":
        return f"{head} FAILED: {r['error']}"
    return f"{head} {r['status']} at trial {r.get('trials_done', '?')} (rerun to go on)"


def _overview(table: pa.Table, grid: Mapping[str, Sequence[str]]) -> list[str]:
    """Mean test success (95% t-interval) per grid combination, for the final summary."""
    rows = table.to_pylist()
    combos: dict[tuple, list[dict[str, Any]]] = {}
    for r in rows:
        combos.setdefault(tuple(r[t] for t in grid), []).append(r)
    lines = []
    for combo, rs in combos.items():
        name = " ".join(f"{t}={v}" for t, v in zip(grid, combo, strict=True)) or "all"
        parts = []
        for m, short in (("test_success", "test"), ("train_success_last20", "train last 20%")):
            mean, half, n = t_interval([r[m] for r in rs])
            ci = "" if math.isnan(half) else f" ± {100 * half:.1f}"  # NaN: a single seed
            parts.append(f"{short} {100 * mean:.1f}{ci}%" if n else f"{short} n/a")
        lines.append(f"  {name} ({len(rs)} seeds): " + ", ".join(parts))
    return lines


def run_sweep(
    experiment: str | os.PathLike[str],
    seeds: str | int | Iterable[int],
    grid: Mapping[str, Sequence[Any]] | None = None,
    *,
    trials: int | None = None,
    test_trials: int = 100,
    out: str | os.PathLike[str],
    backend: str = "joblib",
    scheduler: str | None = None,
    jobs: int | None = None,
    progress: bool | Callable[[str], None] = True,
) -> SweepResult:
    """Train and test every point (each seed x the cartesian product of ``grid``'s values)
    of ``experiment`` (a name ``load_config`` accepts, or a resource file) in parallel, each
    into its run folder under ``out``, and write the table (Parquet, CSV) and figure (PNG).

    ``seeds``: ``"0-31"``, ``"0,3,5"`` or ints; ``grid``: tag -> values (e.g.
    ``{"eta": [0.25, 0.5, 1.0]}``); ``trials``: MAXBABBLE (default the experiment's);
    ``test_trials``: trials of each point's test. ``backend``: "joblib" (local processes),
    "dask" or "ray", with ``scheduler`` a cluster's address (default: a local cluster) and
    ``jobs`` the local workers (default one per core). ``progress``: print a line per point
    (or hand each line to a callable).

    Everything is checked before anything runs: a bad value raises ConfigError, a bad
    request SweepError or SessionError, and nothing is written. Points already done (their
    summary.json, complete training and test) are skipped, so an interrupted sweep started
    again goes on where it stopped; a point killed mid-training resumes from its checkpoint.
    """
    t0 = time.perf_counter()
    say: Callable[[str], None]
    if callable(progress):
        say = progress
    elif progress:
        say = lambda s: print(s, flush=True)  # noqa: E731
    else:
        say = lambda s: None  # noqa: E731

    seed_list = parse_seeds(seeds)
    grid_text = check_grid(grid or {})
    if trials is not None and int(trials) < 1:
        raise SweepError(f"trials must be >= 1, got {trials}")
    if int(test_trials) < 1:
        raise SweepError(f"test_trials must be >= 1, got {test_trials}")
    if jobs is not None and int(jobs) < 1:
        raise SweepError(f"jobs must be >= 1, got {jobs}")
    check_backend(backend, scheduler)
    root = Path(out)
    if root.exists() and not root.is_dir():
        raise SweepError(f"{root}: exists and is not a folder")
    if (
        root.is_dir()
        and not (root / SETTINGS).is_file()
        and any(p.name != LOCK for p in root.iterdir())
    ):
        # As `ilgm run` refuses a folder that is not a run: it may be anything.
        raise SweepError(
            f"{root}: exists, is not empty and is not a sweep folder (no {SETTINGS}); "
            "choose another --out"
        )
    exp_arg, exp_name = _experiment_arg(experiment)
    points = expand(seed_list, grid_text)
    tasks = _tasks(exp_arg, points, grid_text, root.resolve(), trials, int(test_trials))

    done: dict[str, dict[str, Any]] = {}
    for t in tasks:
        s = read_done(t)
        if s is not None:
            done[t.key] = s
    todo = [t for t in tasks if t.key not in done]
    label = {p.key: p.label for p in points}

    root.mkdir(parents=True, exist_ok=True)
    # One sweep a folder (issue 25): a second one into it at once is refused here.
    with RunLock(root):
        write_json_atomic(
            root / SETTINGS,
            {
                "experiment": exp_arg,
                "seeds": seed_list,
                "grid": grid_text,
                "trials": trials,
                "test_trials": int(test_trials),
                "points": len(tasks),
                "backend": backend,
                "scheduler": scheduler,
                "updated": now_iso(),
            },
        )
        say(
            f"sweep {exp_name}: {len(tasks)} points ({len(seed_list)} seeds"
            + "".join(f" x {len(v)} {t}" for t, v in grid_text.items())
            + f"), {len(done)} already done, {len(todo)} to run on {backend} -> {root}"
        )
        ran: list[str] = []
        failed: dict[str, str] = {}
        results = execute(todo, backend, scheduler, jobs)
        try:
            for i, r in enumerate(results, start=1):
                say(_line(i, len(todo), label[r["key"]], r))
                if r["status"] == "complete":
                    done[r["key"]] = r
                    ran.append(r["key"])
                else:
                    failed[r["key"]] = r.get("error") or r["status"]
        finally:
            # The engine closed first, on a stop too: a Dask or Ray cluster it started is
            # stopped now, not whenever its generator is collected (after the message, or
            # never: its processes outliving the command).
            close = getattr(results, "close", None)
            if close is not None:
                close()
            # Whatever finished is tabled, even when the sweep is interrupted.
            order = [t.key for t in tasks if t.key in done]
            table = sweep_table([done[k] for k in order], grid_text, exp_name)
            write_parquet_atomic(root / TABLE, table)
            _write_atomic(root / CSV, lambda tmp: pacsv.write_csv(table, tmp))
            plot = None
            if len(table):
                _write_atomic(root / PLOT, lambda tmp: plot_sweep(table, grid_text, tmp, exp_name))
                plot = root / PLOT

        elapsed = time.perf_counter() - t0
        say(
            f"done: {len(order)} of {len(tasks)} points complete ({len(ran)} run now, "
            f"{len(tasks) - len(todo)} already done, {len(failed)} not finished) in {elapsed:.1f} s"
        )
        for line in _overview(table, grid_text):
            say(line)
        say(f"table {root / TABLE} (and {CSV}); plot {plot if plot else 'none'}")
        if failed:
            say(f"{len(failed)} points did not finish; the same command runs them again")
        return SweepResult(
            out=root,
            table=table,
            table_path=root / TABLE,
            csv_path=root / CSV,
            plot_path=plot,
            ran=[label[k] for k in ran],
            skipped=[label[k] for k in (t.key for t in tasks) if k not in ran and k in done],
            failed={label[k]: v for k, v in failed.items()},
            elapsed_s=elapsed,
        )
