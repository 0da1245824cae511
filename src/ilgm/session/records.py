"""One trial as a record: what the loop hands its callbacks, and its row in the trial log.

The log's schema is fixed here (``LOG_SCHEMA``) so that every part file of every run has the
same column types, including columns that are all null in a run (r_* without a Wrist Rotation
layer, tilt outside SE3).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import pyarrow as pa

from ilgm.experiments.conditions import Condition
from ilgm.learn import Plan
from ilgm.trial import TrialEvaluation

__all__ = ["LOG_SCHEMA", "LogBuffer", "TrialRecord"]

LOG_SCHEMA = pa.schema(
    [
        ("trial", pa.int64()),  # 0-based index within its phase
        ("phase", pa.string()),  # "train" or "test"
        ("condition", pa.string()),  # the condition's label ("object", "tilt=45", ...)
        ("condition_index", pa.int32()),  # index in training_conditions(config); -1 if other
        ("tilt", pa.float64()),  # the dowel's tilt, degrees (SE3)
        ("loc_par", pa.float64()),  # the object's grid location (SE4), degrees
        ("loc_mer", pa.float64()),
        ("visit", pa.int32()),  # 0-based count of condition presentations (D8)
        ("reach", pa.int32()),  # 0-based reach within the presentation
        ("attempt", pa.int32()),  # 0-based grasp attempt within the reach
        ("v_index", pa.int32()),
        ("h_index", pa.int32()),
        ("r_index", pa.int32()),
        ("v", pa.float64()),
        ("h_azimuth", pa.float64()),
        ("h_elevation", pa.float64()),
        ("h_radius", pa.float64()),
        ("r_bank", pa.float64()),
        ("r_pitch", pa.float64()),
        ("r_heading", pa.float64()),
        ("v_explored", pa.bool_()),
        ("h_explored", pa.bool_()),
        ("r_explored", pa.bool_()),
        ("v_probability", pa.float64()),
        ("h_probability", pa.float64()),
        ("r_probability", pa.float64()),
        ("outcome", pa.string()),  # "contact", "no contact", "table collision"
        ("reason", pa.string()),
        ("n_contacts", pa.int32()),  # contacts evaluated, the virtual palm included
        ("contact_segments", pa.string()),  # ";"-joined, e.g. "palm;index_distal"
        ("non_bearing_segments", pa.string()),  # touches that could only pull (d . N <= 0)
        ("E_min", pa.float64()),  # null when not evaluable (fewer than two contacts)
        ("E_force", pa.float64()),
        ("E_torque", pa.float64()),
        ("E_slip", pa.float64()),
        ("rs", pa.float64()),
        ("success", pa.bool_()),
        ("grasp_class", pa.string()),
        ("n_digits", pa.int32()),
        ("lockman", pa.bool_()),
        ("table_collision", pa.bool_()),
        ("collided_segments", pa.string()),  # ";"-joined
        ("via_reached", pa.bool_()),
        ("via_residual", pa.float64()),
        # successModel = physics (ilgm.physics.judge); null with the criterion
        ("held", pa.bool_()),  # through the hold, gravity on (false: not simulated too)
        ("lifted", pa.bool_()),  # through the lift and the shake too: the success
        ("hold_slip_mm", pa.float64()),  # the object's motion in the hand over the hold
        ("slip_mm", pa.float64()),  # ... from the hold's start to the shake's end
        ("overlap_mm", pa.float64()),  # the hand's deepest overlap as the test started
        ("overlap_before_mm", pa.float64()),  # ... as the movement left it
        ("quality", pa.float64()),  # slip over its limit (0 best); the reward's E
        # the six-direction test (issue 29), whatever physicsTest makes the success
        ("grip", pa.bool_()),  # held with the load along each of +-x, +-y, +-z
        ("directions_held", pa.int32()),  # of those six (0-6)
    ]
)

_COLUMNS = tuple(LOG_SCHEMA.names)


def _finite(x: float | None) -> float | None:
    # Parquet null, not NaN or inf, for a missing value: readers then agree on "absent".
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def _mm(x: float | None) -> float | None:
    return None if x is None else _finite(1000.0 * x)


def _physics_columns(out) -> dict[str, Any]:
    if out is None:
        return dict.fromkeys(_PHYSICS_COLUMNS)
    return {
        "held": bool(out.held),
        "lifted": bool(out.lifted),
        "hold_slip_mm": _mm(out.slip_m),
        "slip_mm": _mm(out.lift_slip_m),
        "overlap_mm": _mm(out.overlap_m),
        "overlap_before_mm": _mm(out.overlap_before_m),
        "quality": _finite(out.quality),
        "grip": bool(out.grip),
        "directions_held": None if out.directions_held is None else sum(out.directions_held),
    }


_PHYSICS_COLUMNS = LOG_SCHEMA.names[LOG_SCHEMA.get_field_index("held") :]


@dataclass(frozen=True)
class TrialRecord:
    """One trial as the loop saw it: the condition, the plan, and the full evaluation (with
    the executed Trial's path, for callbacks that render or analyse it)."""

    trial: int
    phase: str
    condition_index: int
    condition: Condition
    visit: int
    reach: int
    attempt: int
    plan: Plan
    evaluation: TrialEvaluation
    # Attempts aborted at their via point just before this trial (viaMiss = abort): not
    # logged, not counted; their number is the loop's ``via_aborts``.
    aborted_before: int = 0

    @property
    def success(self) -> bool:
        return self.evaluation.success

    @property
    def reward(self) -> float:
        return self.evaluation.reward

    def row(self) -> dict[str, Any]:
        """The trial-log row (the columns of ``LOG_SCHEMA``)."""
        p, ev, c = self.plan, self.evaluation, self.condition
        tr, err = ev.trial, ev.error
        r = p.r if p.r is not None else (None, None, None)
        evaluable = bool(err.evaluable)
        loc = c.location if c.location is not None else (None, None)
        return {
            "trial": self.trial,
            "phase": self.phase,
            "condition": c.label,
            "condition_index": self.condition_index,
            "tilt": c.tilt,
            "loc_par": loc[0],
            "loc_mer": loc[1],
            "visit": self.visit,
            "reach": self.reach,
            "attempt": self.attempt,
            "v_index": p.v_index,
            "h_index": p.h_index,
            "r_index": p.r_index,
            "v": p.v,
            "h_azimuth": p.h[0],
            "h_elevation": p.h[1],
            "h_radius": p.h[2],
            "r_bank": r[0],
            "r_pitch": r[1],
            "r_heading": r[2],
            "v_explored": p.v_explored,
            "h_explored": p.h_explored,
            "r_explored": p.r_explored,
            "v_probability": p.v_probability,
            "h_probability": p.h_probability,
            "r_probability": p.r_probability,
            "outcome": tr.outcome,
            "reason": tr.reason,
            "n_contacts": len(ev.contacts),
            "contact_segments": ";".join(ct.segment for ct in ev.contacts),
            "non_bearing_segments": ";".join(ct.segment for ct in ev.non_bearing),
            "E_min": _finite(err.value) if evaluable else None,
            "E_force": _finite(err.force) if evaluable else None,
            "E_torque": _finite(err.torque) if evaluable else None,
            "E_slip": _finite(err.slip) if evaluable else None,
            "rs": float(ev.reward),
            "success": bool(ev.success),
            "grasp_class": ev.grasp_class,
            "n_digits": int(ev.n_digits),
            "lockman": bool(ev.lockman),
            "table_collision": bool(tr.table_collision),
            "collided_segments": ";".join(tr.collided_segments),
            "via_reached": bool(tr.via_reached),
            "via_residual": _finite(tr.via_residual),
            **_physics_columns(ev.physics),
        }


class LogBuffer:
    """Rows kept column by column until they are written as one Parquet table."""

    def __init__(self) -> None:
        self._cols: dict[str, list[Any]] = {name: [] for name in _COLUMNS}

    def __len__(self) -> int:
        return len(self._cols["trial"])

    def append(self, row: dict[str, Any]) -> None:
        for name in _COLUMNS:
            self._cols[name].append(row[name])

    def table(self) -> pa.Table:
        return pa.Table.from_pydict(self._cols, schema=LOG_SCHEMA)

    def clear(self) -> None:
        for col in self._cols.values():
            col.clear()
