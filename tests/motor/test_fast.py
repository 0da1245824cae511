"""The compiled trial (ilgm.motor.fast, ilgm.trial_fast) against the reference implementation
(ilgm.motor.movement.execute, ilgm.trial.run_trial): thousands of random plans over every
object and the table, the same contacts, E_min and reward (in fact the same trial, bit for
bit: the kernel reproduces the reference's rounding, see ilgm.motor.fast)."""

from __future__ import annotations

import numpy as np
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import build_scene, rest_posture, training_conditions
from ilgm.motor import MotorPlan, execute
from ilgm.motor.fast import (
    STAT_NAMES,
    arithmetic,
    capsule_gap,
    execute_fast,
    pack_solid,
    solid_distance,
    trial_stats,
)
from ilgm.motor.plan import WRIST_LIMITS_DEG
from ilgm.trial import EvaluationParams, run_trial
from ilgm.trial_fast import run_trial_fast
from ilgm.world import Cube, Cylinder, Scene, Sphere, Table
from ilgm.world.sdf import sdf, segment_gap

PLANS_PER_CASE = 250  # x 11 cases: 2750 plans
PARAMS = EvaluationParams(cost_threshold=0.8, palm_threshold=150.0, beta=0.1)


def _cases():
    se1b = training_conditions(load_config("se1b"))[0].scene  # the sphere
    se2a = training_conditions(load_config("se2a"))[0]  # the cube on the table, rest posture
    se2b = training_conditions(load_config("se2b"))[0].scene  # the cube under the table
    se3 = load_config("se3b")  # the dowel
    sphere_on_table = Scene(
        Sphere(132.0, se2a.scene.object.center),
        Table(
            top=se2a.scene.object.center[1] - 110.0, x_range=(-300.0, 300.0), z_range=(-53.0, 547.0)
        ),
    )
    return {
        "sphere": (se1b, None, "INDEX0"),
        "sphere_front": (training_conditions(load_config("se1a"))[0].scene, None, "INDEX1"),
        "cube": (Scene(se2a.scene.object), None, "INDEX1"),
        "cube_table_below_rest": (se2a.scene, se2a.start_arm_deg, "INDEX2"),
        "cube_table_below_zero": (se2a.scene, None, "INDEX2"),
        "cube_table_above": (se2b, None, "INDEX2"),
        "sphere_table_below_rest": (sphere_on_table, rest_posture(sphere_on_table), "MIDDLE0"),
        "dowel0": (build_scene(se3, tilt=0.0), None, "MIDDLE0"),
        "dowel45": (build_scene(se3, tilt=45.0), None, "MIDDLE0"),
        "dowel90": (build_scene(se3, tilt=90.0), None, "MIDDLE0"),
        "dowel45_table_above": (
            Scene(build_scene(se3, tilt=45.0).object, Table(top=se2b.table.top + 120.0)),
            None,
            "THUMB2",
        ),
    }


CASES = _cases()


def random_plan(rng: np.random.Generator, auto_palm: bool) -> MotorPlan:
    v = float(rng.uniform(0.0, 1.0))
    h = (
        float(rng.uniform(-180.0, 180.0)),
        float(rng.uniform(-90.0, 90.0)),
        float(rng.uniform(200.0, 600.0)),
    )
    if auto_palm:
        return MotorPlan(v, h, None)
    return MotorPlan(v, h, tuple(float(rng.uniform(lo, hi)) for lo, hi in WRIST_LIMITS_DEG))


def _differences(a, b) -> list[str]:
    """What differs between two TrialEvaluations: the required agreement first (contacts,
    E_min within 1e-6, reward), then the rest of the record, which is bit for bit the same."""
    out = []
    sa = tuple((c.segment, c.virtual) for c in a.contacts)
    sb = tuple((c.segment, c.virtual) for c in b.contacts)
    if sa != sb:
        out.append(f"contacts {sa} != {sb}")
    ea, eb = a.error.value, b.error.value
    if not (ea == eb or abs(ea - eb) <= 1e-6):
        out.append(f"E_min {ea!r} != {eb!r}")
    if not abs(a.reward - b.reward) <= 1e-9 or a.success != b.success:
        out.append(f"reward {a.reward!r} != {b.reward!r}")
    if out:
        return out
    ta, tb = a.trial, b.trial
    for name in (
        "outcome",
        "reason",
        "via_reached",
        "via_residual",
        "table_collision",
        "collided_segments",
    ):
        if getattr(ta, name) != getattr(tb, name):
            out.append(f"{name} {getattr(ta, name)!r} != {getattr(tb, name)!r}")
    for name in (
        "q_final",
        "path_q",
        "path_phase",
        "path_hand_rotation",
        "palm_center",
        "palm_normal",
    ):
        if not np.array_equal(getattr(ta, name), getattr(tb, name)):
            out.append(f"{name} differs")
    for ca, cb in zip(a.contacts, b.contacts, strict=True):
        if not (
            np.array_equal(ca.point, cb.point)
            and np.array_equal(ca.normal, cb.normal)
            and np.array_equal(ca.direction, cb.direction)
            and ca.gap == cb.gap
        ):
            out.append(f"contact {ca.segment} differs")
    for name in ("force", "torque", "slip", "status", "iterations", "evaluable", "reason"):
        va, vb = getattr(a.error, name), getattr(b.error, name)
        if not (va == vb or (va != va and vb != vb)):  # nan == nan here
            out.append(f"error.{name} {va!r} != {vb!r}")
    if not np.array_equal(a.error.forces, b.error.forces, equal_nan=True):
        out.append("error.forces differ")
    if (a.grasp_class, a.n_digits, a.lockman) != (b.grasp_class, b.n_digits, b.lockman):
        out.append("grasp class differs")
    if tuple(c.segment for c in a.non_bearing) != tuple(c.segment for c in b.non_bearing):
        out.append("non-bearing contacts differ")
    return out


@pytest.mark.parametrize("case", list(CASES))
def test_fast_trial_agrees_with_the_reference(case):
    scene, start, target = CASES[case]
    rng = np.random.default_rng(sorted(CASES).index(case))
    bad = []
    outcomes = {}
    for k in range(PLANS_PER_CASE):
        auto = k % 4 == 3  # a quarter of the plans with the automatic palm orientation
        plan = random_plan(rng, auto)
        kw = dict(reach_target=target, auto_palm=auto, params=PARAMS, start_arm_deg=start)
        a = run_trial(plan, scene, **kw)
        b = run_trial_fast(plan, scene, **kw)
        outcomes[a.trial.outcome] = outcomes.get(a.trial.outcome, 0) + 1
        diff = _differences(a, b)
        if diff:
            bad.append(f"{plan} auto_palm={auto}: {'; '.join(diff)}")
    assert not bad, f"{len(bad)} of {PLANS_PER_CASE} plans differ:\n" + "\n".join(bad[:10])
    assert sum(outcomes.values()) == PLANS_PER_CASE


def test_execute_fast_is_execute():
    scene, start, target = CASES["cube_table_below_rest"]
    rng = np.random.default_rng(11)
    for k in range(40):
        plan = random_plan(rng, k % 2 == 0)
        kw = dict(reach_target=target, auto_palm=k % 2 == 0, start_arm_deg=start)
        a, b = execute(plan, scene, **kw), execute_fast(plan, scene, **kw)
        assert a.contact_segments == b.contact_segments and a.reason == b.reason
        np.testing.assert_array_equal(a.path_q, b.path_q)
        for pa, pb in zip(a.contact_arrays(), b.contact_arrays(), strict=True):
            np.testing.assert_array_equal(pa, pb)


def test_bad_arguments_raise_as_the_reference():
    scene = CASES["sphere"][0]
    for call in (execute, execute_fast):
        with pytest.raises(TypeError, match="MotorPlan"):
            call((0.5, (0, 0, 300)), scene)
        with pytest.raises(ValueError, match="auto_palm"):
            call(MotorPlan(0.5, (0, 0, 300), (0, 0, 0)), scene, auto_palm=True)
        with pytest.raises(ValueError, match="Reach2Target"):
            call(MotorPlan(0.5, (0, 0, 300)), scene, reach_target="INDEX7")
        with pytest.raises(ValueError, match="start posture"):
            call(MotorPlan(0.5, (0, 0, 300)), scene, start_arm_deg=(0.0, 60.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="palm_threshold"):
        bad = EvaluationParams(palm_threshold=-1.0)
        plan = MotorPlan(0.0, (0.0, -30.0, 350.0), (0.0, -90.0, 30.0))  # a grasp: contact
        assert run_trial_fast(plan, Scene(Sphere(132, (0.0, -350.0, 450.0))), params=bad)


SOLIDS = {
    "dodecahedron": Sphere(132.0, (10.0, -350.0, 420.0)).solid(),
    "cube": Cube(66.0, (0.0, -464.9, 246.9), rotation_deg=30.0).solid(),
    "dowel": Cylinder(100.0, 700.0, (0.0, -376.2, 283.7), 45.0).solid(),
    "table": Table(top=-497.9, x_range=(-300.0, 300.0), z_range=(-53.0, 547.0)).solid(),
}


def _points_about(solid, rng, n):
    """Points from deep inside to well outside, many within a few units of the surface, its
    edges and vertices."""
    c = solid.center
    d = rng.normal(size=(n, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    scale = 140.0 if solid.kind != 1 or solid.dims.max() < 100 else 320.0
    r = scale * rng.uniform(0.0, 2.0, size=(n, 1)) ** 2
    pts = c + d * r
    if solid.vertices.shape[0] > 1:  # near the dodecahedron's vertices and edges
        v = solid.vertices[rng.integers(solid.vertices.shape[0], size=n)]
        w = solid.vertices[rng.integers(solid.vertices.shape[0], size=n)]
        t = rng.uniform(0.0, 1.0, size=(n, 1))
        near = c + (v + t * (w - v)) * (1.0 + rng.normal(scale=0.02, size=(n, 1)))
        pts[: n // 2] = near[: n // 2]
    return pts


@pytest.mark.parametrize("name", list(SOLIDS))
def test_signed_distance_is_the_reference_bit_for_bit(name):
    solid = SOLIDS[name]
    packed = pack_solid(solid)
    mode = 0 if arithmetic()["blas"] == "emulated" else 1
    rng = np.random.default_rng(5)
    for x in _points_about(solid, rng, 4000):
        d_ref, n_ref = sdf(*solid.packed(), x)
        d, n = solid_distance(packed, x, mode)
        assert d == d_ref and np.array_equal(n, n_ref), (x, d, d_ref, n, n_ref)


@pytest.mark.parametrize("name", list(SOLIDS))
def test_capsule_query_is_the_reference_or_provably_clear(name):
    solid = SOLIDS[name]
    packed = pack_solid(solid)
    mode = 0 if arithmetic()["blas"] == "emulated" else 1
    rng = np.random.default_rng(6)
    pts = _points_about(solid, rng, 1200)
    seen_cut = seen_exact = 0
    for k in range(0, len(pts) - 1, 2):
        a, b = pts[k], pts[k] + rng.normal(scale=60.0, size=3)
        radius = float(rng.choice([11.0, 13.0, 16.0, 40.0]))
        g_ref, _t, p_ref, n_ref = segment_gap(a, b, radius, *solid.packed())
        g, p, n, was_cut = capsule_gap(packed, a, b, radius, np.inf, mode)
        assert not was_cut and g == g_ref
        assert np.array_equal(p, p_ref) and np.array_equal(n, n_ref)
        g, p, n, was_cut = capsule_gap(packed, a, b, radius, 1.0 + 1e-6, mode)
        if was_cut:  # the reference's gap is above the cut too, and g is a lower bound
            seen_cut += 1
            assert g > 1.0 + 1e-6 and g_ref > 1.0 + 1e-6, (g, g_ref)
            sampled = min(sdf(*solid.packed(), a + t * (b - a))[0] for t in np.linspace(0, 1, 201))
            assert sampled - radius >= g - 1e-9, (sampled - radius, g)
        else:
            seen_exact += 1
            assert g == g_ref and np.array_equal(p, p_ref) and np.array_equal(n, n_ref)
    assert seen_cut and seen_exact


def test_arithmetic_reproduces_blas():
    a = arithmetic()
    assert a["blas"] in ("emulated", "called") and a["arccos"] in ("numpy", "libm")
    assert a["blas"] == "called" or a["mismatches"] == 0


def test_work_counters():
    trial_stats(reset=True)
    scene, start, target = CASES["sphere"]
    execute_fast(
        MotorPlan(0.3, (0.0, -30.0, 350.0), (0.0, -90.0, 30.0)), scene, reach_target=target
    )
    st = trial_stats(reset=True)
    assert set(st) == set(STAT_NAMES)
    assert st["trials"] == 1 and st["full_checks"] >= 1 and st["steps"] >= 2
    assert trial_stats()["trials"] == 0


def test_bench_reports_its_figures():
    import argparse
    import json

    from ilgm.bench import add_subparser, run_bench

    out = run_bench(["se2a"], trials=40, reference_trials=5, compile=False)
    json.dumps(out)  # --json prints it
    s = out["scenes"]["se2a"]
    assert s["trials_per_s"] > 0 and s["reference_trials_per_s"] > 0 and s["same_rewards"]
    assert set(out["stability_evals_per_s"]) == {"2", "6", "16"}
    assert out["peak_rss_mib"] > 0 and out["arithmetic"]["blas"] in ("emulated", "called")
    parser = argparse.ArgumentParser(prog="ilgm")
    add_subparser(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["bench", "--scenes", "se1b,se2a", "--trials", "10", "--json"])
    assert args.func.__name__ == "_cmd_bench" and args.trials == 10 and args.json


def test_calling_blas_gives_the_same_trials():
    """The fallback where OpenBLAS's fused pattern does not hold (another CPU's kernels):
    BLAS itself computes the products, as in the reference."""
    import ilgm.motor.fast as fast

    fast.arithmetic()
    saved = dict(fast._CALIBRATION)
    fast._CALIBRATION["mode"] = fast.BLAS_CALLED
    fast._SETTINGS.clear()
    try:
        rng = np.random.default_rng(21)
        for case in ("sphere", "cube_table_below_rest", "dowel45"):
            scene, start, target = CASES[case]
            for k in range(16):
                plan = random_plan(rng, k % 2 == 1)
                kw = dict(
                    reach_target=target, auto_palm=k % 2 == 1, params=PARAMS, start_arm_deg=start
                )
                diff = _differences(run_trial(plan, scene, **kw), run_trial_fast(plan, scene, **kw))
                assert not diff, (case, plan, diff)
    finally:
        fast._CALIBRATION.update(saved)
        fast._SETTINGS.clear()
