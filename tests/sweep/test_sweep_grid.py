"""The sweep's parsing, points and folder names, its table and figure: no training here."""

from __future__ import annotations

import math

import pytest

from ilgm.config import ConfigError
from ilgm.sweep import (
    Point,
    SweepError,
    expand,
    parse_grid,
    parse_seeds,
    plot_sweep,
    sweep_table,
    t_interval,
)
from ilgm.sweep.grid import folder_value, typed_values


def test_parse_seeds_forms():
    assert parse_seeds("0-3") == [0, 1, 2, 3]
    assert parse_seeds("0,3,5") == [0, 3, 5]
    assert parse_seeds("0-3,8") == [0, 1, 2, 3, 8]
    assert parse_seeds(" 7 ") == [7]
    assert parse_seeds(4) == [4]
    assert parse_seeds([2, 1]) == [2, 1]


@pytest.mark.parametrize("bad", ["", "a", "3-1", "0-3,2", "1,,2", "-1", "1.5"])
def test_parse_seeds_rejects(bad):
    with pytest.raises(SweepError):
        parse_seeds(bad)


def test_parse_grid():
    grid = parse_grid(["eta=0.25, 0.5,1.0", "randomness=0.9", "objectTILT=0 90,45"])
    # Tags by their canonical names (as the config loader reads them); values as text.
    assert grid == {
        "eta": ["0.25", "0.5", "1.0"],
        "Randomness": ["0.9"],
        "objectTILT": ["0 90", "45"],
    }


@pytest.mark.parametrize(
    "items",
    [
        ["eta"],
        ["=1"],
        ["etaa=1"],
        ["eta=1", "eta=2"],
        ["eta=1,1"],
        ["eta=1,"],
        ["seed=1,2"],
        ["MAXBABBLE=10"],
    ],
)
def test_parse_grid_rejects(items):
    with pytest.raises(ConfigError):
        parse_grid(items)


def test_points_and_folders():
    points = expand([3, 4], {"eta": ["0.5", "1"], "Randomness": ["0.9"]})
    assert [p.label for p in points] == [
        "eta=0.5 Randomness=0.9 seed=3",
        "eta=0.5 Randomness=0.9 seed=4",
        "eta=1 Randomness=0.9 seed=3",
        "eta=1 Randomness=0.9 seed=4",
    ]
    # Folders sort the tags by name, so the order of --set options does not move a point.
    assert points[0].key == "eta=0.5/Randomness=0.9/seed=3"
    swapped = expand([3, 4], {"Randomness": ["0.9"], "eta": ["0.5", "1"]})
    assert [p.key for p in swapped] == [p.key for p in points]
    assert expand([1], {})[0].key == "seed=1"
    assert Point((("objectTILT", "0 90"),), 2).key == "objectTILT=0%2090/seed=2"
    assert folder_value("a/b\\c:d*?") == "a%2Fb%5Cc%3Ad%2A%3F"
    assert folder_value("1.") == "1%2E"


def test_typed_values():
    assert typed_values(["1", "2"]) == [1, 2]
    assert typed_values(["0.5", "1"]) == [0.5, 1.0]
    assert typed_values(["above", "1"]) == ["above", "1"]


def test_t_interval():
    mean, half, n = t_interval([1.0, 2.0, 3.0, None, float("nan")])
    assert (mean, n) == (2.0, 3)
    assert half == pytest.approx(4.302652729911275 * 1.0 / math.sqrt(3))  # t(0.975, 2)
    assert math.isnan(t_interval([1.0])[1])
    assert t_interval([])[2] == 0


def _record(eta, tilt, seed, x):
    return {
        "key": f"eta={eta}/objectTILT={tilt}/seed={seed}",
        "params": {"eta": eta, "objectTILT": tilt},
        "seed": seed,
        "trials": 10,
        "test_trials": 5,
        "test_successes": 1,
        "train_success": x,
        "train_success_last20": x,
        "test_success": x,
        "test_power_share": None,
        "test_E_min_mean": None,
        "wall_s": 1.0 + x,
    }


def test_table_and_plot_of_two_parameters(tmp_path):
    grid = {"eta": ["0.5", "1"], "objectTILT": ["0", "0 90"]}
    recs = [
        _record(e, t, s, 0.1 * s + 0.2 * i)
        for i, (e, t) in enumerate([(e, t) for e in grid["eta"] for t in grid["objectTILT"]])
        for s in range(3)
    ]
    table = sweep_table(recs, grid, "se3b")
    assert table.column("eta").to_pylist()[:3] == [0.5, 0.5, 0.5]
    assert table.column("objectTILT").to_pylist()[3] == "0 90"
    assert table.column("test_power_share").null_count == len(recs)
    out = plot_sweep(table, grid, tmp_path / "p.png", "se3b")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
