"""A whole trial, plan to reward (MG then ME), on real executions of the body."""

import math

import numpy as np
import pytest

from ilgm.experiments.conditions import object_center
from ilgm.motor import MotorPlan, execute
from ilgm.trial import EvaluationParams, evaluate_trial, run_trial
from ilgm.world import Scene, Sphere

SPHERE = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
SE1 = EvaluationParams(cost_threshold=0.75, neg_reinforcement=-0.1, palm_threshold=125.0)
# The SE1b sphere (se1b.res) and a plan ILGM learned there: from below, the palm and the
# little finger close on the sphere.
SE1B_SPHERE = Scene(Sphere(132.0, tuple(object_center(-20.0, 0.0, 1100.0))))
ENCLOSURE = MotorPlan(
    0.8849599955374703,
    (-59.99999999999999, -81.14810414098224, 400.0),
    (51.65123214755841, -70.37392994830967, -13.224438339880622),
)
FINGERTIP_POKE = MotorPlan(0.3, (0.0, 0.0, 250.0), (0.0, 0.0, 0.0))


def test_enclosure_by_palm_and_fingers_is_rewarded():
    ev = run_trial(ENCLOSURE, SE1B_SPHERE, reach_target="INDEX0", params=SE1)
    segs = [c.segment for c in ev.contacts]
    assert "palm" in segs and len(segs) >= 3
    assert not any(c.virtual for c in ev.contacts)
    assert ev.error.evaluable and ev.error.value < SE1.cost_threshold
    assert ev.reward == pytest.approx(0.5 + math.exp(-ev.error.value))
    assert ev.success and ev.grasp_class == "power"
    # The terms add up to E_min.
    e = ev.error
    assert e.force + e.torque + e.slip == pytest.approx(e.value, abs=1e-9)


def test_single_fingertip_touch_is_punished():
    trial = execute(FINGERTIP_POKE, SPHERE, reach_target="INDEX1")
    assert len(trial.contacts) == 1
    ev = evaluate_trial(trial, SPHERE, SE1)
    assert ev.reward == SE1.neg_reinforcement
    assert not ev.success and ev.grasp_class == "none"
    assert not ev.error.evaluable


def test_no_contact_is_punished():
    far = Scene(Sphere(132.0, (0.0, -300.0, 2600.0)))
    ev = run_trial(MotorPlan(0.5, (0.0, 0.0, 250.0), (0.0, 0.0, 0.0)), far, params=SE1)
    assert ev.contacts == () and ev.reward == SE1.neg_reinforcement


def test_length_scale_defaults_to_the_objects_grasp_radius():
    sc = SE1B_SPHERE
    trial = execute(ENCLOSURE, sc, reach_target="INDEX0")
    a = evaluate_trial(trial, sc, SE1)
    b = evaluate_trial(
        trial, sc, EvaluationParams(0.75, -0.1, 125.0, length_scale=sc.object.grasp_radius)
    )
    assert a.error.value == b.error.value
    c = evaluate_trial(trial, sc, EvaluationParams(0.75, -0.1, 125.0, length_scale=10.0))
    assert c.error.torque > a.error.torque or np.isclose(a.error.torque, 0.0)


def test_contacts_that_could_only_pull_bear_no_force():
    """A touch whose push direction leaves the object (d . N <= 0) is kept out of the force
    balance and reported apart (D1, docs/decisions.md)."""
    rng = np.random.default_rng(3)
    seen = 0
    for _ in range(200):
        plan = MotorPlan(
            float(rng.uniform(0, 1)),
            (
                float(rng.uniform(-180, 180)),
                float(rng.uniform(-90, 90)),
                float(rng.uniform(200, 500)),
            ),
            (
                float(rng.uniform(-180, 80)),
                float(rng.uniform(-90, 90)),
                float(rng.uniform(-20, 80)),
            ),
        )
        ev = run_trial(plan, SPHERE, params=SE1)
        for c in ev.contacts:
            assert np.dot(c.direction, c.normal) > 0
        for c in ev.non_bearing:
            assert np.dot(c.direction, c.normal) <= 0
            seen += 1
        physical = [c for c in ev.contacts if not c.virtual]
        assert len(physical) + len(ev.non_bearing) == len(ev.trial.contacts)
    assert seen > 0  # such touches do happen


def _radius_300_plans(n: int = 200, seed: int = 3):
    """Random plans approaching the sphere from 300 units, the wrist's heading 0."""
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield MotorPlan(
            float(rng.uniform(0, 1)),
            (float(rng.uniform(-180, 180)), float(rng.uniform(-90, 90)), 300.0),
            (float(rng.uniform(-180, 80)), float(rng.uniform(-90, 90)), 0.0),
        )


def test_the_simulators_cost_takes_pulling_contacts_too():
    """costModel = simulator: every contact of the list enters the cost, pulling ones too
    (`ContactList.newton` sums each contact's normal component whatever its sign); eq. 4
    keeps them apart (D1). The same trial, evaluated both ways, once by `run_trial` and once
    by `evaluate_trial`."""
    from dataclasses import replace

    sim = replace(SE1, cost_model="simulator")
    seen = 0
    for plan in _radius_300_plans():
        ours = run_trial(plan, SPHERE, params=SE1)
        if not ours.non_bearing:
            continue
        seen += 1
        theirs = run_trial(plan, SPHERE, params=sim)
        assert theirs.non_bearing == ()
        physical = [c for c in theirs.contacts if not c.virtual]
        assert len(physical) == len(theirs.trial.contacts)
        again = evaluate_trial(theirs.trial, SPHERE, sim)
        assert again.non_bearing == () and len(again.contacts) == len(theirs.contacts)
    assert seen > 0


def test_pulling_contacts_tag_separates_the_simulators_cost_from_its_contact_list():
    """pullingContacts = apart with costModel = simulator: the simulator's cost over the
    pushing contacts only (D1); counted (its default with that cost) takes every contact, and
    eq. 4 can count them too. The config's auto value follows costModel."""
    from dataclasses import replace

    from ilgm.config import load_config

    sim = replace(SE1, cost_model="simulator")
    sim_apart = replace(sim, pulling_contacts="apart")
    eq4_counted = replace(SE1, pulling_contacts="counted")
    seen = 0
    for plan in _radius_300_plans():
        counted = run_trial(plan, SPHERE, params=sim)
        apart = run_trial(plan, SPHERE, params=sim_apart)
        ours = run_trial(plan, SPHERE, params=SE1)
        assert [c.segment for c in apart.non_bearing] == [c.segment for c in ours.non_bearing]
        assert [c.segment for c in apart.contacts] == [c.segment for c in ours.contacts]
        if not ours.non_bearing:
            continue
        seen += 1
        assert counted.non_bearing == ()
        assert run_trial(plan, SPHERE, params=eq4_counted).non_bearing == ()
        again = evaluate_trial(apart.trial, SPHERE, sim_apart)
        assert [c.segment for c in again.non_bearing] == [c.segment for c in apart.non_bearing]
    assert seen > 0
    assert load_config("se4", {"profile": "hybrid"}).pullingContacts == "counted"
    assert load_config("se4").pullingContacts == "apart"
    cfg = load_config("se4", {"profile": "hybrid", "pullingContacts": "apart"})
    assert EvaluationParams.from_config(cfg).pulling_contacts == "apart"
    with pytest.raises(ValueError, match="pulling_contacts"):
        run_trial(plan, SPHERE, params=replace(SE1, pulling_contacts="sometimes"))


def test_reward_form_switch_k_changes_the_reward_of_a_stable_grasp():
    """rewardForm (switch k): 0.5 + exp(-E) (eq. 5) or the simulator's 1.5 - E; failures keep
    rs_neg either way, and the profile `original` selects the linear form."""
    from ilgm.config import load_config

    plan = MotorPlan(v=0.8, h=(-96.9, 21.8, 453.1), r=(-136.2, -70.0, 54.8))
    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    exp = run_trial(plan, scene, params=EvaluationParams(reward_form="exp"))
    lin = run_trial(plan, scene, params=EvaluationParams(reward_form="linear"))
    assert exp.success and lin.success
    assert exp.error.value == lin.error.value
    assert exp.reward == 0.5 + math.exp(-exp.error.value)
    assert lin.reward == 1.5 - lin.error.value != exp.reward
    assert EvaluationParams.from_config(load_config("se1b")).reward_form == "exp"
    original = load_config("se1b", overrides={"profile": "original"})
    assert EvaluationParams.from_config(original).reward_form == "linear"
    with pytest.raises(ValueError, match="reward_form"):
        run_trial(plan, scene, params=EvaluationParams(reward_form="square"))
