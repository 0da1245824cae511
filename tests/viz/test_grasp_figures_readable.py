"""Issue 30, friction 6: the 3-D renderings (Figs. 4, 12) readable at the size they are shown:
8-point ticks set off their marks (the minus signs were hidden under them), the vertical
axis's label upright from any camera (it was mirrored from some), and the dodecahedron named
under a rendering of the paper's sphere."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pytest

from ilgm.config import load_config
from ilgm.experiments.conditions import training_conditions
from ilgm.viz import grasp_figures as gf


@pytest.fixture(scope="module")
def scene():
    return training_conditions(load_config("se1b", {"objectType": "sphere"}))[0].scene


@pytest.mark.parametrize("elev, azim", [(12, -78), (12, 10), (-13, -88), (47, -91)])
def test_axes_readable_from_any_camera(scene, elev, azim):
    fig = plt.figure()
    try:
        ax = fig.add_subplot(projection="3d")
        gf._frame(ax, scene, 200.0)
        ax.view_init(elev=elev, azim=azim)
        fig.canvas.draw()
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            tick = axis.get_major_ticks()[0]
            assert tick.label1.get_fontsize() >= 8
            assert tick.get_pad() > 0  # off the tick mark: a minus sign stays visible
            assert axis.label.get_fontsize() >= 8
        assert not ax.zaxis.get_rotate_label("y up (su)") and ax.zaxis.label.get_rotation() == 90
        labels = [t.get_text() for t in ax.zaxis.get_ticklabels() if t.get_text()]
        assert any(t.startswith(("-", "\u2212")) for t in labels), labels  # y up: below 0
    finally:
        plt.close(fig)


def test_the_sphere_named_a_dodecahedron(scene):
    fig = plt.figure(figsize=(12.6, 10))
    try:
        gf.grasp_legend(fig, sphere=True)
        title = fig.legends[0].get_title().get_text()
        assert "dodecahedron" in title and fig.legends[0].get_title().get_fontsize() >= 8
    finally:
        plt.close(fig)
    items = [gf.GraspItem(None, scene, "t")]
    assert gf._has_sphere(items)
