"""The original simulator's grasp cost (switch costModel = simulator): the exact minimum over
the forces against an independent solve (cvxpy + Clarabel), the slip rule, the virtual
contact, and the trial reading the switch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from ilgm.stability.grasp_error import solved_simulator_cost

cp = pytest.importorskip("cvxpy")


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _random_set(rng, m, n_virtual=0):
    pts = _unit(rng.normal(size=(m, 3))) * 100.0
    normals = -_unit(pts + rng.normal(scale=20.0, size=(m, 3)))
    dirs = _unit(normals + rng.normal(scale=0.6, size=(m, 3)))
    virtual = np.zeros(m, dtype=np.bool_)
    virtual[:n_virtual] = True
    return pts, normals, dirs, virtual


def _oracle(pts, normals, dirs, virtual, center, slip_cost, f_min):
    m = pts.shape[0]
    A = np.empty((3, m))
    B = np.zeros((3, m))
    slip = -1.0
    for i in range(m):
        if virtual[i]:
            A[:, i] = dirs[i]
            continue
        dn = float(dirs[i] @ normals[i])
        A[:, i] = dn * normals[i]
        B[:, i] = np.cross(dirs[i], pts[i] - center) / 100.0  # F x L / 100
        slip = max(slip, math.sqrt(max(0.0, 1 - dn * dn)) / abs(dn))
    f = cp.Variable(m)
    cost = (cp.norm(A @ f) + cp.norm(B @ f)) / m
    prob = cp.Problem(cp.Minimize(cost), [f >= f_min])
    prob.solve(solver=cp.CLARABEL)
    return prob.value + (slip_cost * slip if slip > 1.0 else 0.0)


@pytest.mark.parametrize("m,n_virtual", [(2, 0), (3, 1), (5, 0), (8, 1)])
def test_simulator_cost_is_the_exact_minimum(m, n_virtual):
    rng = np.random.default_rng(m)
    center = np.zeros(3)
    for _ in range(25):
        pts, normals, dirs, virtual = _random_set(rng, m, n_virtual)
        err = solved_simulator_cost(pts, normals, dirs, virtual, center, 0.1, 1.0)
        want = _oracle(pts, normals, dirs, virtual, center, 0.1, 1.0)
        assert err.value == pytest.approx(want, abs=1e-6, rel=1e-6)
        assert err.value == pytest.approx(err.force + err.torque + err.slip)
        assert np.all(err.forces >= 1.0 - 1e-12)


def test_simulator_slip_is_charged_above_45_degrees_only():
    center = np.zeros(3)
    pts = np.array([[100.0, 0, 0], [-100.0, 0, 0]])
    normals = np.array([[-1.0, 0, 0], [1.0, 0, 0]])
    for deg, charged in ((30.0, False), (60.0, True)):
        t = math.radians(deg)
        dirs = np.array([[-math.cos(t), math.sin(t), 0.0], [1.0, 0, 0]])
        err = solved_simulator_cost(pts, normals, dirs, np.zeros(2, bool), center, 0.1, 1.0)
        assert (err.slip > 0) == charged
        if charged:
            assert err.slip == pytest.approx(0.1 * math.tan(t))
    # opposing pushes straight in through the centre: no force, no torque, no slip
    err = solved_simulator_cost(pts, normals, -normals * -1, np.zeros(2, bool), center, 0.1, 1.0)
    assert err.value == pytest.approx(0.0, abs=1e-9)


def test_trial_reads_cost_model_switch_c():
    from ilgm.config import load_config
    from ilgm.motor import MotorPlan
    from ilgm.trial import EvaluationParams, run_trial
    from ilgm.world import Scene, Sphere

    plan = MotorPlan(v=0.8, h=(-96.9, 21.8, 453.1), r=(-136.2, -70.0, 54.8))
    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    eq4 = run_trial(plan, scene, params=EvaluationParams())
    sim = run_trial(plan, scene, params=EvaluationParams(cost_model="simulator"))
    assert eq4.trial.contact_segments == sim.trial.contact_segments
    assert len(eq4.contacts) >= 2 and sim.error.value != eq4.error.value
    assert EvaluationParams.from_config(load_config("se1b")).cost_model == "eq4"
    original = load_config("se1b", overrides={"profile": "original"})
    assert EvaluationParams.from_config(original).cost_model == "simulator"
    with pytest.raises(ValueError, match="cost_model"):
        run_trial(plan, scene, params=EvaluationParams(cost_model="newton"))
