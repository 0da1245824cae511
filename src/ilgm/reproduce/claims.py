"""Claims and their records in measurements.json.

A ``Claim`` is written before any result is seen: what the paper says (``paper``), the rule that
decides whether this run agrees (``rule``, in words, and ``check``, the same rule as code), and
the unit. A measurement function returns, per seed, an observation: ``{"measured": x, ...}``
(plus auxiliary values the rule needs, e.g. the other grasp classes' shares). Over seeds, every
value is averaged, the 95% t-interval of ``measured`` is computed (scipy.stats.t), and
``check`` is evaluated on the means. A claim whose value cannot be computed (no successful test
grasp to classify, a run that failed, a comparison missing one side) is recorded with
``holds: null`` and a ``note`` saying why.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["RECORD_KEYS", "Claim", "Observation", "aggregate", "not_evaluated", "t_interval"]

Observation = dict[str, Any]  # "measured" and auxiliary numbers; optional "note", "n"

# The keys every record has (the JSON schema the tests check).
RECORD_KEYS = (
    "id",
    "experiment",
    "claim",
    "paper",
    "paper_value",
    "measured",
    "measured_text",
    "unit",
    "seeds",
    "per_seed",
    "ci95",
    "holds",
    "rule",
    "details",
    "note",
    "figure",
)


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, with the rule that decides it (written before the results).

    ``check(means) -> bool``: the rule on the seed-averaged observation; None for a value that
    is reported without a claim (e.g. a test success rate the paper does not give), whose
    record then has ``holds: null``. ``show(means) -> str``: the measured value for people.
    ``needs``: the experiments the claim compares (default: its own).
    """

    id: str
    experiment: str  # as printed: "SE1a", "SE3a/SE3b"
    claim: str
    paper: str
    unit: str
    rule: str
    check: Callable[[Mapping[str, float]], bool] | None
    paper_value: float | None = None
    show: Callable[[Mapping[str, float]], str] | None = None
    figure: str | None = None
    needs: tuple[str, ...] = ()


def t_interval(values: Sequence[float], level: float = 0.95) -> tuple[float, float] | None:
    """The t-interval of the mean of ``values`` (None for fewer than two finite values)."""
    from scipy import stats

    x = np.asarray([v for v in values if v is not None and math.isfinite(v)], dtype=float)
    if x.size < 2:
        return None
    m = float(x.mean())
    half = float(stats.t.ppf(0.5 + level / 2, x.size - 1) * x.std(ddof=1) / math.sqrt(x.size))
    return (m - half, m + half)


def _finite(x: Any) -> float | None:
    try:
        f = float(x)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def _mean(values: Sequence[Any]) -> float:
    xs = [f for f in (_finite(v) for v in values) if f is not None]
    return float(np.mean(xs)) if xs else float("nan")


def aggregate(claim: Claim, observations: Mapping[int, Observation | None]) -> dict[str, Any]:
    """The measurements.json record of ``claim`` from its per-seed observations (None for a
    seed where it could not be observed, e.g. a failed run)."""
    seeds = sorted(observations)
    obs = {s: o for s, o in observations.items() if o is not None}
    keys = sorted(
        {
            k
            for o in obs.values()
            for k, v in o.items()
            if k != "note" and _finite(v) is not None or k == "measured"
        }
    )
    means = {k: _mean([o.get(k) for o in obs.values()]) for k in keys}
    per_seed = [
        _finite(observations[s].get("measured")) if observations[s] else None for s in seeds
    ]
    measured = means.get("measured", float("nan"))
    notes = sorted({str(o["note"]) for o in obs.values() if o.get("note")})
    missing = [s for s in seeds if observations[s] is None]
    if missing:
        notes.append(f"not observed for seed(s) {', '.join(map(str, missing))}")
    holds: bool | None = None
    if claim.check is not None:
        if math.isfinite(measured):
            holds = bool(claim.check(means))
        else:
            notes = ["not evaluable: " + ("; ".join(notes) if notes else "no value measured")]
    ci = t_interval(per_seed) if len(seeds) > 1 else None
    details = {k: _finite(v) for k, v in means.items() if k != "measured"}
    text = None
    if math.isfinite(measured):
        text = claim.show(means) if claim.show else _fmt(measured)
    return {
        "id": claim.id,
        "experiment": claim.experiment,
        "claim": claim.claim,
        "paper": claim.paper,
        "paper_value": claim.paper_value,
        "measured": _finite(measured),
        "measured_text": text,
        "unit": claim.unit,
        "seeds": seeds,
        "per_seed": per_seed,
        "ci95": None if ci is None else [ci[0], ci[1]],
        "holds": holds,
        "rule": claim.rule + (" Evaluated on the mean over seeds." if len(seeds) > 1 else ""),
        "details": details,
        "note": "; ".join(dict.fromkeys(notes)) or None,
        "figure": claim.figure,
    }


def not_evaluated(claim: Claim, seeds: Sequence[int], reason: str) -> dict[str, Any]:
    """The record of a claim that this reproduction could not evaluate (``holds: null``)."""
    rec = aggregate(claim, {s: None for s in seeds})
    rec.update(holds=None, note=f"not evaluated: {reason}", per_seed=[None] * len(seeds))
    return rec


def _fmt(x: float) -> str:
    if abs(x - round(x)) < 1e-9 and abs(x) >= 1:
        return f"{x:.0f}"
    return f"{x:.3g}"
