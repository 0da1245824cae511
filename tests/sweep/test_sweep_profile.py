"""``ilgm sweep --profile``: a sweep of one over the tag profile (D17)."""

from __future__ import annotations

from ilgm.config import SimulationConfig
from ilgm.sweep.cli import main


def test_sweep_with_a_profile(tmp_path, capsys):
    out = tmp_path / "sw"
    args = ["se1b", "--seeds", "0", "--trials", "4", "--test-trials", "2", "--jobs", "1"]
    assert main([*args, "--profile", "original", "--out", str(out), "--quiet"]) == 0
    (point,) = [p for p in out.rglob("config.toml")]
    assert "profile=original" in str(point)
    assert SimulationConfig.from_toml(point).profile == "original"
    assert main([*args, "--profile", "paper", "--set", "profile=original"]) == 2
    assert "the profile is given twice" in capsys.readouterr().err
