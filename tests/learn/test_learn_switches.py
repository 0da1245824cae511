"""The learner's switches of the original profile (D17): each one's test fails if the switch
does nothing. f hpLearning (the chosen H unit alone, 5 eta / MAXROTATE), g's repeated update,
e's H-only punishment, h testChoice ('fires first'), i hpRanges, j se4Coding."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import affordance, make_learner, training_conditions
from ilgm.learn import Learner, location_code
from ilgm.learn.affordance import location_code_nearest, nearest_index


def _learner(**kw) -> Learner:
    base = dict(
        n_affordance=3,
        hand_position_shape=(6, 5, 1),
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=(4, 3, 1),
        randomness=0.0,
        max_rotate=4,
        eta=0.5,
    )
    base.update(kw)
    return Learner(**base)


A = np.array([1.0, 0.5, 0.0])


# -- f: hpLearning ----------------------------------------------------------------------------


def test_hp_learning_alone_reinforces_the_chosen_unit_alone_at_five_times_the_rate():
    spread, alone = _learner(), _learner(hand_position_spread=False, hand_position_rate_scale=5.0)
    assert alone.eta_AH == pytest.approx(5 * 0.5 / 4) and spread.eta_AH == pytest.approx(0.5 / 4)
    assert alone.eta_AV == spread.eta_AV  # the other rates as D4
    rng_a, rng_b = np.random.default_rng(1), np.random.default_rng(1)
    pa, pb = spread.plan(A, rng_a), alone.plan(A, rng_b)
    assert pa.h_index == pb.h_index  # the same choice; only the learning differs
    w_spread, w_alone = spread.W_AH.copy(), alone.W_AH.copy()
    spread.learn(1.0)
    alone.learn(1.0)
    d_spread = spread.W_AH - w_spread
    d_alone = alone.W_AH - w_alone
    # Alone: one row (the chosen unit) changes, by 5 eta / MAXROTATE * rs * A.
    changed = np.flatnonzero(np.abs(d_alone).sum(axis=1))
    assert list(changed) == [pb.h_index]
    np.testing.assert_allclose(d_alone[pb.h_index], 5 * 0.5 / 4 * A)
    # Spread: the neighbours change too (the population code of eq. 9).
    assert np.count_nonzero(np.abs(d_spread).sum(axis=1)) > 1
    # The H code reaches R alone as well (the simulator's hand_off.firingRate tombstone).
    assert np.count_nonzero(alone._h_code) == 1


def test_hp_learning_alone_plan_value_is_the_preferred_value():
    alone = _learner(hand_position_spread=False)
    plan = alone.plan(A, np.random.default_rng(3))
    np.testing.assert_allclose(plan.h, alone.hand_position.preferred[plan.h_index])


def test_config_maps_hp_learning():
    cfg = load_config("se1b", {"hpLearning": "alone"})
    learner = make_learner(cfg)
    assert learner.eta_AH == pytest.approx(5 * cfg.eta / cfg.MAXROTATE)
    assert not learner.hand_position_spread
    paper = make_learner(load_config("se1b"))
    assert paper.eta_AH == pytest.approx(cfg.eta / cfg.MAXROTATE) and paper.hand_position_spread


# -- g and e: repeated and H-only updates -----------------------------------------------------


def test_repeats_equal_that_many_updates():
    a, b = _learner(), _learner()
    for learner in (a, b):
        learner.plan(A, np.random.default_rng(5))
    a.learn(0.8, repeats=30)
    for _ in range(30):
        b._pending = True  # the same plan learned from again (white box)
        b.learn(0.8)
    for name in ("W_AV", "W_AH", "W_VR", "W_HR", "W_AR"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name))
    c = _learner()
    c.plan(A, np.random.default_rng(5))
    c.learn(0.8)
    assert not np.array_equal(c.W_AH, a.W_AH)
    with pytest.raises(ValueError):
        c.plan(A, np.random.default_rng(5))
        c.learn(0.8, repeats=0)


def test_learn_hand_position_changes_w_ah_alone():
    learner = _learner()
    plan = learner.plan(A, np.random.default_rng(2))
    before = learner.get_state()
    learner.learn_hand_position(-0.5)
    after = learner.get_state()
    for name in ("W_AV", "W_VR", "W_HR", "W_AR"):
        np.testing.assert_array_equal(after[name], before[name])
    d = after["W_AH"] - before["W_AH"]
    np.testing.assert_allclose(d, np.multiply.outer(learner.eta_AH * -0.5 * learner._h_code, A))
    assert d[plan.h_index].sum() < 0
    with pytest.raises(RuntimeError):
        learner.learn(1.0)  # the plan counts as learned from


# -- h: testChoice ---------------------------------------------------------------------------


def _fires_distribution(p: np.ndarray, threshold: float = 0.2, rounds: int = 5) -> np.ndarray:
    """The exact choice probabilities of 'fires first' (enumerating who fires)."""
    q = np.clip(p / p.max() - threshold, 0.0, 1.0)
    n = p.size
    live = np.flatnonzero(q > 0)  # units that can fire (few: enumerate who fires)
    win = np.zeros(n)
    none = 1.0
    for fired in itertools.product((0, 1), repeat=live.size):
        f = np.array(fired, dtype=bool)
        prob = np.prod(np.where(f, q[live], 1 - q[live]))
        if f.any():
            win[live[f]] += prob / f.sum()
        else:
            none = prob
    # A round where none fires is repeated, up to `rounds`; then a uniform pick.
    total = win * sum(none**r for r in range(rounds)) + none**rounds / n
    return total


def test_fires_first_choice_frequencies():
    learner = _learner(test_choice="fires")
    p = np.array([0.5, 0.3, 0.15, 0.05])
    rng = np.random.default_rng(0)
    counts = np.bincount([learner._fire(p, rng) for _ in range(20000)], minlength=4)
    expected = _fires_distribution(p)
    np.testing.assert_allclose(counts / counts.sum(), expected, atol=0.012)
    # Not the distribution itself: the last unit never fires (0.05 / 0.5 - 0.2 < 0), and the
    # first wins less often than its share under 'sample' would suggest.
    assert counts[3] == 0 and abs(expected[0] - p[0]) > 0.03


def test_test_choice_switch_changes_the_test_plans():
    cfg = load_config("se1b", {"testChoice": "fires"})
    fires = make_learner(cfg)
    sample = make_learner(load_config("se1b"))
    assert fires.test_choice == "fires" and sample.test_choice == "sample"
    # Shape the H distribution: one strong unit, many weak ones.
    for learner in (fires, sample):
        learner.W_AH[:] = 0.01
        learner.W_AH[5] = 1.0
        learner.W_AH[7] = 0.5
    a = np.ones(1)
    rng_f, rng_s = np.random.default_rng(9), np.random.default_rng(9)
    hf = [fires.plan(a, rng_f, testing=True).h_index for _ in range(3000)]
    hs = [sample.plan(a, rng_s, testing=True).h_index for _ in range(3000)]
    p = sample.hand_position_distribution(a).flat
    # Sampling follows p; firing picks among units above 0.2 of the max: only 5 and 7.
    assert set(hf) == {5, 7}
    assert len(set(hs)) > 2
    assert abs(np.mean(np.array(hs) == 5) - p[5]) < 0.03
    assert np.mean(np.array(hf) == 5) == pytest.approx(_fires_distribution(p)[5], abs=0.03)
    # Training is untouched by the switch.
    r1, r2 = np.random.default_rng(4), np.random.default_rng(4)
    assert fires.plan(a, r1) == sample.plan(a, r2)


# -- i: hpRanges -----------------------------------------------------------------------------


def test_hp_ranges_simulator():
    sim = make_learner(load_config("se3b", {"hpRanges": "simulator"}))
    full = make_learner(load_config("se3b"))
    az, el, rad = sim.hand_position.axes
    np.testing.assert_allclose(az, np.linspace(-30, 90, 5))
    np.testing.assert_allclose(el, np.linspace(-60, 60, 5))
    np.testing.assert_allclose(rad, [400.0] * 5)  # SE3's 5 radius units, all at 400
    bank = sim.wrist_rotation.axes[0]
    assert bank[0] == -180.0 and bank[-1] == 10.0 and len(bank) == 12
    assert not sim.hand_position.dimensions[0].circular
    assert full.hand_position.axes[0][0] == -180.0 and full.wrist_rotation.axes[0][-1] == 80.0
    plan = sim.plan(np.ones(10), np.random.default_rng(0))
    assert -30 <= plan.h[0] <= 90 and -60 <= plan.h[1] <= 60 and plan.h[2] == pytest.approx(400)
    assert -180 <= plan.r[0] <= 10


# -- j: se4Coding ----------------------------------------------------------------------------


def test_nearest_node_code():
    rng = ((-45.0, 45.0), (-45.0, 45.0))
    at_node = location_code_nearest(-25.0, 15.0, *rng)  # node (2, 6)
    near = location_code_nearest(-27.0, 18.0, *rng)
    np.testing.assert_array_equal(near, at_node)  # off-node: the nearest node's code
    grid = at_node.reshape(10, 10)
    assert grid[2, 6] == 1.0
    assert grid[3, 6] == pytest.approx(np.exp(-1)) and grid[3, 7] == pytest.approx(np.exp(-2))
    assert grid[2, 8] == pytest.approx(np.exp(-4))
    assert grid[6, 6] == 0.0  # exp(-16) < 1e-5: zero, as PopulationCode.encode
    # Clipped at the edges: beyond the patch is the edge node.
    np.testing.assert_array_equal(
        location_code_nearest(80.0, -70.0, *rng), location_code_nearest(45.0, -45.0, *rng)
    )
    # A midpoint goes to the lower node; the fractional code would differ from both.
    assert nearest_index(-40.0, -45.0, 45.0, 10) == 0 and nearest_index(-39.9, -45, 45, 10) == 1
    frac = location_code(-27.0, 18.0, *rng)
    assert not np.allclose(frac, near)


def test_se4_coding_switch_in_the_session_conditions():
    paper = load_config("se4")
    sim = load_config("se4", {"se4Coding": "nearest"})
    assert sim.gridRAD == 1300.0 and paper.gridRAD == 1100.0
    cp, cs = training_conditions(paper), training_conditions(sim)
    assert len(cp) == len(cs) == 100
    rp = np.linalg.norm(cp[0].scene.center - np.array([0.0, 0.0, -750.0]))
    rs = np.linalg.norm(cs[0].scene.center - np.array([0.0, 0.0, -750.0]))
    assert rp == pytest.approx(1100) and rs == pytest.approx(1300)
    off = (-40.0, 23.0)  # nearest node PAR -45, MER 25
    np.testing.assert_array_equal(
        affordance(sim, location=off), affordance(sim, location=(-45.0, 25.0))
    )
    assert not np.array_equal(
        affordance(paper, location=off), affordance(paper, location=(-45.0, 25.0))
    )
