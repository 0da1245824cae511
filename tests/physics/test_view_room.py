"""Issue 24 j: `ilgm view` draws in a light room with a floor grid, the camera across the grip
(as `ilgm show`'s grip panel), so that the grasping hand is seen, not hidden behind the
object; its matplotlib fallback leads with the grip view too."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from ilgm import session
from ilgm.config import load_config


@pytest.fixture(scope="module")
def grasp_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("view") / "se1b"
    session.train(load_config("se1b", {"MAXBABBLE": 200, "seed": 1}), out, progress=False)
    log = session.load_run(out).log.to_pylist()
    trial = max(log, key=lambda r: (r["success"], r["n_contacts"] or 0))["trial"]
    return out, int(trial)


def test_view_png_light_room_with_floor_grid(grasp_run, tmp_path):
    from ilgm.physics.view import view

    run, trial = grasp_run
    png = tmp_path / "v.png"
    lines = view(run, trial=trial, png=png)
    if "MuJoCo offscreen" not in lines[-1]:
        pytest.skip(f"no MuJoCo rendering here: {lines[0]}")
    a = np.asarray(Image.open(png).convert("L"), dtype=float)
    h, w = a.shape
    corners = [a[:20, :20], a[:20, -20:]]
    assert min(c.mean() for c in corners) > 180, "a dark background"
    # the floor's grid: lines across the picture's lower band, darker than the floor
    band = a[int(0.85 * h) :, :]
    assert band.mean() > 150 and (band < band.mean() - 25).mean() > 0.005, "no floor grid"


def test_view_camera_sees_the_contacts(grasp_run, tmp_path, monkeypatch):
    # The camera `view` renders from (caught at the renderer): a ray from it to each contact
    # meets the hand or the contact's face, not the object's far side first.
    import mujoco

    from ilgm.physics.units import to_m
    from ilgm.physics.view import view
    from ilgm.session.replay import execute_row, select_trials

    seen = []

    class Spy(mujoco.Renderer):
        def update_scene(self, data, *a, **k):
            seen.append(data)
            return super().update_scene(data, *a, **k)

    monkeypatch.setattr(mujoco, "Renderer", Spy)
    run_dir, trial = grasp_run
    lines = view(run_dir, trial=trial, png=tmp_path / "v.png")
    if not seen:
        pytest.skip(f"no MuJoCo rendering here: {lines[0]}")
    d = seen[0]
    m = d.model
    eye = np.array(d.cam_xpos[m.camera("view").id])
    run = session.load_run(run_dir)
    _, (row,) = select_trials(run, trial=trial)
    ev, _ = execute_row(run, row)
    assert ev.contacts, "the chosen trial touches the object"
    obj = {i for i in range(m.ngeom) if "object" in m.geom(i).name}
    hidden = 0
    for c in ev.contacts:
        vec = to_m(np.asarray(c.point, dtype=float)) - eye
        gid = np.array([-1], dtype=np.int32)
        frac = mujoco.mj_ray(m, d, eye, vec, None, 1, -1, gid)
        if gid[0] in obj and frac < 0.97:  # the object's near side: the contact behind it
            hidden += 1
    assert hidden == 0, f"{hidden} of {len(ev.contacts)} contacts behind the object"


def test_view_fallback_leads_with_the_grip(grasp_run, tmp_path, monkeypatch):
    import ilgm.physics.view as pv
    import ilgm.viz.show as show

    run, trial = grasp_run
    asked = []

    def no_gl(*a, **k):
        raise RuntimeError("no headless OpenGL (test)")

    monkeypatch.setattr(pv, "render_png", no_gl)
    real = show.write_still
    monkeypatch.setattr(
        show, "write_still", lambda items, png, **k: asked.append(k) or real(items, png, **k)
    )
    lines = pv.view(run, trial=trial, png=tmp_path / "f.png")
    assert "matplotlib rendering instead" in lines[0]
    assert asked and list(asked[0].get("views", ["front"]))[0] == "grip", asked
