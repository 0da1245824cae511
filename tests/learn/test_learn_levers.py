"""The learner's levers (issue 31): layerActivation (eq. 7 or footnote 1's softmax, with
softmaxTemperature), rewardAggregate (eq. 16's sum or the mean), testChoice argmax. Their
defaults give today's learner bit for bit (recorded on main before the switches existed);
each lever changes the probabilities, the choice or the weights as its rule says, on small
cases computed by hand; a seed gives one log."""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.learn import Learner, kernels, reference
from ilgm.learn.choice import most_probable
from ilgm.learn.weights import mean_update

# Recorded on main at a4227ff (before the switches): the picks' digest and each matrix's
# sum and sum of squares after `_drive` (tests/learn, issue 31).
BEFORE = {
    ("sample", "attempt"): (
        "39b39b6c923c88ad",
        {
            "W_AH": [91.96659235801127, 72.580501212173],
            "W_AR": [168.61595993633694, 1114.8734779965844],
            "W_AV": [45.499990763692956, 100.99134738500904],
            "W_HR": [514.4453149010169, 327.2869058996037],
            "W_VR": [164.8627504430824, 274.673084119536],
        },
    ),
    ("sample", "reach"): (
        "f9c56508f80d19c5",
        {
            "W_AH": [70.00180266673178, 39.327028893165604],
            "W_AR": [187.85637294335103, 2632.384456984947],
            "W_AV": [52.07149167899268, 154.1618752118158],
            "W_HR": [537.4572666566655, 534.300449858387],
            "W_VR": [180.19209433804502, 698.1962218579569],
        },
    ),
    ("fires", "attempt"): ("ebb4f0443b2cf775", None),  # weights as ("sample", "attempt")
    ("fires", "reach"): ("1935200f552416cf", None),  # weights as ("sample", "reach")
}


def _learner(**kw) -> Learner:
    base = dict(
        n_affordance=3,
        hand_position_shape=(6, 5, 2),
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=(4, 3, 2),
        randomness=0.3,
        max_rotate=3,
        eta=0.5,
    )
    base.update(kw)
    return Learner(**base)


def _drive(learner: Learner, n: int = 120, seed: int = 7) -> tuple[str, list]:
    """n reaches of 3 attempts, rewarded by a fixed rule of the plan, then 30 test plans."""
    rng = np.random.default_rng(seed)
    picks = []
    for t in range(n):
        learner.plan_reach(np.array([1.0, 0.5 * (t % 3), 0.25]), rng)
        best = -1.0
        for _ in range(3):
            p = learner.plan_rotation(rng)
            rs = 1.2 if (p.h_index + p.r_index) % 4 == 0 else -0.05
            best = max(best, rs)
            learner.learn(rs)
            picks.append([p.v_index, p.h_index, p.r_index])
        if learner.hand_position_update == "reach":
            learner.learn_reach_hand_position(best)
    for _ in range(30):
        p = learner.plan(np.array([1.0, 0.5, 0.25]), rng, testing=True)
        picks.append([p.v_index, p.h_index, p.r_index])
    return hashlib.sha256(json.dumps(picks).encode()).hexdigest()[:16], picks


@pytest.mark.parametrize("backend", ["numba", "numpy"])
@pytest.mark.parametrize("choice,hp", list(BEFORE))
def test_the_defaults_are_todays_learner(backend, choice, hp):
    learner = _learner(backend=backend, test_choice=choice)
    learner.hand_position_update = hp
    digest, _ = _drive(learner)
    want, sums = BEFORE[(choice, hp)]
    sums = sums or BEFORE[("sample", hp)][1]
    assert digest == want
    for name, w in learner.get_state().items():
        assert [w.sum(), (w * w).sum()] == pytest.approx(sums[name], rel=1e-12), name


def test_the_profiles_keep_todays_learner():
    # the mujoco profile's learner was chosen by tuning (issue 31, item 3): its own test
    for profile in ("paper", "original", "hybrid"):
        cfg = load_config("se4", {"profile": profile})
        assert (cfg.layerActivation, cfg.rewardAggregate) == ("eq7", "sum"), profile
        learner = make_learner(cfg)
        assert learner.layer_activation == "eq7" and learner.reward_aggregate == "sum"
        assert (learner._t_v, learner._t_h, learner._t_r) == (0.0, 0.0, 0.0)
        assert set(learner.get_state()) == {"W_AV", "W_AH", "W_VR", "W_HR", "W_AR"}
    assert load_config("se4").testChoice == "sample"


def test_the_mujoco_profile_takes_the_tuned_learner():
    cfg = load_config("se4", {"profile": "mujoco"})
    learner = make_learner(cfg)
    assert (learner.layer_activation, learner.reward_aggregate) == ("softmax", "mean")
    assert learner.randomness == 0.05 and cfg.testChoice == "argmax"
    # temperature 0.3 in units of each layer's rate (eta_AH = eta / MAXROTATE for H)
    assert learner._t_h == pytest.approx(0.3 * cfg.eta / cfg.MAXROTATE)


def test_the_config_reaches_the_learner():
    cfg = load_config(
        "se4",
        {
            "layerActivation": "softmax",
            "softmaxTemperature": 0.5,
            "rewardAggregate": "mean",
            "testChoice": "argmax",
        },
    )
    learner = make_learner(cfg)
    assert learner.layer_activation == "softmax" and learner.reward_aggregate == "mean"
    assert learner.test_choice == "argmax"
    # The temperature in units of each layer's rate (eta / MAXROTATE for V and H, eta for R).
    assert learner._t_h == pytest.approx(0.5 * cfg.eta / cfg.MAXROTATE)
    assert learner._t_v == pytest.approx(0.5 * cfg.eta / cfg.MAXROTATE)
    assert learner._t_r == pytest.approx(0.5 * cfg.eta)
    assert {"N_AV", "N_AH", "N_VR", "N_HR", "N_AR"} <= set(learner.get_state())


# -- layerActivation ----------------------------------------------------------------------


@pytest.mark.parametrize("k", [kernels, reference])
def test_softmax_of_a_three_unit_layer_by_hand(k):
    net = np.array([1.0, 2.0, 3.0])
    # exp(net / 0.5) / sum: e^2, e^4, e^6 over their sum.
    e = [math.exp(2.0), math.exp(4.0), math.exp(6.0)]
    by_hand = [x / sum(e) for x in e]
    assert list(k.activate(net, 0.5)) == pytest.approx(by_hand, rel=1e-12)
    assert list(k.activate(net, 0.5)) == pytest.approx([0.015876, 0.117310, 0.866813], abs=1e-6)
    # Temperature 0 is eq. 7: 1/6, 2/6, 3/6; a negative net input is rectified to 0 there
    # and keeps a share under the softmax.
    assert list(k.activate(net, 0.0)) == pytest.approx([1 / 6, 2 / 6, 3 / 6], rel=1e-12)
    neg = np.array([-1.0, 1.0, 1.0])
    assert list(k.activate(neg, 0.0)) == [0.0, 0.5, 0.5]
    e = [math.exp(-1.0), math.exp(1.0)]
    assert k.activate(neg, 1.0)[0] == pytest.approx(e[0] / (e[0] + 2 * e[1]), rel=1e-12)
    # Equal net inputs (an untrained layer) are uniform under both.
    for t in (0.0, 0.3):
        assert list(k.activate(np.full(4, 0.7), t)) == pytest.approx([0.25] * 4)


def test_softmax_sets_the_layers_distribution_and_choice():
    kw = dict(
        n_affordance=1,
        hand_position_shape=(3, 1, 1),
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=None,
        randomness=0.0,
        max_rotate=None,
        eta=0.5,
    )
    eq7 = Learner(**kw)
    soft = Learner(**kw, layer_activation="softmax", softmax_temperature=2.0)
    for L in (eq7, soft):
        L.W_AH[:, 0] = [1.0, 2.0, 3.0]
    a = np.array([1.0])
    # T = 2 x eta_AH = 1 (MAXROTATE N/A): exp(1), exp(2), exp(3) over their sum.
    e = np.exp([1.0, 2.0, 3.0])
    p_soft = soft.hand_position_distribution(a).flat
    np.testing.assert_allclose(p_soft, e / e.sum(), rtol=1e-12)
    np.testing.assert_allclose(eq7.hand_position_distribution(a).flat, [1 / 6, 1 / 3, 1 / 2])
    # The same uniforms pick by the inverse CDF: u_pick = 0.15 lands in unit 0 under eq. 7
    # (cumulative 1/6) and in unit 1 under the softmax (cumulative 0.090, 0.335).
    u = np.array([0.5, 0.5, 0.9, 0.15])
    args = (eq7.W_AV, eq7.W_AH, a, 0.0, 0.0, u)
    assert kernels.reach(*args, 0.0, 0.0)[3] == 0
    assert kernels.reach(*args, 0.0, soft._t_h)[3] == 1
    assert reference.reach(*args, 0.0, soft._t_h)[3] == 1


@pytest.mark.parametrize("k", [kernels, reference])
def test_softmax_product_of_the_wrist_inputs_is_the_softmax_of_their_sum(k):
    rng = np.random.default_rng(0)
    W_VR, W_HR, W_AR = rng.random((5, 3)), rng.random((5, 4)), rng.random((5, 2))
    v, h, a = rng.random(3), rng.random(4), rng.random(2)
    p = k.wrist_probability(W_VR, W_HR, W_AR, v, h, a, 0.2)
    net = W_VR @ v + W_HR @ h + W_AR @ a
    np.testing.assert_allclose(p, reference.softmax(net, 0.2), rtol=1e-10)
    eq12 = reference.normalise(
        reference.normalise(W_VR @ v)
        * reference.normalise(W_HR @ h)
        * reference.normalise(W_AR @ a)
    )
    np.testing.assert_allclose(k.wrist_probability(W_VR, W_HR, W_AR, v, h, a, 0.0), eq12)


# -- testChoice argmax --------------------------------------------------------------------


def test_argmax_takes_the_most_probable_unit_and_draws_among_ties():
    rng = np.random.default_rng(3)
    assert {most_probable(np.array([0.2, 0.5, 0.3]), rng) for _ in range(20)} == {1}
    tied = np.array([0.4, 0.2, 0.4])
    picks = [most_probable(tied, rng) for _ in range(200)]
    assert set(picks) == {0, 2} and 60 < picks.count(0) < 140
    # One uniform per choice, tie or not: the generator moves the same way.
    a, b = np.random.default_rng(5), np.random.default_rng(5)
    most_probable(np.array([0.1, 0.9]), a)
    b.random()
    assert a.random() == b.random()


def test_argmax_at_test_time_picks_each_layers_mode():
    learner = _learner(test_choice="argmax")
    rng = np.random.default_rng(1)
    for t in range(60):
        learner.plan(np.array([1.0, 0.5, 0.25]), rng)
        learner.learn(1.2 if t % 2 else -0.05)
    A = np.array([1.0, 0.5, 0.25])
    plan = learner.plan(A, rng, testing=True)
    assert plan.v_index == int(np.argmax(learner.virtual_finger_distribution(A).flat))
    assert plan.h_index == int(np.argmax(learner.hand_position_distribution(A).flat))
    p_r = learner.wrist_rotation_distribution(A, plan.v_index, plan.h_index).flat
    assert plan.r_index == int(np.argmax(p_r))
    sampled = _learner(test_choice="sample")
    sampled.set_state(learner.get_state())
    rng = np.random.default_rng(2)
    assert {sampled.plan(A, rng, testing=True).h_index for _ in range(40)} != {plan.h_index}


# -- rewardAggregate ----------------------------------------------------------------------


def test_mean_update_is_the_credit_weighted_mean_by_hand():
    W0 = np.array([[0.1], [0.1]])
    W, N = W0.copy(), np.ones((2, 1))
    y, x = np.array([1.0, 0.5]), np.array([1.0])
    for k in (0.6, -0.05, 0.3):  # eta rs of three trials
        mean_update(W, W0, N, k, y, x)
    # Unit 0, credit 1 each time: (0.6 - 0.05 + 0.3) / (1 + 3) over its initial weight.
    assert W[0, 0] == pytest.approx(0.1 + 0.85 / 4, rel=1e-12)
    # Unit 1, credit 0.5 each time: 0.5 (0.85) / (1 + 1.5).
    assert W[1, 0] == pytest.approx(0.1 + 0.5 * 0.85 / 2.5, rel=1e-12)
    assert N[:, 0].tolist() == [4.0, 2.5]


def _one_hot_h(**kw) -> Learner:
    return Learner(
        n_affordance=1,
        hand_position_shape=(4, 1, 1),
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=None,
        randomness=1.0,
        max_rotate=None,
        eta=0.5,
        hand_position_spread=False,
        **kw,
    )


def test_the_mean_tends_to_the_expected_reward_the_sum_grows():
    s, m = _one_hot_h(), _one_hot_h(reward_aggregate="mean")
    w0 = s.W_AH.copy()
    rng_s, rng_m = np.random.default_rng(4), np.random.default_rng(4)
    tried: dict[int, list[float]] = {}
    for t in range(400):
        ps, pm = s.plan(np.array([1.0]), rng_s), m.plan(np.array([1.0]), rng_m)
        assert ps.h_index == pm.h_index  # Randomness 1: the same uniform choices
        rs = (1.2, -0.05, 0.5, 0.9)[ps.h_index] if t % 3 else -0.05
        tried.setdefault(ps.h_index, []).append(rs)
        s.learn(rs)
        m.learn(rs)
    for unit, rewards in tried.items():
        n = len(rewards)
        # The sum: eta rs summed; the mean: eta x the mean with the prior's trial of 0.
        assert s.W_AH[unit, 0] - w0[unit, 0] == pytest.approx(0.5 * sum(rewards), rel=1e-9)
        assert m.W_AH[unit, 0] - w0[unit, 0] == pytest.approx(0.5 * sum(rewards) / (n + 1))
    # A unit rewarded 1.2 two times in three: eta (2 x 1.2 - 0.05) / 3 = 0.39, whatever n.
    assert m.W_AH[0, 0] - w0[0, 0] == pytest.approx(0.5 * (2 * 1.2 - 0.05) / 3, rel=0.05)


def test_mean_with_spread_codes_and_the_wrist_layer_and_state():
    L = _learner(reward_aggregate="mean", randomness=0.0)
    rng = np.random.default_rng(0)
    w0 = L.get_state()
    plan = L.plan(np.array([1.0, 0.5, 0.25]), rng)
    L.learn(1.0)
    # First trial: C / (1 + C) of the way to W0 + eta rs, C = code x code.
    c = np.multiply.outer(L._r_code, L._h_code)
    np.testing.assert_allclose(L.W_HR - w0["W_HR"], c / (1 + c) * 0.5, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(L.N_HR, 1 + c, rtol=1e-12)
    assert plan.r_index is not None
    # The counts are state: saved, restored, a seed gives the same run.
    other = _learner(reward_aggregate="mean", randomness=0.0)
    other.set_state(L.get_state())
    assert _drive(L, n=30, seed=9)[0] == _drive(other, n=30, seed=9)[0]
    with pytest.raises(ValueError):
        _learner().set_state(L.get_state())  # a sum learner has no counts


def test_mean_with_hp_update_reach_leaves_h_to_the_reach():
    L = _learner(reward_aggregate="mean")
    L.hand_position_update = "reach"
    rng = np.random.default_rng(0)
    before = L.get_state()
    L.plan(np.array([1.0, 0.5, 0.25]), rng)
    L.learn(-0.05)
    assert np.array_equal(L.W_AH, before["W_AH"]) and np.array_equal(L.N_AH, before["N_AH"])
    L.learn_reach_hand_position(1.2)
    assert not np.array_equal(L.W_AH, before["W_AH"])
    assert L.N_AH.max() == pytest.approx(2.0)  # one trial's credit 1 on the chosen unit


@pytest.mark.parametrize("backend", ["numba", "numpy"])
def test_levers_same_seed_same_run_and_they_change_it(backend):
    levers = dict(layer_activation="softmax", reward_aggregate="mean", test_choice="argmax")
    a, b = _learner(backend=backend, **levers), _learner(backend=backend, **levers)
    da, db = _drive(a), _drive(b)
    assert da == db
    for name, w in a.get_state().items():
        assert np.array_equal(w, b.get_state()[name])
    assert da[0] != BEFORE[("sample", "attempt")][0]
    for one in levers.items():
        assert (
            _drive(_learner(backend=backend, **dict([one])))[0] != BEFORE[("sample", "attempt")][0]
        )
