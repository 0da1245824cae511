"""Render a learned grasp and its MuJoCo verdict: SE1b for a few hundred trials under the
`mujoco` profile (success is the grasp held and lifted in MuJoCo), the best trial rendered
by MuJoCo's offscreen renderer, and the trial log's physics columns over training: held,
lifted, and the six-direction test (`grip`, `directions_held`). Needs `pip install
ilgm[physics]`.

    python examples/render_grasp_in_mujoco.py [OUT_FOLDER]
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.physics.view import mujoco_panels  # noqa: E402
from ilgm.session.replay import replay  # noqa: E402
from ilgm.viz.show import physics_verdict  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
run = Path(tempfile.mkdtemp()) / "se1b"
session.train("se1b", run, trials=300, seed=0, overrides={"profile": "mujoco"}, progress=False)
log = session.read_trial_log(run)
(best,) = replay(run, best=1)  # the least slip in the hand among the successes
verdict = physics_verdict(best.evaluation.physics)
print(f"training trial {best.trial}: {verdict}")
try:
    (title, image) = mujoco_panels([best])[0]
except RuntimeError as e:  # no headless OpenGL here: say so in the panel
    title, image = f"not rendered: {e}", np.ones((96, 128, 3))

fig, (a, b, c) = plt.subplots(1, 3, figsize=(15, 4.6), width_ratios=(1.3, 1, 1))
fig.subplots_adjust(wspace=0.3)
a.imshow(image)
a.set_axis_off()
a.set_title(f"training trial {best.trial}, {title}", fontsize=8)
col = {k: np.asarray(log.column(k).to_pylist(), dtype=object) for k in log.column_names}
blocks = np.array_split(np.arange(log.num_rows), 6)
ends = [blk[-1] + 1 for blk in blocks]
for name, label, style in (
    ("held", "held under gravity", dict(lw=5, alpha=0.4)),  # under "lifted" where they agree
    ("lifted", "held and lifted (the success)", dict(marker="o")),
    ("grip", "grip: held pulled along all six directions", dict(marker="s", ls="--")),
):
    share = [np.mean(col[name][blk] == True) for blk in blocks]  # noqa: E712 (None: not judged)
    b.plot(ends, share, label=label, **style)
b.set_xlabel("trial")
b.set_ylabel("share of the trials in the block")
b.set_title("the trial log's MuJoCo columns over training", fontsize=9)
b.legend(fontsize=8)
held = [int(d) for d in col["directions_held"] if d is not None]
c.hist(held, bins=np.arange(8) - 0.5, rwidth=0.8)
c.set_xticks(range(7))
c.set_xlabel("directions_held: of +-x, +-y, +-z, the pulls the grasp held")
c.set_ylabel("trials")
c.set_title(f"the six-direction test, the {len(held)} trials tested", fontsize=9)
fig.suptitle(f"SE1b under `mujoco`, seed 0, 300 trials; the best: {verdict}", fontsize=9)
fig.savefig(out / "render_grasp_in_mujoco.png", dpi=100, bbox_inches="tight")
print(out / "render_grasp_in_mujoco.png")
