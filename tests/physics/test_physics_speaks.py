"""Issue 30, friction 2: under a physics success model `ilgm summary` and `ilgm show` give
MuJoCo's verdict (held, lifted, the slip) first and the criterion's E_min only beside it; the
best trials are the least slip in the hand, not the lowest E_min."""

from __future__ import annotations

import pytest

pytest.importorskip("mujoco")

from ilgm import session  # noqa: E402
from ilgm.cli import main  # noqa: E402
from ilgm.config import load_config  # noqa: E402
from ilgm.session.replay import best_rows  # noqa: E402


@pytest.fixture(scope="module")
def mujoco_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("speaks") / "se1b"
    cfg = load_config("se1b", {"profile": "mujoco", "MAXBABBLE": 40, "seed": 2})
    session.train(cfg, out, progress=False)
    return out


def test_summary_gives_mujocos_verdict_first(mujoco_run):
    text = str(session.summarize(mujoco_run))
    lines = text.splitlines()
    at = next(i for i, x in enumerate(lines) if x.startswith("physics "))
    assert "held and lifted in MuJoCo" in lines[at], text
    assert lines[at + 1].startswith("success ") and "MuJoCo's verdict" in lines[at + 1]


def test_show_caption_speaks_physics_first(mujoco_run, tmp_path, capsys):
    assert main(["show", str(mujoco_run), "--png", str(tmp_path / "s.png")]) == 0
    out = capsys.readouterr().out
    assert "MuJoCo" in out and "E_min" in out, out
    assert out.index("MuJoCo") < out.index("E_min"), out
    assert "not what judged the success" in out


def test_best_by_slip_not_e_min():
    rows = [
        {"success": True, "E_min": 0.1, "rs": 1.0, "trial": 0, "held": True, "slip_mm": 9.0},
        {"success": True, "E_min": 2.0, "rs": 1.0, "trial": 1, "held": True, "slip_mm": 0.5},
    ]
    for r in rows:
        r.update(condition="c", v=0, h_azimuth=r["trial"], h_elevation=0, h_radius=0)
        r.update(r_bank=None, r_pitch=None, r_heading=None)
    assert best_rows(rows, 1)[0]["trial"] == 1
