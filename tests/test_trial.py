"""A whole trial, plan to reward (MG then ME), on real executions of the body."""

import math

import numpy as np
import pytest

from ilgm.motor import MotorPlan, execute
from ilgm.trial import EvaluationParams, evaluate_trial, run_trial
from ilgm.world import Scene, Sphere

SPHERE = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
SE1 = EvaluationParams(cost_threshold=0.75, neg_reinforcement=-0.1, palm_threshold=125.0)
# Found by a random search over plans (seed 5): the palm and two digits enclose the sphere.
ENCLOSURE = MotorPlan(0.8, (-96.9, 21.8, 453.1), (-136.2, -70.0, 54.8))
FINGERTIP_POKE = MotorPlan(0.3, (0.0, 0.0, 250.0), (0.0, 0.0, 0.0))


def test_enclosure_by_palm_and_fingers_is_rewarded():
    ev = run_trial(ENCLOSURE, SPHERE, reach_target="INDEX1", params=SE1)
    segs = [c.segment for c in ev.contacts]
    assert "palm" in segs and len(segs) >= 3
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
    trial = execute(ENCLOSURE, SPHERE, reach_target="INDEX1")
    a = evaluate_trial(trial, SPHERE, SE1)
    b = evaluate_trial(trial, SPHERE, EvaluationParams(0.75, -0.1, 125.0,
                                                       length_scale=SPHERE.object.grasp_radius))
    assert a.error.value == b.error.value
    c = evaluate_trial(trial, SPHERE, EvaluationParams(0.75, -0.1, 125.0, length_scale=10.0))
    assert c.error.torque > a.error.torque or np.isclose(a.error.torque, 0.0)
