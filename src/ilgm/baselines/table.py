"""The comparison's table and learning curves from the tasks' records: per experiment and
learner, the final test success pooled over seeds with its 95% interval (the pooled Wilson
interval widened to the bootstrap over seeds, as the reproduction judges its claims), the
repertoire (per seed, then the mean over seeds), and at each checkpoint the success with its
95% band.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ilgm.analysis.intervals import hull, seed_bootstrap, wilson
from ilgm.baselines.repertoire import repertoire

__all__ = ["COLUMNS", "curves", "fmt", "markdown_table", "summary_rows", "write_csv"]

COLUMNS: tuple[str, ...] = (
    "experiment",  # the experiment key (ilgm.experiments.environments)
    "task_profile",  # the profile of the task: the env's mechanics, reward and ranges
    "learner",
    "seeds",
    "trials",  # the training budget per seed
    "final_success",  # pooled over seeds: successes / test trials
    "ci_low",  # its 95% interval
    "ci_high",
    "successes_per_seed",  # mean successful test grasps per seed
    "classes",  # distinct grasp classes among a seed's successes, mean over seeds
    "classes_pooled",  # distinct classes among all seeds' successes
    "digit_sets",  # distinct digit sets among a seed's successes, mean over seeds
    "class_entropy_bits",  # entropy of a seed's class mix, mean over the seeds with a success
    "approach_spread_deg",  # a seed's approach spread, mean over the seeds with a success
    "wall_s",  # the learner's wall time, summed over its seeds
)


def _interval(k: Sequence[float], n: Sequence[float]) -> tuple[float, float]:
    """The reproduction's rule for a proportion over seeds (``ilgm.reproduce.claims``): the
    pooled Wilson interval widened to the bootstrap over seeds (the Wilson interval alone with
    one seed; the bootstrap alone would be a point when every seed scores the same)."""
    iv = hull(wilson(sum(k), sum(n)), seed_bootstrap(k, n))
    return (math.nan, math.nan) if iv is None else iv


def _nanmean(values: Sequence[float]) -> float:
    x = [v for v in values if not math.isnan(v)]
    return float(np.mean(x)) if x else math.nan


def _groups(records: Sequence[dict[str, Any]]) -> dict[tuple, list[dict[str, Any]]]:
    out: dict[tuple, list[dict[str, Any]]] = {}
    for r in records:
        out.setdefault((r["experiment"], r["profile"], r["learner"]), []).append(r)
    return out


def summary_rows(records: Sequence[dict[str, Any]]) -> list[dict[str, Any]]:
    """One row per (experiment, task profile, learner), the columns of ``COLUMNS``."""
    rows = []
    for (exp, profile, learner), rs in _groups(records).items():
        rs = sorted(rs, key=lambda r: r["seed"])
        k = [r["final"]["successes"] for r in rs]
        n = [r["final"]["trials"] for r in rs]
        reps = [
            repertoire(r["final"]["classes"], r["final"]["digits"], r["final"]["approach"])
            for r in rs
        ]
        lo, hi = _interval(k, n)
        pooled = {c for r in rs for c in r["final"]["classes"]}
        rows.append(
            {
                "experiment": exp,
                "task_profile": profile,
                "learner": learner,
                "seeds": len(rs),
                "trials": rs[0]["trials"],
                "final_success": sum(k) / sum(n),
                "ci_low": lo,
                "ci_high": hi,
                "successes_per_seed": float(np.mean(k)),
                "classes": float(np.mean([p.classes for p in reps])),
                "classes_pooled": len(pooled),
                "digit_sets": float(np.mean([p.digit_sets for p in reps])),
                "class_entropy_bits": _nanmean([p.entropy for p in reps]),
                "approach_spread_deg": _nanmean([p.spread for p in reps]),
                "wall_s": float(sum(r["wall_s"] for r in rs)),
            }
        )
    return rows


def curves(records: Sequence[dict[str, Any]]) -> dict[tuple, dict[str, np.ndarray]]:
    """Per (experiment, task profile, learner): the trials at each checkpoint, the pooled
    test success there and its 95% band (over seeds)."""
    out = {}
    for key, rs in _groups(records).items():
        c = np.array([r["curve"] for r in rs], dtype=float)  # seeds x checkpoints x 3
        trials = c[0, :, 0]
        k, n = c[:, :, 1], c[:, :, 2]
        bands = [_interval(k[:, j], n[:, j]) for j in range(c.shape[1])]
        out[key] = {
            "trials": trials,
            "success": k.sum(axis=0) / n.sum(axis=0),
            "low": np.array([b[0] for b in bands]),
            "high": np.array([b[1] for b in bands]),
        }
    return out


def write_csv(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    path = Path(path)
    with path.open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(COLUMNS))
        w.writeheader()
        for r in rows:
            w.writerow({c: r[c] for c in COLUMNS})
    return path


def fmt(x: float, digits: int = 2) -> str:
    """A number to ``digits`` places, "-" for nan (a measure with no success to measure)."""
    return "-" if isinstance(x, float) and math.isnan(x) else f"{x:.{digits}f}"


def markdown_table(rows: Sequence[dict[str, Any]]) -> str:
    """The table as docs/results/baselines.md shows it."""
    head = (
        "| experiment | task | learner | seeds x trials | final test success [95% interval] "
        "| successes / seed | classes / seed (pooled) | digit sets / seed | class entropy (bits) "
        "| approach spread (deg) | wall (s) |"
    )
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        lines.append(
            f"| {r['experiment'].upper()} | {r['task_profile']} | {r['learner']} "
            f"| {r['seeds']} x {r['trials']} "
            f"| {r['final_success']:.3f} [{fmt(r['ci_low'], 3)}, {fmt(r['ci_high'], 3)}] "
            f"| {r['successes_per_seed']:.1f} | {r['classes']:.1f} ({r['classes_pooled']}) "
            f"| {r['digit_sets']:.1f} | {fmt(r['class_entropy_bits'])} "
            f"| {fmt(r['approach_spread_deg'], 1)} | {r['wall_s']:.0f} |"
        )
    return "\n".join(lines)
