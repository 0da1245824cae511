"""What `ilgm baselines` does once parsed: the tasks, resumed from the output folder, run,
and the table, the curves and the figure written."""

from __future__ import annotations

import argparse
import json
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

from ilgm.baselines.plot import plot_curves
from ilgm.baselines.runner import Task, paper_budget, run_tasks
from ilgm.baselines.table import markdown_table, summary_rows, write_csv

__all__ = ["run_command", "task_key", "write_outputs"]

RESULTS = "results.json"


_KEY = ("experiment", "object_type", "learner", "profile", "seed", "trials", "checkpoints",
        "test_trials")  # fmt: skip


def task_key(d: dict[str, Any]) -> tuple:
    """What identifies a task's record: the same key, the same run (the runs are seeded)."""
    return tuple(d[k] for k in _KEY)


def _task_dict(t: Task) -> dict[str, Any]:
    d = asdict(t)
    d["profile"] = t.task_profile
    return d


def write_outputs(records: list[dict[str, Any]], out: Path) -> None:
    """results.json, table.csv, table.md and curves.png of the records so far."""
    tmp = out / (RESULTS + ".tmp")
    tmp.write_text(json.dumps(records, indent=1))
    tmp.replace(out / RESULTS)
    rows = summary_rows(records)
    write_csv(rows, out / "table.csv")
    (out / "table.md").write_text(markdown_table(rows) + "\n")
    plot_curves(records, out / "curves.png")
    from ilgm import provenance

    made = f"ilgm baselines {records[0]['experiment']}" if records else "ilgm baselines"
    written = [f for f in (RESULTS, "table.csv", "table.md", "curves.png") if (out / f).is_file()]
    provenance.record(out, made, files=written)


def run_command(args: argparse.Namespace) -> int:
    out = args.out or Path("baselines") / args.experiment
    out.mkdir(parents=True, exist_ok=True)
    trials = args.trials
    if trials is None:
        trials = paper_budget(args.experiment, args.profile, args.object_type)
    tasks = [
        Task(
            args.experiment,
            learner,
            seed,
            trials,
            args.checkpoints,
            args.test_trials,
            args.profile,
            args.object_type,
        )  # fmt: skip
        for learner in args.learners
        for seed in range(args.seed_start, args.seed_start + args.seeds)
    ]
    records: list[dict[str, Any]] = []
    path = out / RESULTS
    if path.exists():
        try:
            records = json.loads(path.read_text())
        except json.JSONDecodeError as e:
            print(f"ilgm baselines: error: {path}: not a results file ({e})", file=sys.stderr)
            return 2
    done = {task_key(r) for r in records}
    todo = [t for t in tasks if task_key(_task_dict(t)) not in done]
    print(f"baselines {args.experiment}: {len(tasks)} tasks ({len(tasks) - len(todo)} done "
          f"before), {trials} training trials each, out {out}", flush=True)  # fmt: skip
    t0 = time.perf_counter()

    def progress(record: dict[str, Any]) -> None:
        records.append(record)
        write_outputs(records, out)
        k, n = record["curve"][-1][1:]
        print(f"  {record['learner']} seed {record['seed']}: final test success {k}/{n} "
              f"({record['wall_s']:.0f} s)", flush=True)  # fmt: skip

    run_tasks(todo, jobs=args.jobs, progress=progress)
    if records:
        write_outputs(records, out)
        print(markdown_table(summary_rows(records)))
    print(f"wall time {time.perf_counter() - t0:.0f} s; wrote {out}")
    return 0
