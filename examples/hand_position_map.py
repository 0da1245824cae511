"""Train SE1b under the `paper` profile and draw its Hand Position map (the approach
direction, azimuth x elevation, summed over radius) before and after training, as Fig. 3 of
`ilgm reproduce` draws SE1a's.

    python examples/hand_position_map.py [OUT_FOLDER]
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.experiments.conditions import training_conditions  # noqa: E402
from ilgm.viz.figures import plot_hand_position_map, save_figure  # noqa: E402


def hand_position_map(run_dir):
    """The run's Hand Position distribution summed over radius: (prob (n_az, n_el), azimuths,
    elevations, the object's type)."""
    run = session.load_run(run_dir)
    cond = training_conditions(run.config)[0]
    dist = run.learner.hand_position_distribution(cond.affordance)
    az, el = np.asarray(dist.axes[0]), np.asarray(dist.axes[1])
    return dist.probability.sum(axis=2), az, el, run.config.objectType


out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
run = Path(tempfile.mkdtemp()) / "se1b"
# The paper's budget (MAXBABBLE 10000, a few seconds); `until=0` stops, checkpointed, before
# the first trial, so the same run is read untrained, then resumed to the end.
session.train("se1b", run, seed=0, overrides={"profile": "paper"}, progress=False, until=0)
before, az, el, obj = hand_position_map(run)
summary = session.resume(run, progress=False)
after, _, _, _ = hand_position_map(run)
print(f"{summary.trials_done} trials, success {summary.success_rate:.1%}")

norm = Normalize(0.0, float(max(before.max(), after.max())))  # one scale for both maps
fig, axes = plt.subplots(1, 2, figsize=(12, 5.6), layout="constrained")
fig.get_layout_engine().set(rect=(0, 0.09, 1, 0.91))  # room for the caption below
titles = ("before training (trial 0)", f"after training ({summary.trials_done} trials)")
for ax, prob, title in zip(axes, (before, after), titles, strict=True):
    flat = np.ptp(prob) < 1e-12  # no peak to mark on a uniform map
    mesh = plot_hand_position_map(ax, prob, az, el, norm=norm, mark_peak=not flat)
    below = prob[:, el < 0].sum()
    ax.set_title(f"{title}\nmass below the object {below:.2f}, above {1 - below:.2f}")
cb = fig.colorbar(mesh, ax=axes, fraction=0.03, pad=0.02)
cb.set_label("probability of approaching from this direction")
fig.suptitle(f"SE1b (`paper` profile, seed 0, a {obj}): the Hand Position layer's map")
fig.text(
    0.5,
    0.01,
    "Colour: the Hand Position layer's probability of each approach direction (azimuth α, "
    "elevation β), summed over radius; one colour scale for both maps.\nUntrained, every "
    f"direction is equally likely (1/{before.size} each); at β = ±90° every azimuth is the "
    "same direction (straight below or above the object).",
    ha="center",
    va="bottom",
    fontsize=9,
)
print(save_figure(fig, out / "hand_position_map.png", dpi=100))
