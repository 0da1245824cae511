"""Confidence intervals that stay in range: for proportions of trials, their differences, and
means over trials or over seeds. numpy only (no scipy), deterministic (fixed bootstrap seeds).

- ``wilson(k, n)``: the Wilson score interval of a proportion (Wilson 1927): inside [0, 1],
  never empty at k = 0 or k = n, close to nominal coverage even for small n.
- ``newcombe(k1, n1, k2, n2)``: the difference of two independent proportions by Newcombe's
  hybrid score method (Newcombe 1998, method 10; built from the two Wilson intervals): inside
  [-1, 1].
- ``bootstrap_mean(x)``: the percentile bootstrap interval of a mean; it lies within
  [min(x), max(x)], so inside any range the values obey.
- ``bootstrap_mean_difference(x, y)``: the same for mean(x) - mean(y), x and y resampled apart.
- ``seed_bootstrap(num, den)``: the percentile bootstrap over seeds (the independent
  replications of a run) of a pooled ratio sum(num) / sum(den) of the resampled seeds: a
  pooled proportion (successes over trials), a pooled mean (sums over counts), a mean of
  per-seed values (den 1), or a difference of two such.
- ``hull(a, b)``: the smallest interval containing both.

Which interval a claim uses, and how the verdict reads it, is ``ilgm.reproduce.claims``' rule.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from statistics import NormalDist

import numpy as np

__all__ = [
    "BOOTSTRAP_DRAWS",
    "LEVEL",
    "bootstrap_mean",
    "bootstrap_mean_difference",
    "hull",
    "newcombe",
    "seed_bootstrap",
    "wilson",
    "z_value",
]

LEVEL = 0.95
BOOTSTRAP_DRAWS = 10_000
_SEED = 20040716  # fixed: the same data give the same interval

Interval = tuple[float, float]


def z_value(level: float = LEVEL) -> float:
    """The standard normal quantile of a two-sided ``level`` interval (1.96 for 0.95)."""
    if not 0.0 < level < 1.0:
        raise ValueError(f"level must lie in (0, 1), got {level}")
    return NormalDist().inv_cdf(0.5 + level / 2.0)


def wilson(k: float, n: float, level: float = LEVEL) -> Interval | None:
    """The Wilson score interval of the proportion k / n (None when n = 0)."""
    if n < 0 or k < 0 or k > n:
        raise ValueError(f"need 0 <= k <= n, got k = {k}, n = {n}")
    if n == 0:
        return None
    z = z_value(level)
    p = k / n
    z2 = z * z
    centre = (p + z2 / (2 * n)) / (1 + z2 / n)
    half = z * math.sqrt(p * (1 - p) / n + z2 / (4 * n * n)) / (1 + z2 / n)
    lo, hi = centre - half, centre + half
    # Exact ends at k = 0 and k = n (rounding would leave 1e-17 outside).
    return (0.0 if k == 0 else max(0.0, lo), 1.0 if k == n else min(1.0, hi))


def newcombe(k1: float, n1: float, k2: float, n2: float, level: float = LEVEL) -> Interval | None:
    """The interval of p1 - p2 = k1/n1 - k2/n2 for two independent samples (Newcombe's hybrid
    score interval, method 10); None when either sample is empty."""
    a, b = wilson(k1, n1, level), wilson(k2, n2, level)
    if a is None or b is None:
        return None
    p1, p2 = k1 / n1, k2 / n2
    d = p1 - p2
    lo = d - math.sqrt((p1 - a[0]) ** 2 + (b[1] - p2) ** 2)
    hi = d + math.sqrt((a[1] - p1) ** 2 + (p2 - b[0]) ** 2)
    return (max(-1.0, lo), min(1.0, hi))


def _percentiles(stats: np.ndarray, level: float) -> Interval:
    lo, hi = np.quantile(stats, [(1 - level) / 2, (1 + level) / 2])
    return (float(lo), float(hi))


def bootstrap_mean(
    values: Sequence[float], level: float = LEVEL, draws: int = BOOTSTRAP_DRAWS, seed: int = _SEED
) -> Interval | None:
    """The percentile bootstrap interval of the mean of ``values`` (None when empty)."""
    x = np.asarray(values, dtype=float)
    if x.size == 0:
        return None
    if x.size == 1 or np.all(x == x[0]):
        return (float(x[0]), float(x[0]))
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, x.size, size=(draws, x.size))].mean(axis=1)
    lo, hi = _percentiles(means, level)
    return (max(lo, float(x.min())), min(hi, float(x.max())))


def bootstrap_mean_difference(
    x: Sequence[float],
    y: Sequence[float],
    level: float = LEVEL,
    draws: int = BOOTSTRAP_DRAWS,
    seed: int = _SEED,
) -> Interval | None:
    """The percentile bootstrap interval of mean(x) - mean(y), the two resampled apart."""
    a, b = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if a.size == 0 or b.size == 0:
        return None
    rng = np.random.default_rng(seed)
    ma = a[rng.integers(0, a.size, size=(draws, a.size))].mean(axis=1)
    mb = b[rng.integers(0, b.size, size=(draws, b.size))].mean(axis=1)
    return _percentiles(ma - mb, level)


def seed_bootstrap(
    num: Sequence[float],
    den: Sequence[float] | None = None,
    num2: Sequence[float] | None = None,
    den2: Sequence[float] | None = None,
    level: float = LEVEL,
    draws: int = BOOTSTRAP_DRAWS,
    seed: int = _SEED,
) -> Interval | None:
    """The percentile bootstrap over seeds (the independent replications of a run) of a
    pooled ratio: each draw resamples the seeds with replacement and computes
    sum(num) / sum(den) over the drawn seeds (den None: 1 per seed, the mean of num), minus
    sum(num2) / sum(den2) when ``num2`` is given. Per seed: successes and trials give the pooled
    proportion, sums and counts of samples the pooled mean. None for fewer than two seeds.
    Draws whose ratio is undefined (a zero denominator) are left out."""
    a = np.asarray(num, dtype=float)
    m = a.size
    if m < 2:
        return None
    b = np.ones(m) if den is None else np.asarray(den, dtype=float)
    rng = np.random.default_rng(seed)
    idx = rng.integers(0, m, size=(draws, m))
    with np.errstate(invalid="ignore", divide="ignore"):
        stats = a[idx].sum(axis=1) / b[idx].sum(axis=1)
        if num2 is not None:
            c = np.asarray(num2, dtype=float)
            d = np.ones(m) if den2 is None else np.asarray(den2, dtype=float)
            stats = stats - c[idx].sum(axis=1) / d[idx].sum(axis=1)
    stats = stats[np.isfinite(stats)]
    if stats.size == 0:
        return None
    return _percentiles(stats, level)


def hull(a: Interval | None, b: Interval | None) -> Interval | None:
    """The smallest interval containing both (either may be None)."""
    if a is None:
        return b
    if b is None:
        return a
    return (min(a[0], b[0]), max(a[1], b[1]))
