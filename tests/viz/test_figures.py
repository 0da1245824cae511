"""The grasp drawings' polygons: a dowel's caps (25 points) and sides (4 points) drawn without
mplot3d's padding, whose uninitialised memory used to scale the axes (now and then to Inf)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm.viz.figures import add_polygons, object_faces  # noqa: E402
from ilgm.world.objects import Cylinder  # noqa: E402


def test_a_dowels_faces_scale_the_axes_to_the_dowel():
    faces = object_faces(Cylinder(center=(0.0, -400.0, 280.0), tilt_deg=45.0))
    assert {len(f) for f in faces} == {4, 25}, "caps and sides: a ragged list"
    pts = np.vstack(faces)
    fig = plt.figure()
    try:
        ax = fig.add_subplot(projection="3d")
        add_polygons(ax, faces, facecolor="b", alpha=0.3)
        assert len(ax.collections) == 2, "one collection per vertex count"
        for col in ax.collections:
            drawn = np.asarray(col._faces)
            assert np.isfinite(drawn).all()
            assert drawn.min() >= pts.min() - 1e-9 and drawn.max() <= pts.max() + 1e-9
        lims = np.array([ax.get_xlim(), ax.get_ylim(), ax.get_zlim()])
        assert np.isfinite(lims).all()
        span = pts.max(axis=0) - pts.min(axis=0)
        assert (lims[:, 1] - lims[:, 0] < 2.0 * span + 1.0).all(), lims
    finally:
        plt.close(fig)
