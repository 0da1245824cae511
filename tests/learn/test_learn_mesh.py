"""Meshes, preferred values, index distances, eq. 9 codes and eq. 15 population vectors."""

import math

import numpy as np
import pytest

from ilgm.learn import (
    Dimension,
    Layer,
    Mesh,
    hand_position_mesh,
    virtual_finger_mesh,
    wrist_rotation_mesh,
)

E1 = 0.36787944117144233  # exp(-1)
E2 = 0.1353352832366127  # exp(-2)
E4 = 0.01831563888873418  # exp(-4)
E_SQRT2 = 0.2431167344342142  # exp(-sqrt(2))


def test_circular_preferred_values_do_not_duplicate_the_endpoint():
    d = Dimension("azimuth", -180.0, 180.0, 4, circular=True)
    np.testing.assert_allclose(d.preferred_values(), [-180.0, -90.0, 0.0, 90.0])


def test_non_circular_preferred_values_include_both_ends():
    d = Dimension("elevation", -90.0, 90.0, 7)
    np.testing.assert_allclose(d.preferred_values(), [-90, -60, -30, 0, 30, 60, 90])


def test_single_unit_uses_the_single_value():
    assert Dimension("heading", -20.0, 80.0, 1, single_value=0.0).preferred_values() == [0.0]
    h = hand_position_mesh(4, 3, 1, (100.0, 300.0))
    np.testing.assert_allclose(h.axes[2], [200.0])  # default: middle of the radius range
    h = hand_position_mesh(4, 3, 1, (100.0, 300.0), radius_single=250.0)
    np.testing.assert_allclose(h.axes[2], [250.0])
    r = wrist_rotation_mesh(9, 9, 1)
    np.testing.assert_allclose(r.axes[2], [0.0])
    np.testing.assert_allclose(r.axes[0][[0, -1]], [-180.0, 80.0])


def test_paper_layers():
    v = virtual_finger_mesh()
    np.testing.assert_allclose(v.axes[0], np.linspace(0, 1, 10))
    h = hand_position_mesh(10, 10, 10, (50.0, 500.0))
    assert h.shape == (10, 10, 10) and h.names == ("azimuth", "elevation", "radius")
    assert h.dimensions[0].circular and not h.dimensions[1].circular
    assert h.axes[0][0] == -180.0 and h.axes[0][-1] == 144.0
    assert wrist_rotation_mesh(None, None, None) is None
    with pytest.raises(ValueError):
        wrist_rotation_mesh(9, None, 1)


def test_units_are_numbered_in_c_order():
    m = Mesh([Dimension("a", 0.0, 1.0, 2), Dimension("b", 0.0, 2.0, 3)])
    assert m.unravel(4) == (1, 1)
    assert m.ravel((1, 2)) == 5
    np.testing.assert_array_equal(m.index_coords[3], [1, 0])
    np.testing.assert_allclose(m.preferred[5], [1.0, 2.0])


def test_index_distance_wraps_only_on_circular_dimensions():
    circ = Mesh([Dimension("az", -180.0, 180.0, 4, circular=True)])
    line = Mesh([Dimension("x", 0.0, 3.0, 4)])
    assert circ.index_distance_table()[0, 3] == 1.0
    assert line.index_distance_table()[0, 3] == 3.0
    sq = Mesh([Dimension("x", 0.0, 1.0, 2), Dimension("y", 0.0, 1.0, 2)])
    assert sq.index_distance_table()[0, 3] == pytest.approx(math.sqrt(2.0))


def test_eq9_code_on_a_tiny_mesh():
    # 2 x 2 mesh, sigma^2 = 0.5: exp(-delta/(2 sigma^2)) = exp(-delta), delta not squared.
    sq = Mesh([Dimension("x", 0.0, 1.0, 2), Dimension("y", 0.0, 1.0, 2)])
    np.testing.assert_allclose(sq.population_code(0, 0.5), [1.0, E1, E1, E_SQRT2], rtol=1e-12)
    np.testing.assert_allclose(sq.code_table(0.5)[3], [E_SQRT2, E1, E1, 1.0], rtol=1e-12)
    # Circular, 5 units, sigma^2 = 0.25: distances from unit 0 are 0, 1, 2, 2, 1.
    circ = Mesh([Dimension("az", -180.0, 180.0, 5, circular=True)])
    np.testing.assert_allclose(circ.population_code(0, 0.25), [1.0, E2, E4, E4, E2], rtol=1e-12)


def test_code_at_a_fractional_index():
    line = Mesh([Dimension("x", 0.0, 1.0, 3)])
    np.testing.assert_allclose(line.code_at([0.5], 0.25), [E1, E1, math.exp(-3)], rtol=1e-12)


def test_eq15_population_vector_is_the_weighted_mean():
    v = Mesh([Dimension("enclosure", 0.0, 1.0, 3)])
    # Activities 1, e^-1, e^-2 on preferred values 0, 0.5, 1 (hand computed).
    assert v.population_vector(np.array([1.0, E1, E2]))[0] == pytest.approx(
        0.21239480869777927, rel=1e-12
    )
    assert v.population_vector(np.array([E1, 1.0, E1]))[0] == pytest.approx(0.5, abs=1e-15)
    with pytest.raises(ValueError):
        v.population_vector(np.zeros(3))


def test_eq15_azimuth_is_averaged_on_the_circle():
    az = Mesh([Dimension("azimuth", -180.0, 180.0, 36, circular=True)])
    i_m170 = int(np.flatnonzero(np.isclose(az.axes[0], -170.0))[0])
    i_170 = int(np.flatnonzero(np.isclose(az.axes[0], 170.0))[0])
    w = np.zeros(36)
    w[[i_m170, i_170]] = 1.0
    assert az.population_vector(w)[0] == pytest.approx(180.0, abs=1e-9)  # not 0
    w[i_170] = 3.0
    assert az.population_vector(w)[0] == pytest.approx(174.96163122670254, abs=1e-9)


def test_code_of_a_unit_decodes_to_its_azimuth_on_the_circle():
    h = hand_position_mesh(8, 3, 1, (100.0, 300.0))
    layer = Layer(h, 0.25)
    for unit in range(h.size):
        az_pref, el_pref, _ = h.preferred[unit]
        az, el, rad = layer.value(unit)
        # The code is symmetric around the unit on the circle: the mean is its azimuth.
        assert (az - az_pref + 180.0) % 360.0 - 180.0 == pytest.approx(0.0, abs=1e-9)
        assert -180.0 < az <= 180.0
        assert rad == pytest.approx(200.0)
        # Elevation is a plain weighted mean (eq. 15, D16), computed here independently:
        # exp(-delta/(2 sigma^2)) with delta wrapping over the 8 azimuth units.
        i0, j0, _ = h.index_coords[unit]
        num = den = 0.0
        for i in range(8):
            for j in range(3):
                di = min(abs(i - i0), 8 - abs(i - i0))
                w = math.exp(-math.hypot(di, j - j0) / 0.5)
                num += w * h.axes[1][j]
                den += w
        assert el == pytest.approx(num / den, abs=1e-9)
        if el_pref != 0.0:
            # Edge units: the mean is pulled inward, by less than half a unit (45 deg).
            assert 45.0 < abs(el) < 90.0 and np.sign(el) == np.sign(el_pref)


def test_layer_tables_match_the_mesh():
    m = hand_position_mesh(4, 3, 2, (100.0, 300.0))
    layer = Layer(m, 0.4)
    for unit in (0, 7, 23):
        np.testing.assert_allclose(layer.code(unit), m.population_code(unit, 0.4), rtol=1e-12)
        np.testing.assert_allclose(
            layer.value(unit), m.population_vector(layer.code(unit)), rtol=1e-12
        )
    with pytest.raises(ValueError):
        layer.code_table[0, 0] = 2.0  # shared rows are read-only


def test_layer_tables_are_the_whole_products_bit_for_bit():
    """The code table row by row and the population vectors BLOCK rows at a time give the
    same numbers as the N x N code table and one product over it (so the linear-memory layer
    of issue 10 changed no trial)."""
    from threadpoolctl import threadpool_limits

    from ilgm.config import load_config
    from ilgm.experiments.conditions import make_learner

    # make_learner builds the tables on one BLAS thread (issue 10, defect 5); so does this
    for name, overrides in (("se1a", None), ("se1b", None), ("se4", {"profile": "original"})):
        learner = make_learner(load_config(name, overrides))
        for layer in (learner._V, learner._H, learner._R):
            if layer is None:
                continue
            m = layer.mesh
            full = m.code_table(layer.sigma2) if layer.spread else np.eye(m.size)
            assert np.array_equal(layer.code_table, full), (name, m)
            with threadpool_limits(limits=1):
                values = m.population_vectors(full)
            assert np.array_equal(layer.value_table, values), (name, m)


def test_a_large_layer_keeps_no_n_by_n_table():
    """Issue 10, defect 7: above TABLE_UNITS units a layer's memory is linear in its units
    (the codes computed when asked for), and its codes and values are the mesh's."""
    import tracemalloc

    from ilgm.learn.layer import TABLE_UNITS

    m = hand_position_mesh(45, 45, 1, (100.0, 300.0))  # 2025 units
    assert m.size > TABLE_UNITS
    tracemalloc.start()
    layer = Layer(m, 0.25)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert layer.code_table is None
    assert peak < m.size * m.size * 8 / 4  # an N x N table alone would be 32 MB
    for unit in (0, 1000, 2024):
        np.testing.assert_array_equal(layer.code(unit), m.population_code(unit, 0.25))
        np.testing.assert_allclose(layer.value(unit), m.population_vector(layer.code(unit)),
                                   rtol=1e-12, atol=1e-12)  # fmt: skip
    with pytest.raises(ValueError):
        layer.code(3)[0] = 2.0  # read-only as the table's rows
