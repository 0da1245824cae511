"""Compare two profiles on one experiment: SE1a under `paper` (the paper's equations) and
`original` (the 2002 simulator's choices), success over training, same seed.

    python examples/compare_profiles.py [OUT_FOLDER]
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
fig, ax = plt.subplots(figsize=(7, 4))
for profile in ("paper", "original"):
    run = Path(tempfile.mkdtemp()) / profile
    session.train("se1a", run, trials=400, seed=0, overrides={"profile": profile}, progress=False)
    s = np.asarray(session.read_trial_log(run).column("success").to_pylist(), dtype=float)
    window = 50
    ax.plot(np.convolve(s, np.ones(window) / window, mode="valid"), label=f"`{profile}`")
ax.set_xlabel("trial")
ax.set_ylabel("success, running mean of 50 trials")
ax.set_title("SE1a, seed 0: two profiles of the model")
ax.legend()
fig.tight_layout()
fig.savefig(out / "compare_profiles.png", dpi=100)
print(out / "compare_profiles.png")
