"""The measure functions on hand-made data: distributions, logs and extras with known answers."""

from __future__ import annotations

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.reproduce import QUICK, TINY, Budget, Claim, ReproduceError, aggregate, parse_only
from ilgm.reproduce.base import class_counts, outcome_kind, pick, pulling, single_digit
from ilgm.reproduce.claims import Above, Prop, not_evaluated
from ilgm.reproduce.data import TestData
from ilgm.reproduce.pipeline import measure
from ilgm.reproduce.report import causes_for, differences, differences_text
from ilgm.reproduce.se1a import azimuth_masses, elevation_masses, front_masses, uniform
from ilgm.reproduce.se2 import wrist_side_shares
from ilgm.reproduce.se3 import (
    constant_share_of_errors,
    counts_by_tilt,
    mean_scores,
    wrist_posture_counts,
)
from ilgm.reproduce.se4 import fig12_locations, inside_patch, plans_differ, untrained_locations
from ilgm.viz.figures import azimuth_edges, elevation_edges

AZ10 = np.arange(10) * 36.0 - 180.0  # the SE1a Hand Position azimuths: -180, -144, ..., 144
EL10 = np.linspace(-90.0, 90.0, 10)


# -- SE1a: masses of a distribution ----------------------------------------------------------


def test_mass_below_of_a_known_distribution():
    p = np.zeros((10, 10))
    p[3, 1] = 0.6  # elevation -70
    p[7, 8] = 0.3  # elevation 70
    p[0, 4] = 0.1  # elevation -10
    below, above = elevation_masses(p, EL10)
    assert below == pytest.approx(0.7) and above == pytest.approx(0.3)


def test_uniform_baselines():
    u = uniform(np.zeros((10, 10)))
    assert elevation_masses(u, EL10) == pytest.approx((0.5, 0.5))
    # Azimuth 0 and -180 are on neither side: 4 of 10 columns each side.
    assert azimuth_masses(u, AZ10) == pytest.approx((0.4, 0.4))
    assert front_masses(u, AZ10) == pytest.approx((0.5, 0.5))


def test_azimuth_sides_leave_out_near_and_far():
    p = np.zeros((10, 10))
    p[list(AZ10).index(0.0)] = 0.05  # near side: neither
    p[list(AZ10).index(-180.0)] = 0.05  # far side: neither
    p[list(AZ10).index(72.0), 2] = 0.2  # right
    p[list(AZ10).index(-36.0), 2] = 0.1  # left
    right, left = azimuth_masses(p, AZ10)
    assert right == pytest.approx(0.2) and left == pytest.approx(0.1)
    front, back = front_masses(p, AZ10)
    assert front == pytest.approx(0.8)  # azimuths 0, 72 and -36
    assert back == pytest.approx(0.5)


def test_map_edges_cover_the_circle_once():
    edges, order = azimuth_edges(AZ10)
    assert edges[0] == -180 and edges[-1] == 180 and np.all(np.diff(edges) > 0)
    assert len(order) == len(edges) - 1 and order[0] == order[-1] == 0  # -180 split at both ends
    e = elevation_edges(EL10)
    assert e[0] == -90 and e[-1] == 90 and len(e) == 11


# -- grasp classes and SE2 wrist sides -------------------------------------------------------


def _log(**cols) -> TestData:
    return TestData.from_columns("t", cols)


def test_class_counts():
    t = _log(
        success=[True, True, True, True, False, True],
        grasp_class=["power", "precision", "precision", "lateral pinch", "none", "precision"],
        n_digits=[3, 2, 4, 2, 5, 3],
    )
    c = class_counts(t)
    assert c["success"] == 5 and c["trials"] == 6
    assert (c["power"], c["precision"], c["lateral pinch"]) == (1, 3, 1)
    assert c["precision_2"] == 2  # one precision, one lateral pinch
    assert c["precision_3plus"] == 2


def test_single_digit_and_pulling_contacts():
    t = _log(
        success=[True, True, True, False], n_digits=[1, 2, 0, 1], min_dn=[-0.8, 0.3, 0.9, -0.5]
    )
    assert single_digit(t) == {"measured": pytest.approx(2 / 3), "count": 2, "success": 3}
    assert pulling(t) == {"measured": pytest.approx(1 / 3), "count": 1, "success": 3}
    assert pulling(_log(success=[True], n_digits=[2])) is None  # extras without min_dn


def test_wrist_side_shares():
    t = _log(
        success=[True, True, True, False],
        wrist_pos=[[0, 150, 0], [0, -50, 0], [0, 300, 0], [0, 900, 0]],
    )
    s = wrist_side_shares(t, top=100.0, bottom=60.0, object_top=200.0)
    assert s["success"] == 3
    assert s["above_top"] == pytest.approx(2 / 3)
    assert s["below_bottom"] == pytest.approx(1 / 3)
    assert s["above_object"] == pytest.approx(1 / 3)


# -- SE3 -------------------------------------------------------------------------------------


def _dowel_log() -> TestData:
    return _log(
        tilt=[0, 0, 45, 45, 90, 90],
        success=[True, False, False, False, True, False],
        lockman=[True, True, False, True, True, False],
        constant=[True, True, True, False, False, True],
        wrist_bank_deg=[-150.0, -100.0, 0.0, 0.0, -20.0, 0.0],
        grasp_class=["power", "none", "none", "none", "precision", "none"],
        score=[[4, 2, 0], [4, 4, 4], [2, 2, 2], [4, 3, 2], [4, 1, 0], [4, 4, 4]],
    )


def test_dowel_counts_and_classes():
    t = _dowel_log()
    assert counts_by_tilt(t) == {0.0: (1, 2, 2), 45.0: (0, 1, 2), 90.0: (1, 1, 2)}
    share, n = constant_share_of_errors(t)
    assert n == 4 and share == pytest.approx(3 / 4)
    assert wrist_posture_counts(t, 0.0) == (1, 0)  # the unsuccessful one is not counted
    assert mean_scores(t) == pytest.approx([22 / 6, 16 / 6, 12 / 6])
    assert list(outcome_kind(t)) == ["stable", "lockman", "failed", "lockman", "stable", "failed"]


# -- SE4 -------------------------------------------------------------------------------------


def test_se4_test_locations():
    cfg = load_config("se4")
    locs = untrained_locations(cfg)
    assert len(locs) == 100 and len(set(locs)) == 100
    inside = [x for x in locs if inside_patch(cfg, *x)]
    assert len(inside) == 81  # the centres of the grid's squares
    nodes = set(cfg.grid_nodes())
    assert not nodes & set(locs)  # none is a training location
    # The 19 others lie past the bottom (lower PAR) and right (higher MER) edges.
    for p, m in set(locs) - set(inside):
        assert p < cfg.gridPARmin or m > cfg.gridMERmax
    assert set(fig12_locations()) <= set(inside)


def test_plans_differ():
    a = _log(v_index=[1, 2, 3], h_index=[4, 5, 6], r_index=[7, 8, 9])
    b = _log(v_index=[1, 2, 0], h_index=[4, 0, 6], r_index=[7, 8, 9])
    assert list(plans_differ(a, b)) == [False, True, True]
    c = _log(v_index=[1], h_index=[4], r_index=[np.nan])
    assert list(plans_differ(c, c)) == [False]


# -- claims and records ----------------------------------------------------------------------

CLAIM = Claim("x.y", "SEx", "A claim.", "5", "count", "Holds if above 3.", Above(3.0))


def test_one_seed_record():
    rec = aggregate(CLAIM, {0: {"measured": 4, "aux": 1.5}})
    # A plain value per seed: no interval from one seed, so no verdict.
    assert rec["measured"] == 4 and rec["holds"] is None and rec["ci95"] is None
    assert "at least 5 seeds" in rec["note"]
    assert rec["details"] == {"aux": 1.5} and rec["per_seed"] == [4.0]
    # Trials beneath it: a Wilson interval from one seed, and a verdict.
    rec = aggregate(CLAIM, {0: {"measured": Prop(40, 50, scale=5)}})
    assert rec["measured"] == pytest.approx(4.0) and rec["holds"] is True
    lo, hi = rec["ci95"]
    assert 3.0 < lo < 4.0 < hi < 5.0 and "Wilson" in rec["ci_method"]


def test_seeds_mean_and_bootstrap_interval():
    vals = [5.0, 6.0, 4.5, 5.5, 7.0]
    rec = aggregate(CLAIM, {s: {"measured": v} for s, v in enumerate(vals)})
    assert rec["measured"] == pytest.approx(5.6)
    lo, hi = rec["ci95"]
    assert 4.5 <= lo < 5.6 < hi <= 7.0
    assert rec["holds"] is True and "bootstrap over 5 seeds" in rec["ci_method"]
    few = aggregate(CLAIM, {s: {"measured": v} for s, v in enumerate(vals[:3])})
    assert few["holds"] is None and few["ci95"] is not None  # 3 seeds: reported, not judged


def test_unevaluable_and_not_evaluated():
    rec = aggregate(CLAIM, {0: {"measured": float("nan"), "note": "no successful grasp"}})
    assert rec["holds"] is None and rec["measured"] is None
    assert "not evaluable" in rec["note"] and "no successful grasp" in rec["note"]
    info = aggregate(
        Claim("a.b", "SEx", "c", "p", "u", "Reported only.", None), {0: {"measured": 0.5}}
    )
    assert info["holds"] is None and info["measured"] == 0.5
    ne = not_evaluated(CLAIM, [0, 1], "needs both")
    assert ne["holds"] is None and ne["note"] == "not evaluated: needs both"


def test_comparison_is_not_evaluated_with_one_side():
    records = measure(["se3a"], {0: {}}, [0])
    cmp = [r for r in records if r["id"].startswith("se3.")]
    assert cmp and all(r["holds"] is None and "not evaluated" in r["note"] for r in cmp)
    assert all("se3b" in r["note"] for r in cmp)


def test_differences_are_generated_for_claims_that_fail():
    rec = aggregate(CLAIM, {0: {"measured": Prop(1, 10, scale=10)}})
    groups = differences([rec, aggregate(CLAIM, {0: {"measured": Prop(9, 10, scale=10)}})], QUICK)
    assert len(groups) == 1 and groups[0]["experiment"] == "SEx"
    assert len(groups[0]["items"]) == 1 and "this run: 1" in groups[0]["items"][0]
    text = differences_text([rec], QUICK)
    assert len(text) == 1 and "A claim." in text[0]
    assert any("MAXBABBLE" in c for c in causes_for("se2a.no_power", QUICK))
    assert not any("MAXBABBLE" in c for c in causes_for("se2a.no_power", Budget()))


# -- options -----------------------------------------------------------------------------------


def test_parse_only():
    assert parse_only("se2a, se3b") == ["se2a", "se3b"]
    assert parse_only("se3") == ["se3a", "se3b"]
    assert parse_only(None)[0] == "se1a" and len(parse_only(None)) == 7
    with pytest.raises(ReproduceError):
        parse_only("se9")


def test_budgets():
    assert QUICK.trials(10000) == 1000 and QUICK.trials(1000) == 300
    assert Budget().trials(45000) == 45000 and Budget().tests(200) == 200
    assert TINY.trials(45000) == 225 and TINY.trials(1000) == 40
    assert TINY.tests(200) == 20 and TINY.tests(64) == 6


def test_pick_spreads():
    assert pick([], 2) == [] and pick([5], 3) == [5]
    assert pick(list(range(10)), 3) == [0, 4, 9]  # round(4.5) is 4 (to even)


def test_azimuth_edges_of_a_range_that_does_not_go_round():
    """The simulator's Hand Position azimuths (-30..90, both ends preferred) are drawn where
    they are, not stretched round the circle."""
    az = np.linspace(-30.0, 90.0, 5)
    edges, order = azimuth_edges(az)
    assert np.allclose(edges, [-45.0, -15.0, 15.0, 45.0, 75.0, 105.0])
    assert list(order) == [0, 1, 2, 3, 4]
