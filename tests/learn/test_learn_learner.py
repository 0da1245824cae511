"""The Learner: Steps 1-8 (plan generation) and Step 11 (learning), on small hand cases."""

import math

import numpy as np
import pytest

from ilgm.learn import Learner, normalise

E1 = 0.36787944117144233  # exp(-1)
E2 = 0.1353352832366127  # exp(-2)
SIGMA2 = 0.5  # so that exp(-delta / (2 sigma^2)) = exp(-delta)
ETA = 0.5
MAXROTATE = 5

# Small layers: V 3 units, H 4 (circular azimuth) x 3 x 1, R 3 x 2 x 1, A 2 units.
N_V, H_SHAPE, R_SHAPE, N_A = 3, (4, 3, 1), (3, 2, 1), 2
N_H, N_R = 12, 6


@pytest.fixture(params=["numba", "numpy"])
def backend(request):
    return request.param


def small(backend="numpy", randomness=0.0, **kw):
    args = dict(
        n_affordance=N_A,
        hand_position_shape=H_SHAPE,
        radius_range=(100.0, 300.0),
        wrist_rotation_shape=R_SHAPE,
        randomness=randomness,
        max_rotate=MAXROTATE,
        sigma2=SIGMA2,
        eta=ETA,
        n_virtual_finger=N_V,
        backend=backend,
    )
    args.update(kw)
    return Learner(**args)


A = np.array([1.0, 0.5])


# Independent codes (eq. 9 / 14), written out from the index arithmetic.
def v_code(k):
    return np.exp(-np.abs(np.arange(N_V) - k) / (2 * SIGMA2))


def h_code(unit):
    i0, j0 = divmod(unit, 3)
    out = np.empty(N_H)
    for u in range(N_H):
        i, j = divmod(u, 3)
        di = min(abs(i - i0), 4 - abs(i - i0))  # azimuth wraps
        out[u] = math.exp(-math.hypot(di, j - j0) / (2 * SIGMA2))
    return out


def r_code(unit):
    i0, j0 = divmod(unit, 2)
    out = np.empty(N_R)
    for u in range(N_R):
        i, j = divmod(u, 2)
        out[u] = math.exp(-math.hypot(i - i0, j - j0) / (2 * SIGMA2))
    return out


# -- Step 0 / initial state ------------------------------------------------------------------
def test_initial_weights_are_uniform_with_unit_columns(backend):
    L = small(backend)
    np.testing.assert_allclose(L.W_AH, np.full((N_H, N_A), 1 / math.sqrt(N_H)))
    np.testing.assert_allclose(np.linalg.norm(L.W_HR, axis=0), 1.0)
    assert L.W_VR.shape == (N_R, N_V) and L.W_HR.shape == (N_R, N_H)
    assert L.W_AR.shape == (N_R, N_A) and L.W_AV.shape == (N_V, N_A)
    np.testing.assert_allclose(L.hand_position_distribution(A).flat, 1 / N_H)
    np.testing.assert_allclose(L.wrist_rotation_distribution(A, 0, 0).flat, 1 / N_R)


# -- Step 1 (eqs. 6-7) ---------------------------------------------------------------------
def test_normalisation_rectifies_then_divides_by_the_sum(backend):
    L = small(backend)
    L.W_AV[:] = [[1.0, 0.0], [3.0, -2.0], [-1.0, 0.0]]  # net = [1, 2, -1] for A
    np.testing.assert_allclose(L.virtual_finger_distribution(A).flat, [1 / 3, 2 / 3, 0.0])
    rng = np.random.default_rng(1)
    seen = set()
    for _ in range(200):
        p = L.plan(A, rng, testing=True)
        assert p.v_index != 2  # zero probability
        assert p.v_probability == pytest.approx([1 / 3, 2 / 3][p.v_index])
        seen.add(p.v_index)
    assert seen == {0, 1}


def test_all_zero_net_input_is_uniform(backend):
    np.testing.assert_allclose(normalise(np.zeros(4)), 0.25)
    np.testing.assert_allclose(normalise(np.array([-1.0, -2.0])), 0.5)
    L = small(backend)
    L.W_AH[:] = -1.0  # every net input negative: rectified to all zero
    np.testing.assert_allclose(L.hand_position_distribution(A).flat, 1 / N_H)
    rng = np.random.default_rng(2)
    picks = {L.plan(A, rng, testing=True).h_index for _ in range(400)}
    assert picks == set(range(N_H))


# -- Step 2 (eq. 8) and Step 6 (eq. 13): exploration ------------------------------------------
def chi_square(counts, p):
    expected = counts.sum() * np.asarray(p)
    return float(((counts - expected) ** 2 / expected).sum())


def test_randomness_one_picks_h_and_r_uniformly(backend):
    L = small(backend, randomness=1.0)
    L.W_AH[:] = 0.0
    L.W_AH[5, :] = 1.0  # all of H's probability on unit 5
    L.W_AR[:] = 0.0
    L.W_AR[2, :] = 1.0  # all of R's probability on unit 2
    rng = np.random.default_rng(3)
    n = 6000
    h = np.zeros(N_H)
    r = np.zeros(N_R)
    for _ in range(n):
        p = L.plan(A, rng)
        assert p.h_explored and p.r_explored
        h[p.h_index] += 1
        r[p.r_index] += 1
    # 11 and 5 degrees of freedom; bounds far above the 99.9% points (31.3, 20.5).
    assert chi_square(h, np.full(N_H, 1 / N_H)) < 40.0
    assert chi_square(r, np.full(N_R, 1 / N_R)) < 30.0


def test_virtual_finger_follows_its_distribution_unless_told(backend):
    L = small(backend, randomness=1.0)
    L.W_AV[:] = [[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]  # V's probability all on unit 1
    rng = np.random.default_rng(4)
    plans = [L.plan(A, rng) for _ in range(300)]
    assert all(p.v_index == 1 and not p.v_explored for p in plans)
    L = small(backend, randomness=1.0, explore_virtual_finger=True)
    L.W_AV[:] = [[0.0, 0.0], [1.0, 1.0], [0.0, 0.0]]
    plans = [L.plan(A, rng) for _ in range(300)]
    assert all(p.v_explored for p in plans)
    assert {p.v_index for p in plans} == {0, 1, 2}


def test_randomness_zero_samples_the_distribution(backend):
    L = small(backend, randomness=0.0)
    target = np.array([0.3, 0.0, 0.1, 0.0, 0.2, 0.0, 0.05, 0.15, 0.0, 0.2, 0.0, 0.0])
    L.W_AH[:] = 0.0
    L.W_AH[:, 0] = target  # A[0] = 1, so the net input is the target
    np.testing.assert_allclose(L.hand_position_distribution(A).flat, target)
    rng = np.random.default_rng(5)
    n = 6000
    counts = np.zeros(N_H)
    for _ in range(n):
        p = L.plan(A, rng)
        assert not p.h_explored and not p.r_explored
        counts[p.h_index] += 1
    assert counts[target == 0].sum() == 0
    nz = target > 0
    assert chi_square(counts[nz], target[nz]) < 30.0  # 6 dof, 99.9% point 22.5


def test_testing_mode_ignores_randomness(backend):
    L = small(backend, randomness=1.0)
    L.W_AH[:] = 0.0
    L.W_AH[7, :] = 1.0
    L.W_AR[:] = 0.0
    L.W_AR[4, :] = 1.0
    rng = np.random.default_rng(6)
    for _ in range(200):
        p = L.plan(A, rng, testing=True)
        assert p.testing and not p.h_explored and not p.r_explored
        assert p.h_index == 7 and p.r_index == 4
        assert p.h_probability == 1.0 and p.r_probability == 1.0


def test_randomness_is_validated():
    with pytest.raises(ValueError):
        small(randomness=1.5)
    L = small()
    with pytest.raises(ValueError):
        L.randomness = -0.1


# -- Steps 4-5 (eqs. 10-12) ------------------------------------------------------------------
def set_wrist_inputs(L, c, d, e):
    # Rows constant over the source units: R^synV = c/sum(c), R^synH = d/sum(d), ... .
    L.W_VR[:] = np.asarray(c, float)[:, None]
    L.W_HR[:] = np.asarray(d, float)[:, None]
    L.W_AR[:] = np.asarray(e, float)[:, None]


def test_eq12_normalised_product(backend):
    L = small(backend)
    set_wrist_inputs(
        L, [1, 2, 0, 1, 1, 1], [1, 1, 1, 2, 0, 1], [3, 1, 1, 1, 1, -1]
    )  # [e]^+ = [3,1,1,1,1,0]; product [3,2,0,2,0,0]
    expected = np.array([3, 2, 0, 2, 0, 0]) / 7
    for v, h in [(0, 0), (2, 11), (1, 5)]:
        np.testing.assert_allclose(L.wrist_rotation_distribution(A, v, h).flat, expected)
    assert L.wrist_rotation_distribution(A, 0, 0).probability.shape == R_SHAPE
    rng = np.random.default_rng(7)
    for _ in range(200):
        p = L.plan(A, rng)
        assert p.r_index in (0, 1, 3)
        assert p.r_probability == pytest.approx(expected[p.r_index])


def test_eq12_zero_product_is_uniform(backend):
    L = small(backend)
    set_wrist_inputs(L, [1, 0, 0, 0, 0, 0], [0, 1, 0, 0, 0, 0], [1, 1, 1, 1, 1, 1])
    np.testing.assert_allclose(L.wrist_rotation_distribution(A, 1, 1).flat, 1 / N_R)


def test_wrist_depends_on_v_and_h_codes(backend):
    L = small(backend)
    L.W_HR[:] = 0.0
    L.W_HR[0, 0] = 1.0  # R unit 0 driven by H unit 0 only; R unit 1 by H unit 6 only
    L.W_HR[1, 6] = 1.0
    p = L.wrist_rotation_distribution(A, 0, 0).flat
    # R^synH = [H_0, H_6, 0, ...] / sum with H the code of h* = 0: H_6 = exp(-2) (2 away).
    np.testing.assert_allclose(p, np.array([1.0, E2, 0, 0, 0, 0]) / (1.0 + E2))


# -- Steps 3, 7, 8 (eqs. 9, 14, 15) ------------------------------------------------------------
def test_eq15_plan_values_are_population_vectors_of_the_codes(backend):
    L = small(backend)
    rng = np.random.default_rng(8)
    h_pref = L.hand_position.preferred
    r_pref = L.wrist_rotation.preferred
    for _ in range(30):
        p = L.plan(A, rng)
        # V's code exp(-|k - v*|) on preferred values 0, 0.5, 1.
        w = v_code(p.v_index)
        assert p.v == pytest.approx(float(w @ [0.0, 0.5, 1.0] / w.sum()), abs=1e-12)
        w = h_code(p.h_index)
        assert p.h[1] == pytest.approx(float(w @ h_pref[:, 1] / w.sum()), abs=1e-9)
        # Azimuth: the code is symmetric on the circle, so it decodes to the unit's azimuth.
        d_az = (p.h[0] - h_pref[p.h_index, 0] + 180.0) % 360.0 - 180.0
        assert d_az == pytest.approx(0.0, abs=1e-9)
        assert p.h[2] == pytest.approx(200.0)
        w = r_code(p.r_index)
        np.testing.assert_allclose(p.r, w @ r_pref / w.sum(), atol=1e-9)
        assert p.r[2] == 0.0  # one heading unit: the neutral value


def test_eq15_literal_values():
    L = small()
    L.W_AV[:] = [[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]]  # v* = 0
    p = L.plan(A, np.random.default_rng(0))
    # exp(-1) and exp(-2) at units 1 and 2: (0.5 e^-1 + e^-2) / (1 + e^-1 + e^-2).
    assert p.v == pytest.approx(0.21239480869777927, rel=1e-12)


# -- Step 11 (eq. 16, D3, D4) ------------------------------------------------------------------
def test_learning_rates():
    L = small()
    assert L.eta_AV == L.eta_AH == pytest.approx(ETA / MAXROTATE)
    assert L.eta_VR == L.eta_HR == L.eta_AR == ETA
    L = small(max_rotate=None)
    assert L.eta_AV == L.eta_AH == ETA


def test_eq16_updates(backend):
    L = small(backend, randomness=0.5)
    rng = np.random.default_rng(9)
    for _ in range(3):  # from a non-initial state too
        L.plan(A, rng)
        L.learn(0.3)
    before = L.get_state()
    p = L.plan(A, rng)
    rs = -0.7
    L.learn(rs)
    V, H, R = v_code(p.v_index), h_code(p.h_index), r_code(p.r_index)
    delta = {k: L.get_state()[k] - before[k] for k in before}
    k_slow, k_fast = ETA / MAXROTATE * rs, ETA * rs  # 0.1 rs and 0.5 rs
    np.testing.assert_allclose(delta["W_AV"], k_slow * np.outer(V, A), atol=1e-12)
    np.testing.assert_allclose(delta["W_AH"], k_slow * np.outer(H, A), atol=1e-12)
    np.testing.assert_allclose(delta["W_VR"], k_fast * np.outer(R, V), atol=1e-12)
    np.testing.assert_allclose(delta["W_HR"], k_fast * np.outer(R, H), atol=1e-12)
    np.testing.assert_allclose(delta["W_AR"], k_fast * np.outer(R, A), atol=1e-12)


def test_eq16_literal_entry():
    L = small()
    L.W_AV[:] = [[1.0, 1.0], [0.0, 0.0], [0.0, 0.0]]  # v* = 0
    L.plan(A, np.random.default_rng(0))
    w = L.W_AV.copy()
    L.learn(1.0)
    # eta/MAXROTATE * rs * V_2 * A_1 = 0.1 * 1 * exp(-2) * 0.5
    assert L.W_AV[2, 1] - w[2, 1] == pytest.approx(0.1 * E2 * 0.5, rel=1e-12)
    assert L.W_AV[0, 0] - w[0, 0] == pytest.approx(0.1, rel=1e-12)


def test_reward_moves_probability_toward_rewarded_and_their_neighbours(backend):
    L = small(backend)
    L.W_AH[:] = 0.0
    L.W_AH[4, :] = 1.0  # h* = 4 = (azimuth 1, elevation 1)
    L.plan(A, np.random.default_rng(0))
    L.W_AH[:] = 1.0  # then a uniform H, to compare units fairly
    before = L.hand_position_distribution(A).flat
    L.learn(1.0)
    after = L.hand_position_distribution(A).flat
    neighbour, far = 1, 10  # one azimuth step from unit 4, and two (the most, wrapping)
    assert after[4] > before[4]
    assert after[neighbour] > before[neighbour]  # the population code spreads the reward
    assert after[far] < before[far]
    assert after[4] > after[neighbour] > after[far]


def test_punishment_moves_probability_away(backend):
    L = small(backend)
    L.W_AH[:] = 0.0
    L.W_AH[4, :] = 1.0
    L.plan(A, np.random.default_rng(0))
    L.W_AH[:] = 1.0
    before = L.hand_position_distribution(A).flat
    L.learn(-0.5)
    after = L.hand_position_distribution(A).flat
    assert after[4] < before[4]
    assert after[4] < after[1] < after[10]


def test_reward_raises_the_wrist_probability_of_the_chosen_rotation(backend):
    L = small(backend, randomness=1.0)
    rng = np.random.default_rng(10)
    p = L.plan(A, rng)
    before = L.wrist_rotation_distribution(A, p.v_index, p.h_index).flat
    L.learn(1.0)
    after = L.wrist_rotation_distribution(A, p.v_index, p.h_index).flat
    assert after[p.r_index] > before[p.r_index]
    assert after.argmax() == p.r_index


def test_maxrotate_attempts_share_the_reach(backend):
    L = small(backend, randomness=1.0)
    rng = np.random.default_rng(11)
    reach = L.plan_reach(A, rng)
    assert reach.r is None and reach.r_index is None
    w0 = L.W_AV.copy()
    rewards = [0.2, -0.1, 0.6]
    for rs in rewards:
        p = L.plan_rotation(rng)
        assert (p.v_index, p.h_index, p.v, p.h) == (reach.v_index, reach.h_index, reach.v, reach.h)
        L.learn(rs)
    # Each attempt updated W_AV with the same v* code: the updates add up.
    expected = ETA / MAXROTATE * sum(rewards) * np.outer(v_code(reach.v_index), A)
    np.testing.assert_allclose(L.W_AV - w0, expected, atol=1e-12)


def test_learn_needs_a_fresh_plan(backend):
    L = small(backend)
    rng = np.random.default_rng(12)
    with pytest.raises(RuntimeError, match="plan"):
        L.learn(1.0)
    with pytest.raises(RuntimeError, match="plan_reach"):
        L.plan_rotation(rng)
    L.plan_reach(A, rng)
    with pytest.raises(RuntimeError, match="plan_rotation"):
        L.learn(1.0)  # R exists: the wrist must be planned first
    L.plan_rotation(rng)
    L.learn(1.0)
    with pytest.raises(RuntimeError, match="already"):
        L.learn(1.0)
    with pytest.raises(ValueError):
        L.plan(np.ones(3), rng)  # wrong affordance length


def test_without_wrist_rotation_layer(backend):
    L = small(backend, wrist_rotation_shape=None, max_rotate=None)
    assert not L.has_wrist_rotation and L.W_AR is None
    rng = np.random.default_rng(13)
    p = L.plan(A, rng)
    assert p.r is None and p.r_index is None and p.r_explored is None
    before = L.W_AV.copy()
    L.learn(1.0)
    np.testing.assert_allclose(L.W_AV - before, ETA * np.outer(v_code(p.v_index), A))
    assert set(L.get_state()) == {"W_AV", "W_AH"}
    with pytest.raises(RuntimeError):
        L.plan_rotation(rng)
    with pytest.raises(RuntimeError):
        L.wrist_rotation_distribution(A, 0, 0)


# -- determinism, backends, state ---------------------------------------------------------------
def run(L, seed, n=60):
    rng = np.random.default_rng(seed)
    plans = []
    for _ in range(n):
        p = L.plan(A, rng)
        plans.append(p)
        L.learn(0.9 if p.h_index % 3 == 0 else -0.05)
    return plans


def test_deterministic_for_a_seed(backend):
    L1, L2 = small(backend, randomness=0.5), small(backend, randomness=0.5)
    p1, p2 = run(L1, 42), run(L2, 42)
    assert p1 == p2
    for k, w in L1.get_state().items():
        assert np.array_equal(w, L2.get_state()[k])
    p3 = run(small(backend, randomness=0.5), 43)
    assert [p.h_index for p in p3] != [p.h_index for p in p1]


def test_compiled_kernels_match_the_reference():
    fast, ref = small("numba", randomness=0.5), small("numpy", randomness=0.5)
    pf, pr = run(fast, 7, n=300), run(ref, 7, n=300)
    assert [(p.v_index, p.h_index, p.r_index) for p in pf] == [
        (p.v_index, p.h_index, p.r_index) for p in pr
    ]
    for a, b in zip(pf, pr, strict=True):
        assert a.r_probability == pytest.approx(b.r_probability, rel=1e-12)
    for k, w in fast.get_state().items():
        np.testing.assert_allclose(w, ref.get_state()[k], rtol=1e-12, atol=1e-14)


def test_state_round_trip(backend, tmp_path):
    L = small(backend, randomness=0.5)
    run(L, 1, n=20)
    state = L.get_state()
    state["W_HR"][0, 0] += 0.0  # a copy: changing it must not touch the learner
    saved = {k: w.copy() for k, w in state.items()}
    L.save(tmp_path / "w.npz")
    run(L, 2, n=20)
    assert not np.array_equal(L.W_HR, saved["W_HR"])
    L.set_state(saved)
    for k, w in saved.items():
        assert np.array_equal(L.get_state()[k], w)
    M = small(backend, randomness=0.5)
    M.load(tmp_path / "w.npz")
    for k, w in saved.items():
        assert np.array_equal(M.get_state()[k], w)
    assert run(L, 3, n=10) == run(M, 3, n=10)
    with pytest.raises(ValueError):
        M.set_state({**saved, "W_HR": np.zeros((2, 2))})
    with pytest.raises(ValueError):
        M.set_state({"W_AV": saved["W_AV"]})


@pytest.mark.parametrize("impl", ["numba", "numpy"])
def test_pick_inverse_cdf_skips_zero_probability_units(impl):
    if impl == "numba":
        from ilgm.learn import kernels as k
    else:
        from ilgm.learn import reference as k
    p = np.array([0.0, 0.5, 0.0, 0.5])
    # u_coin >= alpha: sample p. x = u_pick * 1; the first unit whose cumulative sum exceeds x.
    assert tuple(k.pick(p, 0.3, 0.3, 0.0)) == (1, False)
    assert tuple(k.pick(p, 0.3, 0.9, 0.5)) == (3, False)
    assert tuple(k.pick(p, 0.0, 0.0, 0.4999)) == (1, False)
    assert tuple(k.pick(p, 0.0, 0.0, 1.0 - 2**-53)) == (3, False)
    # u_coin < alpha: uniform, unit floor(u_pick * n), zero probability or not.
    assert tuple(k.pick(p, 0.3, 0.29, 0.0)) == (0, True)
    assert tuple(k.pick(p, 1.0, 0.99, 0.6)) == (2, True)
