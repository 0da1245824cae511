"""Issue 30, friction 2: under a physics success model `ilgm summary` and `ilgm show` give
MuJoCo's verdict (held, lifted, the slip) first and the criterion's E_min only beside it; the
best trials are the least slip in the hand, not the lowest E_min; `ilgm show` draws MuJoCo's
rendering beside the kinematic views (by default under physics, --mujoco / --no-mujoco)."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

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


GREEN = (0, 255, 0)


def _green_columns(png) -> np.ndarray:
    """The image's columns (as fractions of its width) holding pure green pixels."""
    a = np.asarray(Image.open(png).convert("RGB"))
    hit = np.all(a == GREEN, axis=-1)
    return np.flatnonzero(hit.any(axis=0)) / a.shape[1]


@pytest.fixture
def fake_render(monkeypatch):
    """MuJoCo's renderer replaced by a green picture, its calls counted (so that what is
    checked is where the panel goes, whatever OpenGL this machine has)."""
    import ilgm.physics.view as pv

    calls = []

    def render(q, scene, view=None):
        calls.append(view)
        return np.full((96, 128, 3), GREEN, dtype=np.uint8)

    monkeypatch.setattr(pv, "render_array", render)
    return calls


def test_show_draws_mujoco_beside_by_default_under_physics(mujoco_run, tmp_path, fake_render):
    png = tmp_path / "s.png"
    assert main(["show", str(mujoco_run), "--best", "2", "--png", str(png)]) == 0
    assert len(fake_render) == 2  # one MuJoCo panel a trial
    cols = _green_columns(png)
    assert cols.size and cols.min() > 0.75, "MuJoCo's panel is the last column"
    off = tmp_path / "off.png"
    assert main(["show", str(mujoco_run), "--no-mujoco", "--png", str(off)]) == 0
    assert len(fake_render) == 2 and _green_columns(off).size == 0


def test_show_mujoco_asked_on_a_criterion_run(tmp_path, fake_render):
    run = tmp_path / "crit"
    session.train(load_config("se1b", {"MAXBABBLE": 30, "seed": 1}), run, progress=False)
    assert main(["show", str(run), "--png", str(tmp_path / "a.png")]) == 0
    assert not fake_render  # the criterion's run: the kinematic still alone by default
    assert main(["show", str(run), "--mujoco", "--png", str(tmp_path / "b.png")]) == 0
    assert len(fake_render) == 1 and _green_columns(tmp_path / "b.png").size


def test_show_without_opengl_says_so_and_draws_the_still(mujoco_run, tmp_path, monkeypatch, capsys):
    import ilgm.physics.view as pv

    def no_gl(*a, **k):
        raise RuntimeError("no headless OpenGL for MuJoCo's renderer (test)")

    monkeypatch.setattr(pv, "render_array", no_gl)
    png = tmp_path / "s.png"
    assert main(["show", str(mujoco_run), "--png", str(png)]) == 0
    assert "without MuJoCo's panel" in capsys.readouterr().err
    with Image.open(png) as im:
        assert im.width > 600


def test_show_mujoco_panel_rendered(mujoco_run, tmp_path, capsys):
    # the real renderer, where this machine has a headless OpenGL: a wider still, its last
    # column MuJoCo's light room (not blank, not black)
    on, off = tmp_path / "on.png", tmp_path / "off.png"
    assert main(["show", str(mujoco_run), "--png", str(on)]) == 0
    if "without MuJoCo's panel" in capsys.readouterr().err:
        pytest.skip("no headless OpenGL here")
    assert main(["show", str(mujoco_run), "--no-mujoco", "--png", str(off)]) == 0
    with Image.open(on) as a, Image.open(off) as b:
        assert a.width > b.width
        last = np.asarray(a.convert("L"), dtype=float)[:, int(0.8 * a.width) :]
    assert last.std() > 10 and last.mean() > 100
