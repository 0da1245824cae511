"""`ilgm summary RUN --plot`: the learning figure is written, and its moving mean is right."""

from __future__ import annotations

import numpy as np
from PIL import Image

from ilgm.cli import main
from ilgm.viz.learning import moving_mean


def test_moving_mean():
    x = np.array([1.0, 0.0, 1.0, 1.0])
    np.testing.assert_allclose(moving_mean(x, 2), [1.0, 0.5, 0.5, 1.0])


def test_summary_plot(tiny_run, tmp_path, capsys):
    out = tmp_path / "learning.png"
    assert main(["summary", str(tiny_run), "--plot", str(out)]) == 0
    assert f"wrote {out}" in capsys.readouterr().out
    with Image.open(out) as im:
        assert im.width > 1500 and im.height > 700
        # not a blank canvas: the curves and maps leave many colours
        assert len(im.convert("RGB").getcolors(1 << 20) or []) > 200
