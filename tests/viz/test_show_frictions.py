"""Issue 24's newcomer frictions of the renderings (a, b, g, h): the still's caption and
legend whole whatever the views; the animation wide enough to read, with a progress bar; the
page's wrist path in its phases' colours, in the path and the legend; the report's captions;
Fig. 13's maps in colour at a small budget."""

from __future__ import annotations

import numpy as np
import pytest
from PIL import Image

from browser_helpers import ARGS, browser_or_skip, executable
from ilgm.cli import main


def _edges_blank(png) -> list[str]:
    """Which of the image's borders (3 px) hold anything but the white background."""
    with Image.open(png) as im:
        a = np.asarray(im.convert("L"), dtype=int)
    bands = {"left": a[:, :3], "right": a[:, -3:], "top": a[:3, :], "bottom": a[-3:, :]}
    return [k for k, b in bands.items() if b.min() < 250]


@pytest.mark.parametrize("views", ["grip", "front,grip", "front,side,top,grip"])
def test_still_caption_and_legend_whole(tiny_run, tmp_path, views):
    # a: a caption or a legend cut at the figure's sides leaves its letters on the border
    png = tmp_path / "still.png"
    assert main(["show", str(tiny_run), "--views", views, "--png", str(png)]) == 0
    assert _edges_blank(png) == [], f"--views {views}: text cut at the figure's border"


@pytest.mark.slow
def test_animation_readable_with_progress(tiny_run, tmp_path, capsys):
    # b: at least 960 px wide, the titles at least 12 px tall, a bar over the frames
    gif = tmp_path / "a.gif"
    rc = main(["show", str(tiny_run), "--animate", str(gif), "--duration", "1", "--fps", "4"])
    assert rc == 0
    with Image.open(gif) as im:
        assert im.width >= 960, im.size
    err = capsys.readouterr().err
    assert "frames" in err and "100%" in err, err[-500:]
    import inspect

    from ilgm.viz.show import ANIMATION_PT, write_animation

    dpi = inspect.signature(write_animation).parameters["dpi"].default
    assert ANIMATION_PT * dpi / 72 >= 12


def test_page_path_colours_and_legend(tiny_run, tmp_path):
    # g: no "Invalid color specifier" in the console; the legend shows each phase's colour
    sync_playwright = browser_or_skip()
    from ilgm.viz.show import PHASES

    html = tmp_path / "page.html"
    assert main(["show", str(tiny_run), "--html", str(html)]) == 0
    messages: list[str] = []
    legend_js = (
        "() => Array.from(document.querySelectorAll('#ilgm-show .legend .traces'))"
        ".map(t => [t.textContent, Array.from(t.querySelectorAll('path.js-line'))"
        ".map(p => p.style.stroke)])"
    )
    with sync_playwright() as pw:
        ctx = pw.chromium.launch_persistent_context(
            str(tmp_path / "profile"), executable_path=executable(), headless=True, args=ARGS
        )
        try:
            page = ctx.new_page()
            page.on("console", lambda m: messages.append(m.text))
            page.goto(html.resolve().as_uri(), wait_until="load")
            page.wait_for_selector("#ilgm-show .gl-container canvas", timeout=30_000)
            page.wait_for_timeout(300)
            legend = page.evaluate(legend_js)
        finally:
            ctx.close()
    bad = [m for m in messages if "Invalid color" in m]
    assert not bad, bad
    paths = {name: strokes for name, strokes in legend if name.startswith("wrist path")}
    for label, colour in PHASES.values():
        h = colour.lstrip("#")
        rgb = "rgb({}, {}, {})".format(*(int(h[i : i + 2], 16) for i in (0, 2, 4)))
        entry = f"wrist path: {label}"
        assert entry in paths, (entry, list(paths))
        assert paths[entry] and all(s == rgb for s in paths[entry]), (entry, paths[entry])


def test_panels_sentence_only_under_rendered_grasps(tiny_run, tmp_path):
    # h: "each rendered grasp's panel names its seed ..." only under figures of grasps
    from ilgm.reproduce.base import Figure
    from ilgm.reproduce.report import write_report
    from ilgm.reproduce.specs import QUICK
    from ilgm.session.replay import replay
    from ilgm.viz.figures import GraspItem, write_grasp_figure, write_orientation_curves

    (fig_dir := tmp_path / "figures").mkdir()
    it = replay(tiny_run, best=1)[0]
    ev = it.evaluation
    item = GraspItem(ev.trial, it.condition.scene, "a grasp", contacts=tuple(ev.contacts))
    write_grasp_figure(fig_dir / "fig4a.png", [item], suptitle="grasps")
    t = np.linspace(0, 1, 5)
    panel = {"title": "curves", "curves": np.zeros((1, 5)), "outcomes": ["stable"]}
    write_orientation_curves(fig_dir / "fig8.png", [[panel]], suptitle="curves", t=t)
    figures = [
        Figure("fig4a", "X", "Fig. 4a", "figures/fig4a.png", "", "grasps"),
        Figure("fig8", "X", "Fig. 8", "figures/fig8.png", "", "curves"),
    ]
    report = write_report(
        tmp_path / "report.html",
        records=[],
        figures=figures,
        meta={"seeds": [0]},
        experiments=[],
        budget=QUICK,
    )
    text = report.read_text(encoding="utf-8")
    sentence = "each rendered grasp's panel names its seed"
    assert text.count(sentence) == 1, text.count(sentence)
    at4, at8 = text.index("id='fig4a'"), text.index("id='fig8'")
    assert at4 < text.index(sentence) < at8 or at8 < at4 < text.index(sentence)


def test_digits_singular_and_plural():
    from ilgm.reproduce.se1b import _digits

    assert _digits(1) == "1 digit" and _digits(2) == "2 digits" and _digits(0) == "0 digits"


def test_location_maps_not_white(tmp_path, monkeypatch):
    # h: a map departing from uniform by 0.1% beside one departing by 10% (a quick run's
    # corners and middle) is still drawn in colour, not white
    from matplotlib.collections import QuadMesh

    import ilgm.viz.figures as figures

    kept = []
    monkeypatch.setattr(figures, "save_figure", lambda fig, path, **kw: kept.append(fig) or path)
    n_az, n_el = 8, 6
    az, el = np.linspace(-180, 180, n_az, endpoint=False), np.linspace(-90, 90, n_el)
    maps = {}
    for k, (p, m) in enumerate([(p, m) for p in (-10, 10) for m in (-10, 10)]):
        bump = np.ones((n_az, n_el))
        bump[k, 1] = 1.1 if k == 0 else 1.001
        maps[(p, m)] = bump / bump.sum()
    figures.write_location_maps(
        tmp_path / "f13.png", maps, az, el, train_nodes=list(maps), suptitle="probe"
    )
    (fig,) = kept
    meshes = [c for ax in fig.axes for c in ax.collections if isinstance(c, QuadMesh)]
    assert len(meshes) >= len(maps)
    for mesh in meshes:
        rgba = mesh.to_rgba(mesh.get_array())
        departure = float(np.max(1.0 - rgba[..., :3].min(axis=-1)))
        assert departure > 0.3, "a map drawn nearly white"
