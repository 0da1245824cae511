"""Read a run's trial log (Parquet, one row a trial) with pyarrow and plot the success rate
of each grasp class over training.

    python examples/read_logs_with_pyarrow.py [OUT_FOLDER]
"""

import sys
import tempfile
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm import session  # noqa: E402

out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
run = Path(tempfile.mkdtemp()) / "se1a"
session.train("se1a", run, trials=400, seed=1, progress=False)
log = session.read_trial_log(run)  # a pyarrow Table
print(log.column_names[:8], "...", log.num_rows, "rows")
success = np.asarray(log.column("success").to_pylist(), dtype=float)
classes = np.asarray(log.column("grasp_class").to_pylist())
fig, ax = plt.subplots(figsize=(7, 4))
blocks = np.array_split(np.arange(len(success)), 8)
for c in sorted(set(classes) - {"none"}):
    share = [np.mean((classes[b] == c) & (success[b] > 0)) for b in blocks]
    ax.plot([b[-1] + 1 for b in blocks], share, marker="o", label=c)
ax.set_xlabel("trial")
ax.set_ylabel("successful grasps of the class, share of trials")
ax.set_title("SE1a, seed 1: what the log holds, read with pyarrow")
ax.legend()
fig.tight_layout()
fig.savefig(out / "read_logs_with_pyarrow.png", dpi=100)
print(out / "read_logs_with_pyarrow.png")
