"""A small sweep over seeds with intervals: SE1a (`paper` profile) for 3 seeds of 300 trials,
each trained and tested by `ilgm.sweep.run_sweep` (as `ilgm sweep se1a --seeds 0-2`), then
the learning curves and the test success, their mean over seeds with a 95% t-interval. Three
seeds give a wide interval: that is what it says.

    python examples/sweep_seeds_with_intervals.py [OUT_FOLDER]
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.sweep import run_sweep, t_interval  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
sweep = Path(tempfile.mkdtemp()) / "se1a-seeds"
result = run_sweep(
    "se1a", "0-2", {"profile": ["paper"]}, trials=300, test_trials=50, out=sweep, jobs=1,
    progress=False,
)  # fmt: skip
rows = result.table.to_pylist()  # one row a point: its seed, measures, folder
for r in rows:
    print(f"seed {r['seed']}: training {r['train_success']:.2f}, test {r['test_success']:.2f}")

fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2), width_ratios=(1.6, 1))
curves = []
for r in rows:
    s = np.asarray(session.read_trial_log(sweep / r["point"]).column("success"), dtype=float)
    blocks = np.array_split(s, 6)
    curves.append([blk.mean() for blk in blocks])
    a.plot(np.arange(1, 7) * 50, curves[-1], color="grey", alpha=0.6, lw=1)
stats = [t_interval(list(col)) for col in np.array(curves).T]
mean, half = np.array([m for m, _, _ in stats]), np.array([h for _, h, _ in stats])
x = np.arange(1, 7) * 50
a.plot(x, mean, color="C0", marker="o", label="mean over the 3 seeds")
a.fill_between(x, mean - half, mean + half, color="C0", alpha=0.2, label="95% t-interval")
a.plot([], [], color="grey", label="each seed")
a.set_xlabel("trial (blocks of 50)")
a.set_ylabel("training success in the block")
a.set_ylim(bottom=0)
a.legend(fontsize=8)
a.set_title("learning, seeds 0-2", fontsize=9)
test = [r["test_success"] for r in rows]
m, h, n = t_interval(test)
b.scatter([r["seed"] for r in rows], test, color="grey", zorder=3, label="each seed")
b.axhline(m, color="C0", label=f"mean {m:.2f}")
b.axhspan(m - h, m + h, color="C0", alpha=0.2, label=f"95% t-interval +-{h:.2f} (n = {n})")
b.set_xticks([r["seed"] for r in rows])
b.set_xlabel("seed")
b.set_ylabel("test success (50 trials after training)")
b.set_ylim(0, 1)
b.legend(fontsize=8)
b.set_title("the trained models' test", fontsize=9)
fig.suptitle("SE1a, `paper` profile, a sweep of 3 seeds x 300 trials (ilgm.sweep)", fontsize=10)
fig.tight_layout()
fig.savefig(out / "sweep_seeds_with_intervals.png", dpi=100)
print(out / "sweep_seeds_with_intervals.png")
