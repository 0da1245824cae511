"""successModel = physics (issue 23): a trial's success is its grasp held in MuJoCo.

The plans below were found by drawing random plans (the untrained learner in testing mode)
and keeping the first of each kind; they are fixtures, not results: each test checks what
the judge makes of them against what the criterion does."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from grasps import S, gaps, sphere_enclosure

from ilgm.body import JOINT_NAMES
from ilgm.config import load_config
from ilgm.experiments.conditions import training_conditions
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.physics.judge import judge, may_hold, out_of_the_object
from ilgm.physics.lift import lift_test
from ilgm.physics.params import DEFAULT_PARAMS
from ilgm.physics.units import METRES_PER_UNIT
from ilgm.session.loop import condition_trial
from ilgm.trial import EvaluationParams

J = {n: i for i, n in enumerate(JOINT_NAMES)}

# (experiment, condition index, (v, h, r)) of random plans
CRITERION_ONLY = (  # eq. 5 accepts it; two fingertips on one side: physics drops it
    "se1b",
    0,
    (
        0.11504000446252974,
        (60.0, -17.57573569303594, 400.0),
        (-101.85830075821926, 53.527778514686396, 2.2008447958762107),
    ),
)
PHYSICS_ONLY = (  # eq. 5 rejects it; index, middle, ring and thumb round the sphere hold it
    "se1b",
    0,
    (
        0.22298953600381635,
        (0.0, -51.64842622507793, 400.0),
        (-50.0, -84.17832363326784, 73.535482941064),
    ),
)


def _trial(case, success_model: str):
    exp, ci, (v, h, r) = case
    cfg = load_config(exp, {"profile": "mujoco"})
    cond = training_conditions(cfg)[ci]
    params = replace(EvaluationParams.from_config(cfg), success_model=success_model)
    settings = MotorSettings.from_config(cfg)
    return condition_trial(MotorPlan(v, h, r), cond, cfg, params, settings), cond, cfg


@pytest.mark.parametrize(
    ("case", "criterion_says"), [(CRITERION_ONLY, True), (PHYSICS_ONLY, False)]
)
def test_the_switch_changes_the_reward_both_ways(case, criterion_says):
    crit, _, cfg = _trial(case, "criterion")
    phys, _, _ = _trial(case, "physics")
    assert crit.success is criterion_says and phys.success is not criterion_says
    # the same movement and contacts, only the verdict differs
    assert np.array_equal(crit.trial.q_final, phys.trial.q_final)
    assert crit.error.value == phys.error.value or not crit.error.evaluable
    assert crit.physics is None and phys.physics is not None
    if criterion_says:
        assert crit.reward > 0 and phys.reward == cfg.negReinforcement
        assert not phys.physics.lifted
    else:
        assert crit.reward == cfg.negReinforcement
        out = phys.physics
        assert out.simulated and out.held and out.lifted
        # eq. 5's shape on the physical quality
        assert out.quality == pytest.approx(out.lift_slip_m / DEFAULT_PARAMS.max_slip_m)
        assert phys.reward == pytest.approx(0.5 + math.exp(-out.quality))
        assert 0.5 + math.exp(-1.0) < phys.reward <= 1.5


def test_the_log_records_the_physical_outcome():
    from ilgm.experiments.conditions import training_conditions as tc
    from ilgm.learn import Plan
    from ilgm.session.records import LOG_SCHEMA, TrialRecord

    ev, cond, cfg = _trial(PHYSICS_ONLY, "physics")
    v, h, r = PHYSICS_ONLY[2]
    plan = Plan(0, 0, 0, v, h, r, False, False, False, 1.0, 1.0, 1.0)
    row = TrialRecord(0, "train", 0, tc(cfg)[0], 0, 0, 0, plan, ev).row()
    assert set(row) == set(LOG_SCHEMA.names)
    assert row["held"] is True and row["lifted"] is True and row["success"] is True
    assert row["overlap_mm"] <= 1.0 and row["slip_mm"] < 5.0
    assert row["quality"] == pytest.approx(row["slip_mm"] / 5.0)
    # the six-direction test's verdict beside the lift test's (issue 29)
    assert row["directions_held"] == sum(ev.physics.directions_held)
    assert row["grip"] is (row["directions_held"] == 6)
    crit, _, _ = _trial(PHYSICS_ONLY, "criterion")
    row = TrialRecord(0, "train", 0, cond, 0, 0, 0, plan, crit).row()
    assert row["held"] is None and row["quality"] is None and row["grip"] is None


def test_the_necessary_condition():
    up, down, side = np.array([0, 1.0, 0]), np.array([0, -1.0, 0]), np.array([1.0, 0, 0])
    assert not may_hold(np.zeros((0, 3))) and not may_hold(up[None])
    assert not may_hold(np.array([up, side, up]))  # all within 90 degrees: one side
    assert may_hold(np.array([up, down])) and may_hold(np.array([up, side, -side]))
    # a trial that fails it is not simulated, and it is not held
    out = judge(np.zeros(19), sphere_enclosure().scene, np.array([up, side]))
    assert not out.simulated and not out.held and out.quality is None


def _deeper(q: np.ndarray, scene, segment: str, joint: str, depth_units: float) -> np.ndarray:
    """The posture with `joint` flexed until `segment` is `depth_units` inside the object."""
    q = q.copy()
    for _ in range(2000):
        if -gaps(q, scene, [segment])[segment] >= depth_units:
            return q
        q[J[joint]] += math.radians(0.05)
    raise AssertionError(f"{segment} never got {depth_units} units deep")


def test_a_posture_5_mm_deep_is_brought_out_before_the_test():
    g = sphere_enclosure(forward=40.0, thumb_rotation_deg=60.0)
    five_mm = 0.005 / METRES_PER_UNIT
    q = _deeper(g.q, g.scene, "middle_distal", "middle_dip", five_mm)
    q_out, before, after = out_of_the_object(q, g.scene)
    assert before == pytest.approx(0.005, abs=2e-4)
    assert after <= DEFAULT_PARAMS.max_overlap_m
    assert -gaps(q_out, g.scene, ["middle_distal"])["middle_distal"] * METRES_PER_UNIT <= 0.001
    # opened along its flexion: only the middle finger's joints moved, toward extension
    moved = np.flatnonzero(q_out != q)
    assert {JOINT_NAMES[j] for j in moved} <= {"middle_mcp", "middle_dip"} and len(moved)
    assert np.all(q_out[moved] < q[moved])
    normals = np.array([[0, 1.0, 0], [0, -1.0, 0]])
    out = judge(q, g.scene, normals)
    assert out.overlap_before_m == pytest.approx(before) and out.overlap_m == after
    assert out.simulated


FOREARM = (  # the forearm under the sphere, three fingertips and the thumb round it
    "se1b",
    0,
    (
        0.7770104639961833,
        (-120.0, -81.14810414098226, 400.0),
        (-151.29130668147158, -53.57009450323759, 57.93617034643276),
    ),
)


def test_a_forearm_supported_object_is_not_held():
    ev, cond, _ = _trial(FOREARM, "physics")
    q, _, _ = out_of_the_object(ev.trial.q_final, cond.scene)
    # with the forearm allowed to bear it, the object is carried through lift and shake
    with_arm = lift_test(q, cond.scene, lift=True, arm_holds=True, stop_early=True)
    assert with_arm.held and with_arm.lifted and with_arm.opposed, with_arm.reason
    assert "forearm" in with_arm.contact_segments
    # by the hand alone it is not
    assert ev.physics.simulated and not ev.physics.lifted and not ev.success


def test_the_forearm_does_not_touch_the_object_in_the_test():
    """Held by the hand alone: in the judge's model the upper arm and forearm pass through
    the object (an object resting on or wedged against the forearm falls)."""
    import mujoco

    from ilgm.body import segment_endpoints
    from ilgm.physics.mjcf import OBJECT_GEOM, build_model
    from ilgm.world import Scene, Sphere

    q = np.zeros(19)
    ends = segment_endpoints(q)
    mid = ends[S["forearm"]].mean(axis=0)
    # a ball straddling the forearm's middle
    scene = Scene(Sphere(circumradius=40.0, center=tuple(float(x) for x in mid)))
    touching = {}
    for arm_holds in (True, False):
        m = build_model(scene, table=False, arm_holds=arm_holds)
        d = mujoco.MjData(m)
        mujoco.mj_forward(m, d)
        obj = m.geom(OBJECT_GEOM).id
        touching[arm_holds] = {
            m.geom(c.geom2 if c.geom1 == obj else c.geom1).name
            for c in d.contact[: d.ncon]
            if obj in (c.geom1, c.geom2)
        }
    assert "forearm" in touching[True]
    assert not touching[False] & {"forearm", "upper_arm"}


@pytest.mark.slow
def test_the_necessary_condition_skips_no_grasp_physics_holds():
    """What the condition loses, as studies/mujoco/necessary_condition.py measures it, on
    fewer trials: random contact trials simulated whatever their contacts; none that physics
    lifts fails the condition."""
    from ilgm.experiments.conditions import make_learner
    from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested

    lifted = lost = 0
    for exp in ("se4", "se1b"):
        cfg = load_config(exp, {"profile": "mujoco"})
        conds = ceiling_conditions(cfg)
        learner = make_learner(cfg)
        rng = np.random.default_rng(11)
        params = replace(EvaluationParams.from_config(cfg), success_model="criterion")
        settings = MotorSettings.from_config(cfg)
        n = draws = 0
        while n < 300:
            cond = conds[draws % len(conds)]
            draws += 1
            plan = learner.plan(cond.affordance, rng, testing=True)
            tr = trial_as_tested(cfg, plan, cond, params, settings)[0].trial
            if not tr.contacts or tr.table_collision:
                continue
            n += 1
            normals = np.array([k.normal for k in tr.contacts]).reshape(-1, 3)
            out = judge(tr.q_final, cond.scene, normals, hand=tr.hand, necessary=False)
            lifted += out.lifted
            lost += out.lifted and not may_hold(normals)
    assert lifted >= 3  # the measurement has something to lose
    assert lost == 0
