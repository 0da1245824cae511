import numpy as np
import pytest

from ilgm.config import SimulationConfig
from ilgm.motor.contacts import CONTACT, virtual_palm
from ilgm.motor.settings import MotorSettings
from ilgm.world import Cylinder


def _palm(center, through_centre, threshold=150.0):
    bar = Cylinder(100.0, 698.0).solid().geometry()[0]  # along x, centre at the origin
    none = np.zeros(0, CONTACT)  # the simulator's palm needs no finger push
    normal = np.array([0.0, 1.0, 0.0])  # the palm faces +y, toward the bar
    return virtual_palm(
        bar, none, np.asarray(center, float), normal, threshold, False, through_centre
    )


def test_palm_distance_along_the_normal_or_through_the_object_centre():
    # near the bar's end: the surface is 50 ahead of the palm, but the line through the
    # centre crosses the bar 300 along it
    joins, point, _, d = _palm((300.0, -150.0, 0.0), False)
    assert joins and d == pytest.approx(50.0, abs=1e-3)
    np.testing.assert_allclose(point, (300.0, -100.0, 0.0), atol=1e-3)
    joins, _, _, d = _palm((300.0, -150.0, 0.0), True)
    assert not joins
    # beside the bar: straight ahead misses it; the crossing through the centre is 130 away
    assert not _palm((0.0, -150.0, 120.0), False)[0]
    joins, point, inward, d = _palm((0.0, -150.0, 120.0), True)
    assert joins and d == pytest.approx(130.0, abs=1e-3)
    np.testing.assert_allclose(point, (0.0, -100.0, 0.0), atol=1e-3)
    np.testing.assert_allclose(inward, (0.0, 1.0, 0.0), atol=1e-6)
    assert not _palm((0.0, -150.0, 120.0), True, threshold=129.0)[0]


def test_palm_distance_reaches_the_motor_settings_from_the_config():
    c = SimulationConfig(profile="paper", palmDistance="throughCentre")
    assert MotorSettings.from_config(c).steps().palm_through_centre
    assert (
        MotorSettings.from_config(SimulationConfig(profile="original")).steps().palm_through_centre
    )
    along = SimulationConfig(profile="original", palmDistance="alongNormal")
    assert not MotorSettings.from_config(along).steps().palm_through_centre
    assert not MotorSettings.from_config(SimulationConfig()).steps().palm_through_centre
    with pytest.raises(ValueError, match="palm_distance"):
        MotorSettings(palm_distance="sideways")


def test_no_virtual_palm_when_the_object_centre_is_behind_the_palm():
    """palmModel virtual: a grasp with the object's centre behind the palm plane is rejected
    before the palm test (Hand.contact returns first), so it has no virtual palm, though the
    line through the centre along the palm normal may meet the object near the palm centre."""
    from ilgm.motor import MotorPlan
    from ilgm.trial import EvaluationParams, run_trial
    from ilgm.world import Scene

    settings = MotorSettings.from_config(
        SimulationConfig(profile="original", palmDistance="throughCentre")
    )
    bar = Cylinder(100.0, 698.0, (0.0, -444.6, 471.6), sides=6)
    scene, solid = Scene(bar), bar.solid().geometry()[0]
    params = EvaluationParams(palm_threshold=150.0)
    rng = np.random.default_rng(3)
    behind = would_join = 0
    for _ in range(200):
        plan = MotorPlan(
            float(rng.uniform(0, 1)),
            (float(rng.uniform(-30, 90)), float(rng.uniform(-60, 60)), 400.0),
            (float(rng.uniform(-180, 10)), float(rng.uniform(-90, 90)), 0.0),
        )
        ev = run_trial(plan, scene, params=params, settings=settings)
        if not (ev.trial.outcome == "contact" and ev.trial.behind_palm):
            continue
        behind += 1
        assert not ev.success and not any(c.virtual for c in ev.contacts)
        center, normal = np.asarray(ev.trial.palm_center), np.asarray(ev.trial.palm_normal)
        none = np.zeros(0, CONTACT)
        would_join += virtual_palm(solid, none, center, normal, 150.0, False, True)[0]
    assert behind > 0 and would_join > 0  # the rule is what keeps the palm out
