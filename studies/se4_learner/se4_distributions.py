"""SE4, whether the trained Hand Position layer depends on the location (issue 14): a run of the
`hybrid` profile trained with the paper's budget (3 seeds); at each of the 100 untrained
locations, H's distribution (eq. 7, testing mode's input) and its most probable unit. Reported:
how many different most-probable units there are over the locations, and each location's
total-variation distance from the mean distribution (0: the same everywhere). Run from the
repository root:

    python studies/se4_learner/se4_distributions.py   # se4_distributions.json beside it
"""

import json
import pathlib
import tempfile

import numpy as np

from ilgm import session
from ilgm.reproduce.ceiling import ceiling_conditions

SEEDS = (0, 1, 2)
HERE = pathlib.Path(__file__).parent

if __name__ == "__main__":
    rows = []
    for seed in SEEDS:
        d = tempfile.mkdtemp(prefix="se4d-")
        session.train("se4", d, seed=seed, overrides={"profile": "hybrid"}, progress=False)
        run = session.load_run(d)
        dists = np.array(
            [
                run.learner.hand_position_distribution(c.affordance).flat
                for c in ceiling_conditions(run.config)
            ]
        )
        tv = 0.5 * np.abs(dists - dists.mean(axis=0)).sum(axis=1)
        rows.append(
            {
                "seed": seed,
                "units": int(dists.shape[1]),
                "distinct_most_probable": int(len(set(dists.argmax(axis=1)))),
                "mean_max_probability": float(dists.max(axis=1).mean()),
                "tv_from_mean": {"mean": float(tv.mean()), "max": float(tv.max())},
            }
        )
        print(rows[-1], flush=True)
    (HERE / "se4_distributions.json").write_text(json.dumps({"runs": rows}, indent=1) + "\n")
