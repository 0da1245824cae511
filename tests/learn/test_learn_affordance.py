"""Affordance layer encodings (Step 0; SE3a, SE3b, SE4)."""

import math

import numpy as np
import pytest

from ilgm.learn import affordance_off, existence, location_code, tilt_code


def test_existence_is_one_unit_at_one():
    np.testing.assert_array_equal(existence(), [1.0])


@pytest.mark.parametrize(("tilt", "peak"), [(0.0, 0), (30.0, 3), (90.0, 9)])
def test_tilt_code_peaks_at_the_right_unit(tilt, peak):
    a = tilt_code(tilt, 0.0, 90.0, sigma2=0.5)
    assert a.shape == (10,)
    assert int(np.argmax(a)) == peak and a[peak] == pytest.approx(1.0)
    # Same form as eq. 9: exp(-|k - f| / (2 sigma^2)), f the fractional index.
    k = np.arange(10)
    np.testing.assert_allclose(a, np.exp(-np.abs(k - peak) / 1.0), rtol=1e-12)


def test_tilt_code_between_units_and_its_range():
    a = tilt_code(45.0, 0.0, 90.0, sigma2=0.5)  # fractional index 4.5
    assert a[4] == pytest.approx(a[5]) and a[4] == pytest.approx(math.exp(-0.5))
    b = tilt_code(20.0, 10.0, 30.0, sigma2=0.5)  # the middle of minTILT..maxTILT
    assert b[4] == pytest.approx(b[5]) and b.max() < 1.0


def test_location_code_is_a_10x10_population_code():
    a = location_code(-15.0, 45.0, (-45.0, 45.0), (-45.0, 45.0), sigma2=0.5)
    assert a.shape == (100,)
    grid = a.reshape(10, 10)  # (azimuth, elevation)
    assert np.unravel_index(int(np.argmax(a)), (10, 10)) == (3, 9)
    assert grid[3, 9] == pytest.approx(1.0)
    assert grid[4, 9] == pytest.approx(math.exp(-1.0))
    assert grid[4, 8] == pytest.approx(math.exp(-math.sqrt(2.0)))
    other = location_code(15.0, -45.0, (-45.0, 45.0), (-45.0, 45.0), sigma2=0.5)
    assert np.unravel_index(int(np.argmax(other)), (10, 10)) == (6, 0)


def test_affordance_off_is_all_ones_of_the_tilt_length():
    a = affordance_off()
    np.testing.assert_array_equal(a, np.ones(10))
    assert a.shape == tilt_code(45.0).shape
