"""A logged trial executed again, for looking at it (``ilgm show``).

The log keeps the plan's values (v, h, r) and the condition, not the postures; execution and
evaluation are deterministic, so running the plan again in the condition's scene gives the
same trial (``LoggedTrial.matches_log`` checks E_min and the contacts against the row).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ilgm.experiments.conditions import Condition, conditions_at, training_conditions
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.session.api import Run, load_run, select_conditions
from ilgm.session.run_folder import SessionError
from ilgm.trial import EvaluationParams, TrialEvaluation, run_trial

__all__ = ["LoggedTrial", "best_rows", "condition_of", "execute_row", "replay", "select_trials"]

TRAIN = "train"


@dataclass(frozen=True)
class LoggedTrial:
    """One logged trial executed again: where it comes from, its log row, its evaluation."""

    run_dir: Path
    experiment: str
    seed: int
    source: str  # "train" (the training log) or a test log's name
    trial: int  # the row's `trial` (0-based within its log)
    row: dict[str, Any]
    evaluation: TrialEvaluation
    condition: Condition

    @property
    def where(self) -> str:
        """Which trial, in words: run, seed, log and trial number."""
        log = "training trial" if self.source == TRAIN else f"test '{self.source}', trial"
        return f"{self.run_dir.name} ({self.experiment}, seed {self.seed}), {log} {self.trial}"

    @property
    def matches_log(self) -> bool:
        """The re-executed trial is the logged one: the same contacts and E_min."""
        ev = self.evaluation
        segs = ";".join(c.segment for c in ev.contacts)
        logged = self.row.get("E_min")
        e = ev.error.value if ev.error.evaluable else None
        same_e = (logged is None and e is None) or (
            logged is not None and e is not None and math.isclose(e, logged, rel_tol=1e-9)
        )
        return segs == (self.row.get("contact_segments") or "") and same_e


def _rows(run: Run, source: str) -> list[dict[str, Any]]:
    table = run.log if source == TRAIN else run.test_log(source)
    return table.to_pylist()


def condition_of(run: Run, row: dict[str, Any]) -> Condition:
    """The condition a logged trial ran in: a training condition (by index), a world point
    (`ilgm test --object-at`, label "x=... y=... z=..."), or an off-grid SE4 location."""
    label = str(row["condition"])
    if label.startswith("x="):
        xyz = tuple(float(part.split("=")[1]) for part in label.split()[:3])
        return conditions_at(run.config, [xyz])[0]
    idx = int(row["condition_index"])
    if idx >= 0:
        return training_conditions(run.config)[idx]
    if row.get("loc_par") is not None:
        from ilgm.experiments.conditions import off_grid_conditions

        return off_grid_conditions(run.config, [(float(row["loc_par"]), float(row["loc_mer"]))])[0]
    ((_, cond),) = select_conditions(run.config, [label])
    return cond


def execute_row(run: Run, row: dict[str, Any]) -> tuple[TrialEvaluation, Condition]:
    """A logged trial (its log row) executed again in its condition: its evaluation and the
    condition."""
    cfg = run.config
    r = None
    if row.get("r_bank") is not None:
        r = (float(row["r_bank"]), float(row["r_pitch"]), float(row["r_heading"]))
    plan = MotorPlan(
        float(row["v"]),
        (float(row["h_azimuth"]), float(row["h_elevation"]), float(row["h_radius"])),
        r,
    )
    cond = condition_of(run, row)
    return run_plan(cfg, plan, cond), cond


def run_plan(config, plan: MotorPlan, cond: Condition) -> TrialEvaluation:
    """The trial of `plan` in condition `cond` as a session with `config` runs it (its
    Reach2Target, autoPalm, evaluation parameters and motor switches)."""
    return run_trial(
        plan,
        cond.scene,
        reach_target=config.Reach2Target,
        auto_palm=bool(config.autoPalm),
        params=EvaluationParams.from_config(config),
        settings=MotorSettings.from_config(config),
        start_arm_deg=cond.start_arm_deg,
    )


def best_rows(rows: list[dict[str, Any]], k: int) -> list[dict[str, Any]]:
    """The ``k`` best trials with distinct plans (a plan repeated gives the same trial):
    successes first, then by E_min (lowest first, not evaluable last), then by reward; ties
    by trial number. Under a physics success model (the rows carry MuJoCo's verdict) by the
    slip in the hand instead of E_min (issue 30: the judge's measure, not the criterion's)."""

    def key(r: dict[str, Any]) -> tuple:
        e = r.get("E_min")
        if r.get("held") is not None:  # successModel physics
            e = r.get("slip_mm")
        return (not r["success"], math.inf if e is None else e, -(r["rs"] or 0.0), r["trial"])

    plan = ("v", "h_azimuth", "h_elevation", "h_radius", "r_bank", "r_pitch", "r_heading")
    out, seen = [], set()
    for r in sorted(rows, key=key):
        p = (r["condition"], *(r[c] for c in plan))
        if p not in seen:
            seen.add(p)
            out.append(r)
        if len(out) == k:
            break
    return out


def select_trials(
    run: Run, *, test: str | None = None, trial: int | None = None, best: int | None = None
) -> tuple[str, list[dict[str, Any]]]:
    """The log rows to show: trial ``trial`` of the training log (or of test log ``test``),
    or its ``best`` best trials (default: the best one)."""
    source = TRAIN if test is None else test
    if test is not None and test not in run.test_names:
        known = ", ".join(run.test_names) or "none"
        raise SessionError(f"no test log {test!r} in {run.path} (test logs: {known})")
    rows = _rows(run, source)
    if not rows:
        raise SessionError(f"{run.path}: the {source} log has no trials")
    if trial is not None:
        hit = [r for r in rows if r["trial"] == trial]
        if not hit:
            raise SessionError(
                f"{run.path}: no trial {trial} in the {source} log (trials 0-{len(rows) - 1})"
            )
        return source, hit
    return source, best_rows(rows, 1 if best is None else best)


def replay(
    run_dir: str | os.PathLike[str],
    *,
    test: str | None = None,
    trial: int | None = None,
    best: int | None = None,
) -> list[LoggedTrial]:
    """Execute logged trials of a run folder again (see ``select_trials``)."""
    run = load_run(run_dir)
    source, rows = select_trials(run, test=test, trial=trial, best=best)
    out = []
    for row in rows:
        ev, cond = execute_row(run, row)
        out.append(
            LoggedTrial(
                Path(run_dir),
                str(run.meta.get("experiment", "?")),
                int(run.config.seed),
                source,
                int(row["trial"]),
                row,
                ev,
                cond,
            )
        )
    return out
