"""Claims judged as a statistician would (issue 14, item 6): the intervals stay in range and
cover at their level on known cases; the verdicts read the intervals as the rules say."""

from __future__ import annotations

import numpy as np
import pytest

from ilgm.analysis.intervals import (
    bootstrap_mean,
    bootstrap_mean_difference,
    hull,
    newcombe,
    seed_bootstrap,
    wilson,
)
from ilgm.reproduce import EXPERIMENTS
from ilgm.reproduce.claims import (
    Above,
    AllOf,
    Apart,
    Below,
    Claim,
    Contains,
    Mean,
    MeanDiff,
    Prop,
    PropDiff,
    aggregate,
    summarize,
)

# -- intervals -------------------------------------------------------------------------------


@pytest.mark.parametrize("n", [1, 5, 10, 100])
def test_wilson_stays_in_range_and_contains_the_estimate(n):
    for k in range(n + 1):
        lo, hi = wilson(k, n)
        assert 0.0 <= lo <= k / n <= hi <= 1.0
    assert wilson(0, n)[0] == 0.0 and wilson(n, n)[1] == 1.0
    assert wilson(0, n)[1] > 0.0  # never empty at zero successes
    assert wilson(0, 0) is None


def test_wilson_known_values():
    # Wilson (1927) / Newcombe (1998) Table I: 15 of 148 -> 0.0624 to 0.1605; 0 of 20 -> 0 to
    # 0.1611; 1 of 29 -> 0.0061 to 0.1718.
    for (k, n), want in (
        ((15, 148), (0.0624, 0.1605)),
        ((0, 20), (0.0, 0.1611)),
        ((1, 29), (0.0061, 0.1718)),
    ):
        assert wilson(k, n) == pytest.approx(want, abs=5e-5)


def test_wilson_coverage_on_a_known_case():
    rng = np.random.default_rng(0)
    for p, n in ((0.3, 50), (0.05, 40), (0.9, 20)):
        ks = rng.binomial(n, p, 4000)
        cover = np.mean([lo <= p <= hi for lo, hi in (wilson(k, n) for k in ks)])
        assert 0.92 <= cover <= 0.985, (p, n, cover)


def test_newcombe_known_value_and_range():
    # Newcombe (1998) Table II, example (a): 56/70 - 48/80 -> 0.0524 to 0.3339.
    assert newcombe(56, 70, 48, 80) == pytest.approx((0.0524, 0.3339), abs=5e-4)
    lo, hi = newcombe(0, 10, 10, 10)
    assert -1.0 <= lo <= -1.0 + 0.5 and hi < 0
    assert newcombe(0, 0, 1, 2) is None


def test_bootstrap_mean_range_and_coverage():
    x = [0.0, 0.0, 0.0, 4.0]
    lo, hi = bootstrap_mean(x)
    assert 0.0 <= lo <= 1.0 <= hi <= 4.0
    assert bootstrap_mean([3.0]) == (3.0, 3.0) and bootstrap_mean([]) is None
    rng = np.random.default_rng(1)
    hits = 0
    for _ in range(300):
        s = rng.normal(2.0, 1.0, 30)
        lo, hi = bootstrap_mean(s, draws=2000, seed=int(rng.integers(1 << 30)))
        hits += lo <= 2.0 <= hi
    assert 0.90 <= hits / 300 <= 0.99
    d = bootstrap_mean_difference([1, 2, 3, 4], [0, 0, 1, 1])
    assert d[0] > 0 and d[1] < 4


def test_seed_bootstrap_of_a_pooled_proportion():
    ks, ns = [2, 3, 0, 5, 1], [10, 10, 10, 10, 10]
    lo, hi = seed_bootstrap(ks, ns)
    assert 0.0 <= lo < 11 / 50 < hi <= 0.5
    assert seed_bootstrap([1], [10]) is None
    assert seed_bootstrap([0, 0, 0], [10, 10, 10]) == (0.0, 0.0)
    assert hull((0.1, 0.2), (0.15, 0.4)) == (0.1, 0.4) and hull(None, (1, 2)) == (1, 2)


# -- the quantities --------------------------------------------------------------------------


def test_proportions_pool_and_widen_over_seeds():
    one = summarize([Prop(3, 10)])
    assert one.value == pytest.approx(0.3) and one.interval == pytest.approx(wilson(3, 10))
    # Seeds that disagree widen the pooled Wilson interval.
    many = summarize([Prop(0, 20), Prop(20, 20), Prop(0, 20), Prop(20, 20), Prop(10, 20)])
    w = wilson(50, 100)
    assert many.value == pytest.approx(0.5)
    assert many.interval[0] < w[0] and many.interval[1] > w[1]
    assert 0.0 <= many.interval[0] and many.interval[1] <= 1.0
    # A count of n trials: n times the proportion's interval.
    c = summarize([Prop(85, 100, scale=100)])
    assert c.value == pytest.approx(85) and c.interval == pytest.approx(
        tuple(100 * v for v in wilson(85, 100))
    )


def test_never_below_zero():
    for q in (
        summarize([Prop(0, 10), Prop(1, 10)]),
        summarize([Mean([0, 0, 0, 1]), Mean([0, 0])]),
        summarize([0.0, 0.0, 0.01, 0.0, 0.0]),
    ):
        assert q.interval[0] >= 0.0


# -- the verdicts ----------------------------------------------------------------------------


def _claim(test, **kw):
    return Claim("t.x", "SEx", "c", "p", "u", "r", test, **kw)


def test_directional_needs_the_interval_clear_of_the_baseline():
    # 14 of 20 against a baseline 0.5: the point is above, the interval is not.
    rec = aggregate(_claim(Above(0.5)), {0: {"measured": Prop(14, 20)}})
    assert rec["measured"] == pytest.approx(0.7) and rec["holds"] is False
    rec = aggregate(_claim(Above(0.5)), {0: {"measured": Prop(70, 100)}})
    assert rec["holds"] is True
    rec = aggregate(
        _claim(Below(0.0)), {0: {"measured": MeanDiff([1, 1, 2, 1, 1] * 10, [3, 3, 4] * 10)}}
    )
    assert rec["holds"] is True
    # A baseline by name: the untrained learner's value.
    vals = {s: {"measured": 0.3 + 0.01 * s, "baseline": 0.25} for s in range(5)}
    assert aggregate(_claim(Above("baseline")), vals)["holds"] is True
    vals = {s: {"measured": 0.3 + 0.01 * s, "baseline": 0.31} for s in range(5)}
    assert aggregate(_claim(Above("baseline")), vals)["holds"] is False


def test_paper_value_inside_the_interval():
    c = _claim(Contains(6.0), paper_value=6.0)
    assert aggregate(c, {0: {"measured": Prop(4, 10, scale=10)}})["holds"] is True  # 1.7..6.9
    assert aggregate(c, {0: {"measured": Prop(1, 10, scale=10)}})["holds"] is False
    none = _claim(Contains(0.0))
    assert aggregate(none, {0: {"measured": Prop(0, 50)}})["holds"] is True
    assert aggregate(none, {0: {"measured": Prop(2, 50)}})["holds"] is False


def test_learned_means_above_random_plans_with_intervals_apart():
    c = _claim(Apart("measured", "random"))
    apart = {"measured": Prop(30, 200), "random": Prop(3, 200)}
    close = {"measured": Prop(9, 200), "random": Prop(3, 200)}  # > random, intervals overlap
    assert aggregate(c, {0: apart})["holds"] is True
    rec = aggregate(c, {0: close})
    assert rec["holds"] is False and "random_ci95" in rec["details"]
    rec = aggregate(c, {0: {"measured": Prop(9, 200), "random": None}})
    assert rec["holds"] is None and "random" in rec["note"]


def test_all_of_and_existence():
    both = _claim(AllOf(Above(0.0), Above(0.0, "pronated")))
    assert aggregate(both, {0: {"measured": Prop(1, 9), "pronated": Prop(2, 9)}})["holds"]
    assert not aggregate(both, {0: {"measured": Prop(0, 9), "pronated": Prop(2, 9)}})["holds"]
    # Existence over seeds: present in one of ten seeds is not shown to be learned.
    exist = _claim(Above(0.0))
    rare = {s: {"measured": Prop(1 if s == 0 else 0, 30)} for s in range(10)}
    assert aggregate(exist, rare)["holds"] is False
    common = {s: {"measured": Prop(1 if s % 2 else 0, 30)} for s in range(10)}
    assert aggregate(exist, common)["holds"] is True


def test_difference_of_proportions():
    c = _claim(Above(0.0))
    assert aggregate(c, {0: {"measured": PropDiff(40, 100, 20, 100)}})["holds"] is True
    assert aggregate(c, {0: {"measured": PropDiff(25, 100, 20, 100)}})["holds"] is False


def test_every_claim_rule_is_a_verdict_or_reported():
    for exp in EXPERIMENTS.values():
        for c in exp.claims:
            assert c.test is None or hasattr(c.test, "judge"), c.id
            if c.test is None:
                assert c.rule.startswith("Reported only"), c.id
            if isinstance(c.test, Contains):
                assert c.paper_value is not None and c.test.value == c.paper_value, c.id


def test_directional_claim_is_not_won_by_rounding():
    """A distribution training left as it was (its value the untrained baseline's to the last
    bits, as SE1a's masses under hpLearning alone) lies neither above nor below it."""
    vals = {s: {"measured": 0.40000000000000024, "baseline": 0.39999999999999997} for s in range(5)}
    assert aggregate(_claim(Above("baseline")), vals)["holds"] is False
    vals = {s: {"measured": 0.39999999999999997, "baseline": 0.40000000000000024} for s in range(5)}
    assert aggregate(_claim(Below("baseline")), vals)["holds"] is False
