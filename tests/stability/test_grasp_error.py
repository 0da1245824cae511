"""Tests of the grasp error E_min (paper eqs. 1-4, DESIGN D1/D2) and its compiled kernel."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from numba import njit

from ilgm.stability import (
    DEFAULT_BETA,
    GraspError,
    grasp_error,
    grasp_error_kernel,
    reward,
)

THRESHOLDS = [(0.75, -0.1), (0.80, -0.05), (0.85, -0.1)]  # the paper's (costThreshold, rs_neg)


def unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def terms_at(points, normals, directions, center, forces, alpha, beta, length_scale):
    """Eq. 4's three terms evaluated directly (numpy) at given force magnitudes."""
    dn = np.einsum("ij,ij->i", directions, normals)
    f_net = ((forces * dn)[:, None] * normals).sum(0)
    t_net = ((forces * dn)[:, None] * np.cross(points - center, normals)).sum(0)
    slip = beta * np.arccos(np.clip(dn, -1.0, 1.0)).sum()
    return (
        alpha * np.linalg.norm(f_net),
        (1.0 - alpha) * np.linalg.norm(t_net) / length_scale,
        slip,
    )


def rotation(rng: np.random.Generator) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q *= np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def tilt(v: np.ndarray, angle: float, axis_hint: np.ndarray) -> np.ndarray:
    """Rotate unit v by angle (radians) about an axis perpendicular to v."""
    axis = unit(np.cross(v, axis_hint))
    return v * math.cos(angle) + np.cross(axis, v) * math.sin(angle)


# ---------------------------------------------------------------- the paper's cases


def test_opposed_contacts_through_centre_are_stable():
    r = 100.0
    p = np.array([[r, 0.0, 0.0], [-r, 0.0, 0.0]])
    n = unit(-p)
    e = grasp_error(p, n, n, np.zeros(3), length_scale=r)
    assert e.evaluable and e.status == "optimal"
    assert e.force < 1e-6 and e.torque < 1e-6
    assert e.slip == 0.0
    assert e.value < 1e-6
    np.testing.assert_allclose(e.forces, [1.0, 1.0])  # normalised to f_min on the weakest
    for thr, neg in THRESHOLDS:
        rs = reward(e, n_contacts=2, collided=False, cost_threshold=thr, neg_reinforcement=neg)
        assert rs == pytest.approx(0.5 + math.exp(-e.value))


def test_two_contacts_on_the_same_side_fail():
    r = 100.0
    p = np.array([[r, 10.0, 0.0], [r, -10.0, 0.0]])
    n = np.array([[-1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    e = grasp_error(p, n, n, np.zeros(3), length_scale=r)
    # both push along -x: |F_net| >= 2 f_min, so the force term is at least alpha * 2
    assert e.force >= 0.5 * 2.0 - 1e-9
    for thr, neg in THRESHOLDS:
        assert e.value > thr
        rs = reward(e, n_contacts=2, collided=False, cost_threshold=thr, neg_reinforcement=neg)
        assert rs == neg


def test_opposed_contacts_off_the_centre_line_leave_a_torque():
    r, h = 100.0, 30.0
    # antiparallel forces on parallel lines y = h and y = -h: a couple about z
    p = np.array([[r, h, 0.0], [-r, -h, 0.0]])
    n = np.array([[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]])
    e = grasp_error(p, n, n, np.zeros(3), length_scale=r)
    assert e.torque > 1e-3
    assert e.value > 1e-3


def test_symmetric_three_contact_grasp_is_stable():
    ang = np.deg2rad([90.0, 210.0, 330.0])
    p = 50.0 * np.c_[np.cos(ang), np.sin(ang), np.zeros(3)]
    n = unit(-p)
    e = grasp_error(p, n, n, np.zeros(3), length_scale=50.0)
    assert e.value < 1e-6
    assert e.force < 1e-6 and e.torque < 1e-6
    np.testing.assert_allclose(e.forces, 1.0, rtol=1e-6)


@pytest.mark.parametrize("phi", [0.1, math.pi / 8, math.pi / 4, 1.2])
@pytest.mark.parametrize("beta", [0.0, 0.5, DEFAULT_BETA, 2.0])
def test_a_tilted_direction_adds_beta_phi_to_the_slip_term(phi, beta):
    r = 80.0
    p = np.array([[r, 0.0, 0.0], [-r, 0.0, 0.0]])
    n = unit(-p)
    d = n.copy()
    d[0] = tilt(n[0], phi, np.array([0.0, 0.0, 1.0]))
    base = grasp_error(p, n, n, np.zeros(3), beta=beta, length_scale=r)
    e = grasp_error(p, n, d, np.zeros(3), beta=beta, length_scale=r)
    assert e.slip == pytest.approx(beta * phi, abs=1e-12)
    # the normal components can still be balanced (f_0 cos(phi) = f_1), so only slip changes
    assert e.value - base.value == pytest.approx(beta * phi, abs=1e-6)


def _ring(m: int, tilt_angle: float):
    """m balanced contacts round the equator, each push tilted out of the plane by tilt_angle,
    alternately up and down (the normal components still balance)."""
    ang = np.linspace(0.0, 2.0 * np.pi, m, endpoint=False)
    p = 50.0 * np.c_[np.cos(ang), np.sin(ang), np.zeros(m)]
    n = unit(-p)
    up = np.array([0.0, 0.0, 1.0])
    d = np.array([tilt(v, tilt_angle, np.cross(v, up)) for v in n])
    d[::2, 2] *= -1.0
    return p, n, unit(d), np.zeros(3)


def test_default_beta_tilts_decide_only_in_sum():
    """Default beta 0.1 per radian (docs/decisions.md): one 45-degree tilt alone passes every
    paper threshold; 60-degree tilts fail them from nine contacts on (9 x 0.105 = 0.94)."""
    assert DEFAULT_BETA == 0.1
    ang = np.deg2rad([90.0, 210.0, 330.0])
    p = 50.0 * np.c_[np.cos(ang), np.sin(ang), np.zeros(3)]
    n = unit(-p)
    d = n.copy()
    d[0] = tilt(n[0], math.pi / 4, np.array([0.0, 0.0, 1.0]))
    e = grasp_error(p, n, d, np.zeros(3), length_scale=50.0)
    assert e.slip == pytest.approx(0.1 * math.pi / 4)
    for thr, neg in THRESHOLDS:
        rs = reward(e, n_contacts=3, collided=False, cost_threshold=thr, neg_reinforcement=neg)
        assert rs > 0
    for m, ok in [(7, True), (9, False)]:
        e = grasp_error(*_ring(m, math.pi / 3), length_scale=50.0)
        assert e.slip == pytest.approx(m * 0.1 * math.pi / 3)
        assert e.force + e.torque < 1e-6
        for thr, neg in THRESHOLDS:
            rs = reward(e, n_contacts=m, collided=False, cost_threshold=thr, neg_reinforcement=neg)
            assert (rs > 0) is ok


def test_tangential_contact_carries_no_normal_force():
    p = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
    n = unit(-p)
    d = n.copy()
    d[2] = [1.0, 0.0, 0.0]  # d . N = 0
    e = grasp_error(p, n, d, np.zeros(3), beta=1.0)
    assert e.slip == pytest.approx(math.pi / 2)
    assert e.forces[2] == 1.0
    assert e.force < 1e-6 and e.torque < 1e-6


# ---------------------------------------------------------------- invariances


def _random_set(rng: np.random.Generator, m: int, radius: float = 100.0):
    p = unit(rng.normal(size=(m, 3)))
    n = unit(-p + 0.3 * rng.normal(size=(m, 3)))
    d = unit(n + 0.5 * rng.normal(size=(m, 3)))
    c = rng.normal(size=3) * 20.0
    return p * radius + c, n, d, c


def test_invariant_under_rigid_motion_and_scaling():
    rng = np.random.default_rng(1)
    for m in (2, 3, 5, 8, 13):
        p, n, d, c = _random_set(rng, m)
        e0 = grasp_error(p, n, d, c, length_scale=100.0)
        rot, shift = rotation(rng), rng.normal(size=3) * 300.0
        e1 = grasp_error(
            p @ rot.T + shift, n @ rot.T, d @ rot.T, c @ rot.T + shift, length_scale=100.0
        )
        s = 3.7
        e2 = grasp_error(p * s, n, d, c * s, length_scale=100.0 * s)
        for e in (e1, e2):
            assert e.value == pytest.approx(e0.value, abs=1e-6)
            assert e.force == pytest.approx(e0.force, abs=1e-6)
            assert e.torque == pytest.approx(e0.torque, abs=1e-6)
            assert e.slip == pytest.approx(e0.slip, abs=1e-9)


def test_homogeneous_in_f_min():
    rng = np.random.default_rng(2)
    p, n, d, c = _random_set(rng, 6)
    e1 = grasp_error(p, n, d, c, beta=0.0, length_scale=100.0)
    e3 = grasp_error(p, n, d, c, beta=0.0, f_min=3.0, length_scale=100.0)
    assert e3.value == pytest.approx(3.0 * e1.value, abs=1e-6)


# ---------------------------------------------------------------- against an independent solver


def _reference(points, normals, directions, center, alpha, beta, f_min, length_scale):
    """E_min by cvxpy + Clarabel (tight tolerances); used only here, as the oracle."""
    cp = pytest.importorskip("cvxpy")
    dn = np.einsum("ij,ij->i", directions, normals)
    a = (dn[:, None] * normals).T
    b = (dn[:, None] * np.cross(points - center, normals)).T
    f = cp.Variable(len(points))
    obj = alpha * cp.norm(a @ f) + (1.0 - alpha) / length_scale * cp.norm(b @ f)
    prob = cp.Problem(cp.Minimize(obj), [f >= f_min])
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        prob.solve(
            solver="CLARABEL", tol_gap_abs=1e-10, tol_gap_rel=1e-10, tol_feas=1e-10, max_iter=500
        )
    slip = beta * np.arccos(np.clip(dn, -1.0, 1.0)).sum()
    return prob.value + slip, prob.status


def _oracle_sets(rng: np.random.Generator, count: int):
    """Random contact sets of 2-16 contacts, with the awkward cases mixed in."""
    for i in range(count):
        m = int(rng.integers(2, 17))
        kind = i % 6
        radius = float(rng.uniform(20.0, 150.0))
        c = rng.normal(size=3) * 30.0
        p = unit(rng.normal(size=(m, 3)))
        if kind == 0:  # sphere, tilted directions
            n = -p
            d = unit(n + rng.uniform(0.0, 0.8) * rng.normal(size=(m, 3)))
        elif kind == 1:  # faceted object, one or two contacts pulling (d . N <= 0)
            n = unit(-p + 0.3 * rng.normal(size=(m, 3)))
            d = unit(n + 0.7 * rng.normal(size=(m, 3)))
            for k in rng.choice(m, size=min(m, 2), replace=False):
                d[k] = -d[k]
        elif kind == 2:  # opposed pairs: the optimum has A f = 0 exactly
            h = m // 2
            p[h : 2 * h] = -p[:h]
            n = -p
            d = n.copy()
        elif kind == 3:  # planar grasp (rank-deficient force/torque maps)
            p[:, 2] = 0.0
            p = unit(p)
            n = unit(-p + np.c_[0.2 * rng.normal(size=(m, 2)), np.zeros(m)])
            d = unit(n + np.c_[0.3 * rng.normal(size=(m, 2)), np.zeros(m)])
        elif kind == 4:  # all on one side
            p[:, 1] = np.abs(p[:, 1]) + 0.5
            p = unit(p)
            n = -p
            d = unit(n + 0.2 * rng.normal(size=(m, 3)))
        else:  # nearly planar and nearly opposed, plus an exactly tangential contact
            p[:, 2] *= 1e-5
            p = unit(p)
            n = -p
            d = n.copy()
            d[0] = unit(np.cross(n[0], rng.normal(size=3)))
        n, d = unit(n), unit(d)
        alpha = [0.0, 0.3, 0.5, 0.5, 0.8, 1.0][int(rng.integers(0, 6))]
        beta = float(rng.uniform(0.0, 1.0))
        f_min = [1.0, 1.0, 0.2, 4.0][int(rng.integers(0, 4))]
        length_scale = [1.0, radius, 100.0][int(rng.integers(0, 3))]
        yield p * radius + c, n, d, c, alpha, beta, f_min, length_scale


def test_matches_an_independent_convex_solver():
    rng = np.random.default_rng(20040514)
    compared = 0
    for args in _oracle_sets(rng, 300):
        points, normals, directions, center, alpha, beta, f_min, length_scale = args
        e = grasp_error(
            points,
            normals,
            directions,
            center,
            alpha=alpha,
            beta=beta,
            f_min=f_min,
            length_scale=length_scale,
        )
        ref, status = _reference(*args)
        # our value is E at feasible forces: never below the true minimum
        assert e.value >= ref - 1e-6
        if status == "optimal":
            assert abs(e.value - ref) <= 1e-6, (e, ref)
            compared += 1
        assert e.status in ("optimal", "trivial")
        assert np.all(e.forces >= f_min - 1e-9)
        force, torque, slip = terms_at(
            points, normals, directions, center, e.forces, alpha, beta, length_scale
        )
        scale = 1.0 + float(np.max(e.forces)) / f_min
        assert force == pytest.approx(e.force, abs=1e-9 * scale)
        assert torque == pytest.approx(e.torque, abs=1e-9 * scale)
        # acos is ill-conditioned near d.N = 1: a last-bit difference in d.N shows at 1e-8
        assert slip == pytest.approx(e.slip, abs=1e-7)
    assert compared >= 250


@pytest.mark.parametrize("m", [0, 1, 2, 3, 7, 20])
def test_sizes_zero_to_twenty(m):
    rng = np.random.default_rng(m)
    p, n, d, c = _random_set(rng, m)
    e = grasp_error(p, n, d, c, length_scale=100.0)
    assert e.n_contacts == m and e.forces.shape == (m,)
    if m < 2:
        assert not e.evaluable and e.value == math.inf and e.reason
        assert math.isnan(e.force) and math.isnan(e.torque) and math.isnan(e.slip)
        assert np.all(np.isnan(e.forces))
    else:
        assert e.evaluable and e.reason == "" and e.status == "optimal"
        ref, status = _reference(p, n, d, c, 0.5, DEFAULT_BETA, 1.0, 100.0)
        assert status == "optimal"
        assert e.value == pytest.approx(ref, abs=1e-6)


# ---------------------------------------------------------------- record, determinism, kernel


def test_terms_sum_to_value_and_record_is_frozen():
    rng = np.random.default_rng(3)
    for m in (2, 4, 9):
        e = grasp_error(*_random_set(rng, m), length_scale=100.0)
        assert isinstance(e, GraspError)
        assert e.force + e.torque + e.slip == e.value
        assert e.terms() == {"force": e.force, "torque": e.torque, "slip": e.slip}
        with pytest.raises(AttributeError):
            e.value = 0.0  # type: ignore[misc]
        with pytest.raises(ValueError):
            e.forces[0] = 5.0


def test_deterministic():
    rng = np.random.default_rng(4)
    s = _random_set(rng, 7)
    a = grasp_error(*s, length_scale=100.0)
    b = grasp_error(*s, length_scale=100.0)
    assert a.value == b.value and np.array_equal(a.forces, b.forces)


@pytest.mark.parametrize("alpha", [0.0, 1.0])
def test_pure_force_or_pure_torque(alpha):
    rng = np.random.default_rng(5)
    for _ in range(10):
        s = _random_set(rng, 5)
        e = grasp_error(*s, alpha=alpha, length_scale=100.0)
        ref, status = _reference(*s, alpha, DEFAULT_BETA, 1.0, 100.0)
        assert (e.force if alpha == 0.0 else e.torque) == 0.0
        if status == "optimal":
            assert e.value == pytest.approx(ref, abs=1e-6)


@njit
def _kernel_caller(points, normals, directions, center):
    value, force, torque, slip, forces, _status, _iters, _gap = grasp_error_kernel(
        points, normals, directions, center, 0.5, 0.6, 1.0, 100.0
    )
    return value, force + torque + slip, forces.sum()


def test_kernel_callable_from_compiled_code():
    rng = np.random.default_rng(6)
    s = _random_set(rng, 6)
    value, total, fsum = _kernel_caller(*s)
    e = grasp_error(*s, beta=0.6, length_scale=100.0)
    assert value == e.value and total == e.value and fsum == pytest.approx(e.forces.sum())


# ---------------------------------------------------------------- validation


def _good():
    p = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    return p, -p, -p, np.zeros(3)


@pytest.mark.parametrize(
    ("kwargs", "name"),
    [
        ({"alpha": -0.1}, "alpha"),
        ({"alpha": 1.5}, "alpha"),
        ({"alpha": math.nan}, "alpha"),
        ({"beta": -1.0}, "beta"),
        ({"beta": math.inf}, "beta"),
        ({"f_min": 0.0}, "f_min"),
        ({"f_min": -1.0}, "f_min"),
        ({"length_scale": 0.0}, "length_scale"),
        ({"length_scale": -5.0}, "length_scale"),
        ({"length_scale": "big"}, "length_scale"),
    ],
)
def test_bad_parameters_raise_naming_the_argument(kwargs, name):
    with pytest.raises(ValueError, match=name):
        grasp_error(*_good(), **kwargs)


def _replace(i, value):
    args = list(_good())
    args[i] = value
    return args


@pytest.mark.parametrize(
    ("args", "name"),
    [
        (_replace(0, np.zeros((2, 2))), "points"),
        (_replace(0, np.zeros(3)), "points"),
        (_replace(0, np.array([[np.nan, 0, 0], [1, 0, 0]])), "points"),
        (_replace(0, np.array([[np.inf, 0, 0], [1, 0, 0]])), "points"),
        (_replace(0, [["a", 0, 0], [1, 0, 0]]), "points"),
        (_replace(1, np.array([[1.0, 0, 0]])), "same number of rows"),
        (_replace(1, np.array([[np.nan, 0, 0], [1, 0, 0]])), "normals"),
        (_replace(1, np.array([[2.0, 0, 0], [1, 0, 0]])), "normals"),
        (_replace(1, np.zeros((2, 3))), "normals"),
        (_replace(2, np.array([[0.0, 0, 0], [1, 0, 0]])), "directions"),
        (_replace(2, np.array([[1.0, 0, np.nan], [1, 0, 0]])), "directions"),
        (_replace(2, np.zeros((3, 3, 1))), "directions"),
        (_replace(3, np.zeros(2)), "center"),
        (_replace(3, np.array([0.0, np.nan, 0.0])), "center"),
    ],
)
def test_bad_arrays_raise_naming_the_argument(args, name):
    with pytest.raises(ValueError, match=name):
        grasp_error(*args)
