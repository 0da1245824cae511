"""`ilgm physics RUN`: the lift test over a run's test trials, as a table beside the test log.

Each logged test trial is executed again (deterministic: the same trial, ilgm.session.replay),
its final posture handed to the lift test in its condition's scene, and one row written per
trial to ``RUN/tests/NAME.physics.parquet``: the criterion's verdict beside physics'.
A trial without contacts is not simulated (nothing touches the object: it cannot be held);
its slip is null.
"""

from __future__ import annotations

import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pyarrow as pa

from ilgm.physics.lift import lift_test
from ilgm.physics.params import DEFAULT_PARAMS, LiftParams

PHYSICS_SCHEMA = pa.schema(
    [
        ("trial", pa.int64()),  # the test log's trial number
        ("condition", pa.string()),
        ("success", pa.bool_()),  # the criterion's verdict (eq. 5 positive), from the log
        ("E_min", pa.float64()),
        ("grasp_class", pa.string()),
        ("n_contacts", pa.int32()),  # ilgm's contacts (the virtual palm included)
        ("contact_segments", pa.string()),
        ("simulated", pa.bool_()),  # false: no contact, nothing to hold
        ("held", pa.bool_()),  # physics: the object stayed in the hand with gravity on
        ("slip_mm", pa.float64()),  # how far it moved in the hand's frame during the hold
        ("contact_force_n", pa.float64()),  # the body's normal forces on it at the end
        ("physics_segments", pa.string()),  # the segments touching it then
        ("lifted", pa.bool_()),  # the stricter variant (--lift): held through lift and shake
        ("lift_slip_mm", pa.float64()),
        ("reason", pa.string()),
    ]
)


@dataclass(frozen=True)
class PhysicsSummary:
    """What `physics_run` did: the table's path and its counts."""

    path: Path
    test: str
    trials: int
    simulated: int
    successes: int  # the criterion's
    held_successes: int  # of those, held in physics
    held: int
    # 2x2 agreement: (criterion success, held) -> trials
    agreement: dict[tuple[bool, bool], int]
    wall_s: float
    cpu_s: float

    @property
    def held_share_of_successes(self) -> float:
        return self.held_successes / self.successes if self.successes else float("nan")


def agreement_table(rows: list[dict[str, Any]]) -> dict[tuple[bool, bool], int]:
    """Counts of (criterion success, held in physics) over rows with both."""
    out = {(a, b): 0 for a in (True, False) for b in (True, False)}
    for r in rows:
        out[(bool(r["success"]), bool(r["held"]))] += 1
    return out


def lift_rows(
    run, rows: list[dict[str, Any]], params: LiftParams = DEFAULT_PARAMS, *, lift: bool = False
) -> list[dict[str, Any]]:
    """The physics table's rows for logged trials `rows` of the loaded run `run`."""
    from ilgm.session.replay import execute_row

    out = []
    for row in rows:
        ev, cond = execute_row(run, row)
        base = {
            "trial": int(row["trial"]),
            "condition": row["condition"],
            "success": bool(row["success"]),
            "E_min": row.get("E_min"),
            "grasp_class": row.get("grasp_class"),
            "n_contacts": int(row.get("n_contacts") or 0),
            "contact_segments": row.get("contact_segments") or "",
        }
        if not ev.trial.contacts:
            out.append(
                base
                | {
                    "simulated": False,
                    "held": False,
                    "physics_segments": "",
                    "reason": "not simulated: no contact with the object",
                }
            )
            continue
        r = lift_test(ev.trial.q_final, cond.scene, params, lift=lift, hand=ev.trial.hand)
        out.append(
            base
            | {
                "simulated": True,
                "held": r.held,
                "slip_mm": 1000.0 * r.slip_m,
                "contact_force_n": r.contact_force_n,
                "physics_segments": ";".join(r.contact_segments),
                "lifted": r.lifted,
                "lift_slip_mm": None if r.lift_slip_m is None else 1000.0 * r.lift_slip_m,
                "reason": r.reason,
            }
        )
    return out


def _table(rows: list[dict[str, Any]]) -> pa.Table:
    cols = {name: [r.get(name) for r in rows] for name in PHYSICS_SCHEMA.names}
    return pa.table(cols, schema=PHYSICS_SCHEMA)


def physics_path(run_dir: str | os.PathLike[str], test: str) -> Path:
    from ilgm.session.run_folder import PHYSICS_SUFFIX, TESTS_DIR

    return Path(run_dir) / TESTS_DIR / f"{test}{PHYSICS_SUFFIX}.parquet"


def physics_run(
    run_dir: str | os.PathLike[str],
    test: str | None = None,
    params: LiftParams = DEFAULT_PARAMS,
    *,
    lift: bool = False,
    limit: int | None = None,
) -> PhysicsSummary:
    """The lift test over the test trials of test log `test` of a run folder (default: the
    latest complete one), or its first `limit` trials; the table is written beside the log."""
    from ilgm.session.api import load_run
    from ilgm.session.run_folder import RunLock

    run = load_run(run_dir)
    # One writer a folder (issue 25): the run's lock, as `test` and `resume` take it, for the
    # whole command, so a test log is not judged while `ilgm test` writes it, nor its table
    # written by two at once; a second writer gets one line naming the holder's PID.
    with RunLock(run.path):
        return _physics_run(run, run_dir, test, params, lift, limit)


def _physics_run(run, run_dir, test, params, lift, limit) -> PhysicsSummary:
    from ilgm.session.run_folder import SessionError, latest_test, write_parquet_atomic

    t0, c0 = time.perf_counter(), time.process_time()
    names = run.test_names
    if not names:
        raise SessionError(f"{run_dir}: no test logs (run `ilgm test {run_dir}` first)")
    if test is None:
        test = latest_test(run_dir)  # never a partial (interrupted) one unnamed
    elif test not in names:
        raise SessionError(
            f"--test {test!r}: no such test log in {run_dir} (test logs: {', '.join(names)})"
        )
    if limit is not None and limit < 1:
        raise ValueError(f"limit must be a positive number of trials, got {limit!r}")
    rows = run.test_log(test).to_pylist()[:limit]
    out = lift_rows(run, rows, params, lift=lift)
    path = physics_path(run_dir, test)
    write_parquet_atomic(path, _table(out))
    succ = [r for r in out if r["success"]]
    return PhysicsSummary(
        path,
        test,
        len(out),
        sum(r["simulated"] for r in out),
        len(succ),
        sum(r["held"] for r in succ),
        sum(r["held"] for r in out),
        agreement_table(out),
        time.perf_counter() - t0,
        time.process_time() - c0,
    )


__all__ = [
    "PHYSICS_SCHEMA",
    "PhysicsSummary",
    "agreement_table",
    "lift_rows",
    "physics_path",
    "physics_run",
]
