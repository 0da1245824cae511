"""`ilgm physics RUN` writes the lift test's table beside the test log; `ilgm view --png`
renders a trial headless. A small SE1b run, tested, is the input."""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq
import pytest

from ilgm import session
from ilgm.cli import main
from ilgm.config import load_config
from ilgm.physics.run import PHYSICS_SCHEMA, physics_path, physics_run
from ilgm.session import run_folder


@pytest.fixture(scope="module")
def tested_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("physics") / "se1b"
    cfg = load_config("se1b", {"MAXBABBLE": 300, "seed": 3})
    session.train(cfg, out, progress=False)
    session.test(out, 24, name="t24")
    return out


def test_physics_writes_a_table_beside_the_test_log(tested_run, capsys):
    assert main(["physics", str(tested_run), "--test", "t24"]) == 0
    printed = capsys.readouterr().out
    path = physics_path(tested_run, "t24")
    assert path.is_file() and str(path) in printed
    table = pq.read_table(path)
    assert table.schema.equals(PHYSICS_SCHEMA)
    rows = table.to_pylist()
    log = session.load_run(tested_run).test_log("t24").to_pylist()
    assert [r["trial"] for r in rows] == [r["trial"] for r in log]
    assert [r["success"] for r in rows] == [r["success"] for r in log]
    for r in rows:
        if r["simulated"]:
            assert r["slip_mm"] is not None and math.isfinite(r["slip_mm"])
            assert r["held"] == (r["slip_mm"] < 5.0)
        else:
            assert r["n_contacts"] == 0 and not r["held"] and r["slip_mm"] is None
    # the table is not taken for a test log
    assert run_folder.test_log_names(tested_run) == ["t24"]


def test_physics_summary_counts_agree_with_the_table(tested_run):
    s = physics_run(tested_run, "t24", limit=10)
    rows = pq.read_table(s.path).to_pylist()
    assert s.trials == len(rows) == 10
    assert sum(s.agreement.values()) == 10
    assert s.held_successes == sum(r["success"] and r["held"] for r in rows)
    assert s.successes == sum(r["success"] for r in rows)


def test_physics_names_a_missing_test_log(tested_run, capsys):
    assert main(["physics", str(tested_run), "--test", "nope"]) == 2
    err = capsys.readouterr().err
    assert "'nope'" in err and "t24" in err


def test_view_png_renders_headless(tested_run, tmp_path, capsys):
    png = tmp_path / "trial.png"
    assert main(["view", str(tested_run), "--test", "t24", "--trial", "0", "--png", str(png)]) == 0
    out = capsys.readouterr().out
    assert png.is_file()
    from PIL import Image

    pixels = np.asarray(Image.open(png).convert("L"), dtype=float)
    assert pixels.std() > 5.0  # a picture, not a blank (a camera never placed renders black)
    # either MuJoCo's offscreen renderer, or the fallback that says why
    assert "MuJoCo offscreen" in out or "no headless OpenGL" in out
