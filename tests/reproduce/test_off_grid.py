"""SE4's generalisation probes (issue 14, item 5): the 20 points, their test spec, the measure."""

from __future__ import annotations

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import conditions_at, location_from_shoulder
from ilgm.reproduce import se4
from ilgm.reproduce.data import TestData
from ilgm.reproduce.specs import TINY, spec_from_dict


def test_probe_points_are_off_the_grid_nodes_at_three_radii():
    cfg = load_config("se4")
    nodes = set(cfg.grid_nodes())
    pts = se4.off_grid_points()
    assert len(pts) == 20
    for (p, m, r), xyz in zip(se4.OFF_GRID, pts, strict=True):
        par, mer, rad = location_from_shoulder(xyz)
        assert abs(par - p) < 1e-6 and abs(mer - m) < 1e-6 and abs(rad - r) < 1e-6
        assert (p, m) not in nodes
    assert {r for _, _, r in se4.OFF_GRID} == {1000.0, 1100.0, 1200.0}
    # the points are testable as `ilgm test --object-at` tests them
    assert len(conditions_at(cfg, list(pts))) == 20


def test_the_probe_test_survives_run_json():
    (spec,) = se4.runs(TINY, 0)
    again = spec_from_dict(spec.to_dict())
    assert again == spec
    (probe,) = [t for t in again.tests if t.name == "offgrid20"]
    assert probe.points == se4.off_grid_points() and probe.n == 100


def test_off_grid_observation_counts_per_point_and_radius():
    k = len(se4.OFF_GRID)
    ok = np.zeros(2 * k, dtype=bool)
    ok[0] = ok[k] = True  # the first point (RAD 1100) twice
    ok[7] = True  # the first RAD 1000 point once
    obs = se4.off_grid_observation(TestData.from_columns("offgrid20", {"success": ok}))
    assert (obs["measured"].k, obs["measured"].n) == (3, 2 * k)
    assert obs["points_ok"] == 2
    assert obs["r1100"] == 2 / 14 and obs["r1000"] == 1 / 12 and obs["r1200"] == 0.0
