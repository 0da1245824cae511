"""`ilgm show` on a tiny run: the re-executed trial is the logged one; the still, the GIF and
the page are written; the page opens in headless Chromium with its 3D scene, and its slider
moves the hand."""

from __future__ import annotations

import pytest
from PIL import Image

from browser_helpers import ARGS, browser_or_skip, executable
from ilgm.analysis.grasp_class import grasp_label
from ilgm.cli import main
from ilgm.session.replay import best_rows, replay
from ilgm.viz.html3d import HAND


def test_replay_is_the_logged_trial(tiny_run):
    best = replay(tiny_run, best=3)
    assert best and best[0].row["success"], "the tiny run has a success to show"
    failed = replay(tiny_run, trial=5)
    for item in [*best, *failed]:
        assert item.matches_log, item.where
        assert item.evaluation.success == item.row["success"]
    plans = {(b.row["v"], b.row["h_azimuth"], b.row["h_elevation"], b.row["r_bank"]) for b in best}
    assert len(plans) == len(best), "--best K shows distinct plans"


def test_best_rows_order():
    rows = [
        {"trial": 0, "success": False, "E_min": 0.1, "rs": -0.1, "condition": "o", "v": 0},
        {"trial": 1, "success": True, "E_min": 0.6, "rs": 1.0, "condition": "o", "v": 1},
        {"trial": 2, "success": True, "E_min": 0.4, "rs": 1.1, "condition": "o", "v": 2},
        {"trial": 3, "success": True, "E_min": 0.4, "rs": 1.1, "condition": "o", "v": 2},
    ]
    for r in rows:
        r.update(h_azimuth=0, h_elevation=0, h_radius=0, r_bank=0, r_pitch=0, r_heading=0)
    assert [r["trial"] for r in best_rows(rows, 3)] == [2, 1, 0]


def test_grasp_labels():
    assert grasp_label("power", ["palm", "index_distal"]) == "palm + index (power)"
    assert grasp_label("precision", ["thumb_distal", "index_distal"]) == (
        "thumb-index pinch (precision)"
    )
    assert "lateral pinch" in grasp_label("lateral pinch", ["thumb_distal", "index_distal"])
    assert grasp_label("precision", ["index_distal", "middle_distal", "thumb_distal"]) == (
        "thumb + index + middle (3-digit precision)"
    )
    assert grasp_label("none", []).startswith("no stable grasp")


def test_show_writes_png_gif_html(tiny_run, tmp_path, capsys):
    png, gif, html = tmp_path / "s.png", tmp_path / "s.gif", tmp_path / "s.html"
    argv = ["show", str(tiny_run), "--best", "2", "--png", str(png), "--animate", str(gif)]
    rc = main([*argv, "--duration", "1", "--fps", "5", "--html", str(html)])
    assert rc == 0
    text = capsys.readouterr().out
    assert "E_min" in text and "training trial" in text
    with Image.open(png) as im:
        assert im.width > 1000 and im.height > 600  # four views, two rows
    with Image.open(gif) as im:
        assert im.n_frames >= 5  # a second at 5 frames a second, then the held grasp
    assert html.stat().st_size > 1_000_000  # plotly.js inlined: no network needed
    assert "cdn.plot.ly" not in html.read_text(encoding="utf-8")[:5000]


def test_show_mp4_without_ffmpeg_says_so(tiny_run, tmp_path, capsys):
    from matplotlib import animation

    if animation.writers.is_available("ffmpeg"):
        pytest.skip("ffmpeg is installed here: the MP4 would be written")
    rc = main(["show", str(tiny_run), "--animate", str(tmp_path / "a.mp4")])
    assert rc == 2
    assert "ffmpeg" in capsys.readouterr().err


def test_show_bad_trial_is_one_line(tiny_run, capsys):
    assert main(["show", str(tiny_run), "--trial", "99999"]) == 2
    err = capsys.readouterr().err
    assert "no trial 99999" in err and "Traceback" not in err


@pytest.mark.slow
def test_html_in_chromium(tiny_run, tmp_path):
    sync_playwright = browser_or_skip()
    html = tmp_path / "page.html"
    assert main(["show", str(tiny_run), "--html", str(html)]) == 0
    errors: list[str] = []
    requests: list[str] = []
    read_hand = (
        "() => { const gd = document.getElementById('ilgm-show');"
        f" const h = gd.data.find(d => d.name === '{HAND}');"
        " return {x: h.x.filter(v => v !== null), active: gd._fullLayout.sliders[0].active,"
        " steps: gd._fullLayout.sliders[0].steps.length}; }"
    )
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=executable(), headless=True, args=ARGS
        )
        try:
            page = ctx.new_page()
            page.set_viewport_size({"width": 1200, "height": 900})
            page.on("console", lambda m: errors.append(m.text) if m.type == "error" else None)
            page.on("pageerror", lambda e: errors.append(str(e)))
            page.on("request", lambda r: requests.append(r.url))
            page.goto(html.resolve().as_uri(), wait_until="load")
            page.wait_for_selector("#ilgm-show .gl-container canvas", timeout=30_000)
            scene = page.evaluate(
                "() => { const c = document.querySelector('#ilgm-show .gl-container canvas');"
                " const gd = document.getElementById('ilgm-show');"
                " return {w: c.width, h: c.height, webgl: !!gd._fullLayout.scene._scene.glplot,"
                " names: gd.data.map(d => d.name)}; }"
            )
            before = page.evaluate(read_hand)
            rail = page.query_selector("#ilgm-show .slider-rail-rect").bounding_box()
            page.mouse.click(rail["x"] + 0.25 * rail["width"], rail["y"] + rail["height"] / 2)
            page.wait_for_function(
                "() => document.getElementById('ilgm-show')._fullLayout.sliders[0].active < "
                f"{before['active']}",
                timeout=10_000,
            )
            page.wait_for_timeout(300)
            after = page.evaluate(read_hand)
            page.screenshot(path=str(tmp_path / "page.png"))
        finally:
            ctx.close()
    assert scene["w"] > 300 and scene["h"] > 300 and scene["webgl"], scene
    assert HAND in scene["names"] and "object" in scene["names"]
    assert len(before["x"]) > 10  # the hand's segments are drawn
    assert before["active"] == before["steps"] - 1  # it opens on the grasp
    assert after["active"] < before["active"]
    assert after["x"] != before["x"], "the slider moves the hand"
    assert not errors, errors
    assert all(u.startswith("file:") for u in requests), [u for u in requests if "file:" not in u]


def test_frame_indices():
    from ilgm.viz.show import frame_indices

    every = frame_indices(65, 10, None)
    assert list(every[:65]) == list(range(65)) and set(every[65:]) == {64}  # then held 1 s
    assert len(every) == 65 + 10
    short = frame_indices(65, 10, 2.0)
    assert len(short) == 20 + 10 and short[0] == 0 and short[19] == 64


def test_show_bad_view_is_one_line(tiny_run, capsys):
    assert main(["show", str(tiny_run), "--views", "front,back"]) == 2
    assert "--views: back" in capsys.readouterr().err
