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
    c = SimulationConfig(profile="original", palmDistance="throughCentre")
    assert MotorSettings.from_config(c).steps().palm_through_centre
    plain = MotorSettings.from_config(SimulationConfig(profile="original"))
    assert not plain.steps().palm_through_centre
    with pytest.raises(ValueError, match="palm_distance"):
        MotorSettings(palm_distance="sideways")
