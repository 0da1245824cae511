"""`reproduce --only` into an existing reproduction adds to it: the other experiments'
measurements, run folders and figures stay; with other settings it refuses, deleting nothing."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from ilgm.cli import main


def _claims(out: Path) -> dict[str, dict]:
    return {r["id"]: r for r in json.loads((out / "measurements.json").read_text())}


@pytest.mark.slow
def test_only_adds_to_an_existing_reproduction(tiny_reproduction: Path, tmp_path: Path):
    out = tmp_path / "r"
    shutil.copytree(tiny_reproduction, out)
    before = _claims(out)
    figures = sorted(p.name for p in (out / "figures").iterdir())
    assert main(["reproduce", "--tiny", "--out", str(out), "--only", "se4", "--jobs", "1"]) == 0
    after = _claims(out)
    assert set(after) == set(before), "every claim of the earlier reproduction is still there"
    for rid, rec in before.items():
        if not rid.startswith("se4."):
            assert after[rid]["measured"] == rec["measured"], rid
    assert sorted(p.name for p in (out / "figures").iterdir()) == figures
    meta = json.loads((out / "run.json").read_text())
    assert "se1a_front-seed0" in meta["kept_from_earlier"]
    assert "se4-seed0" not in meta["kept_from_earlier"]
    assert (out / "runs" / "se1a_front-seed0" / "weights.npz").is_file()
    text = (out / "report.html").read_text()
    assert "SE1a" in text and "SE4" in text


@pytest.mark.slow
def test_only_with_other_settings_refuses(tiny_reproduction: Path, tmp_path: Path, capsys):
    out = tmp_path / "r"
    shutil.copytree(tiny_reproduction, out)
    report = (out / "report.html").read_text()
    argv = ["reproduce", "--tiny", "--out", str(out), "--only", "se4", "--seeds", "2"]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "seeds [0]" in err and "another --out" in err
    assert (out / "report.html").read_text() == report  # nothing replaced
    assert len(list((out / "figures").iterdir())) > 10


def test_run_folder_config_runs(tiny_reproduction: Path, tmp_path: Path, capsys):
    run = tiny_reproduction / "runs" / "se1b_sphere-seed0"
    for target in (run / "config.toml", run):
        out = tmp_path / target.name
        assert main(["run", str(target), "--trials", "10", "--out", str(out), "--quiet"]) == 0
        assert (out / "weights.npz").is_file()
