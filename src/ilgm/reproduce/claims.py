"""Claims, the rules that judge them, and their records in measurements.json.

A ``Claim`` is written before any result is seen: what the paper says (``paper``), the rule
that decides whether this reproduction agrees (``rule``, in words, and ``test``, the same rule
as code), and the unit. A measurement function returns, per seed, an *observation*:
``{"measured": x, ...}`` plus the other quantities the rule needs, each either a plain number
(a value of the run, e.g. a probability mass of its trained weights) or a record of the trials
beneath it (``Prop``, ``PropDiff``, ``Mean``, ``MeanDiff``). ``aggregate`` pools the seeds,
gives every quantity a 95% interval and applies the rule to the intervals.

The rules, as a statistician would judge the claims (written before the results they judge;
docs/decisions.md, "Claims judged as a statistician would"):

1. Every quantity gets a 95% interval that stays in its range; no t-interval (near the ends of
   a proportion or a count it leaves the range):

   - a proportion of trials (``Prop``: k of n; a count of n trials is n times it): the Wilson
     score interval of the trials pooled over seeds;
   - a difference of two proportions (``PropDiff``): Newcombe's hybrid score interval;
   - a mean of per-trial values (``Mean``; ``MeanDiff`` for a difference of two): the
     percentile bootstrap over the pooled trials;
   - with two or more seeds each of these is widened to contain the percentile bootstrap over
     seeds of the same pooled quantity (the seeds are the independent replications of a run:
     their spread counts, and the trial-level interval keeps few seeds from giving a
     degenerate one);
   - a plain value per seed (no trials beneath it): the percentile bootstrap over seeds of
     its mean; it needs 2 seeds for an interval and MIN_SEEDS_FOR_VALUES (5) for a verdict
     (with fewer the interval of 2-4 draws is too narrow to judge by: reported, not judged).

   The reported value is the pooled estimate (sum of successes over sum of trials; the mean
   of all trials), a plain value's the mean over seeds.
2. A directional claim (more mass below than above; affordance on better than off) holds only
   if its 95% interval lies entirely on the claimed side of the no-learning baseline (the
   value the untrained learner gives: equal masses, no difference), or of the threshold the
   claim itself names ("most": 0.5). ``Above`` / ``Below``.
3. A number of the paper (6 of 10, 85 of 100, "none") holds if the paper's value lies inside
   our 95% interval. ``Contains``.
4. "Grasps are learned" holds if the test success rate lies above the random-plan density with
   the intervals apart: the lower end of the test success interval above the upper end of the
   success interval of the same test made with the untrained learner (plans drawn uniformly
   over the learner's own units). ``Apart``.
5. "A is more frequent than B" (power the most frequent class; two-digit grips rarer than
   three- or four-digit ones) holds likewise only with the intervals apart. ``Apart``.
6. Existence ("two-digit precision grips are among the learned grasps") is directional
   against zero: the interval of its share of the successful grasps lies above 0.

A claim whose value cannot be computed (no successful test grasp to classify, a run that
failed, a comparison missing one side) is recorded with ``holds: null`` and a ``note`` saying
why; so is a plain-valued claim with fewer than 5 seeds.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ilgm.analysis.intervals import (
    bootstrap_mean,
    bootstrap_mean_difference,
    hull,
    newcombe,
    seed_bootstrap,
    wilson,
)

__all__ = [
    "MIN_SEEDS_FOR_VALUES",
    "RECORD_KEYS",
    "AllOf",
    "Above",
    "Apart",
    "Below",
    "Claim",
    "Contains",
    "Mean",
    "MeanDiff",
    "Observation",
    "Prop",
    "PropDiff",
    "Summary",
    "aggregate",
    "not_evaluated",
    "summarize",
]

Observation = dict[str, Any]  # "measured" and other quantities; optional "note"
MIN_SEEDS_FOR_VALUES = 5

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
    "ci_method",
    "holds",
    "rule",
    "details",
    "note",
    "figure",
)


# -- the quantities -------------------------------------------------------------------------


@dataclass(frozen=True)
class Prop:
    """k successes of n trials; its value is ``scale`` k / n (``scale`` = n per seed for a
    count of n trials, e.g. 85 of 100)."""

    k: float
    n: float
    scale: float = 1.0

    @property
    def value(self) -> float:
        return self.scale * self.k / self.n if self.n else math.nan


@dataclass(frozen=True)
class PropDiff:
    """k1 / n1 - k2 / n2, two independent samples of trials."""

    k1: float
    n1: float
    k2: float
    n2: float

    @property
    def value(self) -> float:
        return self.k1 / self.n1 - self.k2 / self.n2 if self.n1 and self.n2 else math.nan


@dataclass(frozen=True)
class Mean:
    """The mean of per-trial values (e.g. a mismatch score of each test trial)."""

    samples: tuple[float, ...]

    def __init__(self, samples) -> None:
        x = np.asarray(samples, dtype=float).ravel()
        object.__setattr__(self, "samples", tuple(float(v) for v in x[np.isfinite(x)]))

    @property
    def value(self) -> float:
        return float(np.mean(self.samples)) if self.samples else math.nan


@dataclass(frozen=True)
class MeanDiff:
    """mean(a) - mean(b) of two independent samples of trials."""

    a: tuple[float, ...]
    b: tuple[float, ...]

    def __init__(self, a, b) -> None:
        object.__setattr__(self, "a", Mean(a).samples)
        object.__setattr__(self, "b", Mean(b).samples)

    @property
    def value(self) -> float:
        if not self.a or not self.b:
            return math.nan
        return float(np.mean(self.a) - np.mean(self.b))


_TRIALS = (Prop, PropDiff, Mean, MeanDiff)


@dataclass(frozen=True)
class Summary:
    """One quantity over the seeds: its value, its 95% interval (None when there is none),
    how the interval was made, and whether a verdict may read it (``judgeable``; else
    ``reason`` says why not)."""

    value: float
    interval: tuple[float, float] | None
    method: str
    judgeable: bool = True
    reason: str | None = None


def _finite(x: Any) -> float | None:
    try:
        f = float(x)
    except (TypeError, ValueError):
        return None
    return f if math.isfinite(f) else None


def summarize(items: Sequence[Any]) -> Summary:
    """The Summary of one quantity from its per-seed items (None for a seed without it): the
    rules of the module docstring."""
    xs = [x for x in items if x is not None]
    kinds = {type(x) for x in xs if isinstance(x, _TRIALS)}
    if len(kinds) > 1:
        raise TypeError(f"one quantity of several kinds over seeds: {sorted(map(str, kinds))}")
    kind = kinds.pop() if kinds else None
    many = len(xs) >= 2
    widened = " widened to the bootstrap over seeds" if many else ""
    if kind is Prop:
        k, n = sum(x.k for x in xs), sum(x.n for x in xs)
        scale = float(np.mean([x.scale for x in xs]))
        if n == 0:
            return Summary(math.nan, None, "no trials")
        ci = hull(wilson(k, n), seed_bootstrap([x.k for x in xs], [x.n for x in xs]))
        assert ci is not None
        return Summary(
            scale * k / n,
            (scale * ci[0], scale * ci[1]),
            f"Wilson score interval of {n:g} trials pooled over seeds{widened}",
        )
    if kind is PropDiff:
        k1, n1 = sum(x.k1 for x in xs), sum(x.n1 for x in xs)
        k2, n2 = sum(x.k2 for x in xs), sum(x.n2 for x in xs)
        if not n1 or not n2:
            return Summary(math.nan, None, "no trials")
        boot = seed_bootstrap(
            [x.k1 for x in xs], [x.n1 for x in xs], [x.k2 for x in xs], [x.n2 for x in xs]
        )
        return Summary(
            k1 / n1 - k2 / n2,
            hull(newcombe(k1, n1, k2, n2), boot),
            f"Newcombe's hybrid score interval of {n1:g} and {n2:g} trials{widened}",
        )
    if kind is Mean:
        pooled = [v for x in xs for v in x.samples]
        if not pooled:
            return Summary(math.nan, None, "no trials")
        sums = [sum(x.samples) for x in xs]
        counts = [len(x.samples) for x in xs]
        return Summary(
            float(np.mean(pooled)),
            hull(bootstrap_mean(pooled), seed_bootstrap(sums, counts)),
            f"percentile bootstrap of {len(pooled)} trials{widened}",
        )
    if kind is MeanDiff:
        a = [v for x in xs for v in x.a]
        b = [v for x in xs for v in x.b]
        if not a or not b:
            return Summary(math.nan, None, "no trials")
        boot = seed_bootstrap(
            [sum(x.a) for x in xs],
            [len(x.a) for x in xs],
            [sum(x.b) for x in xs],
            [len(x.b) for x in xs],
        )
        return Summary(
            float(np.mean(a) - np.mean(b)),
            hull(bootstrap_mean_difference(a, b), boot),
            f"percentile bootstrap of {len(a)} and {len(b)} trials (resampled apart){widened}",
        )
    vals = [f for f in (_finite(x) for x in xs) if f is not None]
    if not vals:
        return Summary(math.nan, None, "no value")
    ci = seed_bootstrap(vals)
    if len(vals) < MIN_SEEDS_FOR_VALUES:
        why = (
            f"a value per seed is judged over at least {MIN_SEEDS_FOR_VALUES} seeds "
            f"(here {len(vals)})"
        )
        method = (
            f"percentile bootstrap over {len(vals)} seeds"
            if ci is not None
            else "one seed: no interval"
        )
        return Summary(float(np.mean(vals)), ci, method, judgeable=False, reason=why)
    return Summary(float(np.mean(vals)), ci, f"percentile bootstrap over {len(vals)} seeds")


# -- the verdicts ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _Verdict:
    def judge(self, s: Mapping[str, Summary]) -> tuple[bool | None, str | None]:
        raise NotImplementedError

    @staticmethod
    def _interval(s: Mapping[str, Summary], stat: str) -> tuple[tuple | None, str | None]:
        q = s.get(stat)
        if q is None or not math.isfinite(q.value):
            return None, f"no value for {stat!r}"
        if not q.judgeable:
            return None, q.reason
        if q.interval is None:
            return None, f"no interval for {stat!r}"
        return q.interval, None


def _baseline(s: Mapping[str, Summary], baseline: float | str) -> float:
    """A number, or the pooled value of the named quantity (e.g. the untrained learner's)."""
    if isinstance(baseline, str):
        q = s.get(baseline)
        return math.nan if q is None else q.value
    return float(baseline)


@dataclass(frozen=True)
class Above(_Verdict):
    """Directional: the interval of ``stat`` lies above ``baseline`` (a number, or the name
    of a quantity of the observation: its pooled value)."""

    baseline: float | str
    stat: str = "measured"

    def judge(self, s):
        ci, why = self._interval(s, self.stat)
        b = _baseline(s, self.baseline)
        if ci is None or not math.isfinite(b):
            return None, why or f"no baseline {self.baseline!r}"
        return bool(ci[0] > b + _tie(b)), None


def _tie(b: float) -> float:
    """How far apart two values must be to count as different: rounding (a distribution left
    as it was by training gives the untrained learner's value to the last bits) is not
    learning."""
    return 1e-9 * max(1.0, abs(b))


@dataclass(frozen=True)
class Below(_Verdict):
    """Directional: the interval of ``stat`` lies below ``baseline`` (as ``Above``)."""

    baseline: float | str
    stat: str = "measured"

    def judge(self, s):
        ci, why = self._interval(s, self.stat)
        b = _baseline(s, self.baseline)
        if ci is None or not math.isfinite(b):
            return None, why or f"no baseline {self.baseline!r}"
        return bool(ci[1] < b - _tie(b)), None


@dataclass(frozen=True)
class Contains(_Verdict):
    """A number of the paper: ``value`` lies inside the interval of ``stat``."""

    value: float
    stat: str = "measured"

    def judge(self, s):
        ci, why = self._interval(s, self.stat)
        if ci is None:
            return None, why
        eps = 1e-9 * max(1.0, abs(self.value))
        return bool(ci[0] - eps <= self.value <= ci[1] + eps), None


@dataclass(frozen=True)
class Apart(_Verdict):
    """Intervals apart: the lower end of ``high``'s interval above the upper end of ``low``'s."""

    high: str
    low: str

    def judge(self, s):
        a, why_a = self._interval(s, self.high)
        b, why_b = self._interval(s, self.low)
        if a is None or b is None:
            return None, why_a or why_b
        return bool(a[0] > b[1]), None


@dataclass(frozen=True)
class AllOf(_Verdict):
    """Every part holds (False when one does not; else null when one cannot be judged)."""

    parts: tuple[_Verdict, ...] = field(default_factory=tuple)

    def __init__(self, *parts: _Verdict) -> None:
        object.__setattr__(self, "parts", tuple(parts))

    def judge(self, s):
        results = [p.judge(s) for p in self.parts]
        if any(r is False for r, _ in results):
            return False, None
        if all(r is True for r, _ in results):
            return True, None
        return None, next(w for r, w in results if r is None)

    def stats(self) -> list[str]:
        return [n for p in self.parts for n in _verdict_stats(p)]


def _verdict_stats(v: _Verdict) -> list[str]:
    if isinstance(v, AllOf):
        return v.stats()
    if isinstance(v, Apart):
        return [v.high, v.low]
    return [v.stat]  # type: ignore[attr-defined]


# -- claims and records ---------------------------------------------------------------------


@dataclass(frozen=True)
class Claim:
    """One of the paper's claims, with the rule that decides it (written before the results).

    ``test``: the verdict on the quantities' intervals (``Above``, ``Below``, ``Contains``,
    ``Apart``, ``AllOf``); None for a value reported without a claim (e.g. a test success rate
    the paper does not give), whose record has ``holds: null``. ``show(values) -> str``: the
    measured value for people (``values``: every quantity's pooled value by name).
    ``needs``: the experiments the claim compares (default: its own).
    """

    id: str
    experiment: str  # as printed: "SE1a", "SE3a/SE3b"
    claim: str
    paper: str
    unit: str
    rule: str
    test: _Verdict | None
    paper_value: float | None = None
    show: Callable[[Mapping[str, float]], str] | None = None
    figure: str | None = None
    needs: tuple[str, ...] = ()


def aggregate(claim: Claim, observations: Mapping[int, Observation | None]) -> dict[str, Any]:
    """The measurements.json record of ``claim`` from its per-seed observations (None for a
    seed where it could not be observed, e.g. a failed run)."""
    seeds = sorted(observations)
    obs = {s: o for s, o in observations.items() if o is not None}
    keys = sorted({k for o in obs.values() for k in o if k != "note"} | {"measured"})
    summaries = {k: summarize([obs[s].get(k) for s in seeds if s in obs]) for k in keys}
    values = {k: q.value for k, q in summaries.items()}

    def seed_value(o: Observation | None) -> float | None:
        if o is None:
            return None
        x = o.get("measured")
        return _finite(x.value if isinstance(x, _TRIALS) else x)

    per_seed = [seed_value(observations[s]) for s in seeds]
    main = summaries["measured"]
    measured = main.value
    notes = sorted({str(o["note"]) for o in obs.values() if o.get("note")})
    missing = [s for s in seeds if observations[s] is None]
    if missing:
        notes.append(f"not observed for seed(s) {', '.join(map(str, missing))}")
    holds: bool | None = None
    if claim.test is not None:
        if math.isfinite(measured):
            holds, why = claim.test.judge(summaries)
            if holds is None and why:
                notes.append(f"not judged: {why}")
        else:
            notes = ["not evaluable: " + ("; ".join(notes) if notes else "no value measured")]
    judged = set(_verdict_stats(claim.test)) if claim.test is not None else set()
    details: dict[str, Any] = {}
    for k, q in summaries.items():
        if k == "measured":
            continue
        details[k] = _finite(q.value)
        if q.interval is not None and (k in judged or isinstance(_first(obs, k), _TRIALS)):
            details[f"{k}_ci95"] = [q.interval[0], q.interval[1]]
    text = None
    if math.isfinite(measured):
        text = claim.show(values) if claim.show else _fmt(measured)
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
        "ci95": None if main.interval is None else [main.interval[0], main.interval[1]],
        "ci_method": main.method,
        "holds": holds,
        "rule": claim.rule,
        "details": details,
        "note": "; ".join(dict.fromkeys(notes)) or None,
        "figure": claim.figure,
    }


def _first(obs: Mapping[int, Observation], key: str) -> Any:
    for o in obs.values():
        if o.get(key) is not None:
            return o[key]
    return None


def not_evaluated(claim: Claim, seeds: Sequence[int], reason: str) -> dict[str, Any]:
    """The record of a claim that this reproduction could not evaluate (``holds: null``)."""
    rec = aggregate(claim, {s: None for s in seeds})
    rec.update(holds=None, note=f"not evaluated: {reason}", per_seed=[None] * len(seeds))
    return rec


def _fmt(x: float) -> str:
    if abs(x - round(x)) < 1e-9 and abs(x) >= 1:
        return f"{x:.0f}"
    return f"{x:.3g}"
