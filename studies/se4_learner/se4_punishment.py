"""SE4, the `original` profile's learner below its own data (issue 14): its learned success at
the untrained locations (0.015) is a tenth of what a memoriser of its training data reaches
(0.18, se4_memoriser.py). Each variant: the `original` profile with the punishment of a failed
attempt (negReinforcement, rs_neg; the paper's SE4 table: -0.1, which the simulator applied 30
times to an attempt that touched, contactRepeats) or the share of random training plans
(Randomness; the table: 1) changed, trained with the paper's budget (3 seeds) and tested at the
100 untrained locations (5 trials each). Run from the repository root:

    python studies/se4_learner/se4_punishment.py   # writes se4_punishment.json beside it
"""

import json
import pathlib
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from se4_nodes import K, tested  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.reproduce.ceiling import ceiling_conditions  # noqa: E402

VARIANTS = {
    "original": {},
    "negReinforcement=-0.03": {"negReinforcement": "-0.03"},
    "negReinforcement=-0.01": {"negReinforcement": "-0.01"},
    "negReinforcement=-0.001": {"negReinforcement": "-0.001"},
    "Randomness=0.8": {"Randomness": "0.8"},
    "negReinforcement=-0.01, Randomness=0.8": {"negReinforcement": "-0.01", "Randomness": "0.8"},
}
SEEDS = (0, 1, 2)
HERE = pathlib.Path(__file__).parent

if __name__ == "__main__":
    out: dict = {"K": K, "variants": {}}
    t_all = time.time()
    for name, ov in VARIANTS.items():
        overrides = {"profile": "original", **ov}
        rows = []
        for seed in SEEDS:
            d = tempfile.mkdtemp(prefix="se4p-")
            session.train("se4", d, seed=seed, overrides=overrides, progress=False, force=True)
            run = session.load_run(d)
            between = tested(run, ceiling_conditions(run.config), 2000 + seed)
            rows.append({"seed": seed, "untrained": float(between.sum() / (K * len(between)))})
        print(name, [r["untrained"] for r in rows], flush=True)
        out["variants"][name] = {"overrides": overrides, "runs": rows}
        (HERE / "se4_punishment.json").write_text(json.dumps(out, indent=1) + "\n")
    out["wall_s"] = time.time() - t_all
    (HERE / "se4_punishment.json").write_text(json.dumps(out, indent=1) + "\n")
