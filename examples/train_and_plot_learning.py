"""Train SE1b (a power grasp of the sphere) for a few hundred trials and draw its learning
curves and trained layers, as `ilgm summary --plot` does.

    python examples/train_and_plot_learning.py [OUT_FOLDER]
"""

import sys
import tempfile
from pathlib import Path

from ilgm import session
from ilgm.viz.learning import write_learning_figure

out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
run = Path(tempfile.mkdtemp()) / "se1b"
summary = session.train("se1b", run, trials=300, seed=0, progress=False)
print(f"{summary.trials_done} trials, success {summary.success_rate:.1%}")
print(write_learning_figure(run, out / "train_and_plot_learning.png"))
