"""SE4, learner-side variants (paper profile), issue 14: test success at the 100 untrained
locations (5 test trials each, testing mode), the locations with a success, and the grid
nodes the training visited; 3 seeds a variant. Run from the repository root:

    python studies/se4_learner/se4_learner.py   # writes se4_learner.json beside it
"""

import glob
import json
import pathlib
import tempfile
import time

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from ilgm import session
from ilgm.reproduce.ceiling import ceiling_conditions
from ilgm.session.loop import TestLoop

VARIANTS = {
    "paper (base)": {},
    "MAXREACH=1 (new location every reach)": {"MAXREACH": "1"},
    "MAXBABBLE=30000": {"MAXBABBLE": "30000"},
    "MAXBABBLE=100000": {"MAXBABBLE": "100000"},
    "negReinforcement=-0.03": {"negReinforcement": "-0.03"},
    "negReinforcement=-0.3": {"negReinforcement": "-0.3"},
    "eta=2": {"eta": "2"},
    "Randomness=0.5": {"Randomness": "0.5"},
    "testChoice=fires": {"testChoice": "fires"},
    "hpLearning=alone": {"hpLearning": "alone"},
    "contactRepeats=30": {"contactRepeats": "30"},
}
SEEDS = (0, 1, 2)
K = 5
out = {}
TMP = tempfile.mkdtemp(prefix="se4v-")
HERE = pathlib.Path(__file__).parent
for name, ov in VARIANTS.items():
    rows = []
    for seed in SEEDS:
        d = f"{TMP}/{list(VARIANTS).index(name)}-{seed}"
        t0 = time.time()
        session.train("se4", d, seed=seed, overrides=ov or None, progress=False, force=True)
        run = session.load_run(d)
        conds = ceiling_conditions(run.config)
        loop = TestLoop(
            run.config, run.learner, [(-1, c) for c in conds], K * len(conds), 1000 + seed
        )
        ok = np.zeros(len(conds))
        for _ in range(loop.total):
            i = loop.trial % len(conds)
            ok[i] += loop.step().evaluation.success
        t = pa.concat_tables([pq.read_table(f) for f in sorted(glob.glob(d + "/log/*.parquet"))])
        nodes = len(np.unique(t["condition_index"].to_numpy()))
        rows.append(
            {
                "seed": seed,
                "success": float(ok.sum() / loop.total),
                "locations": int((ok > 0).sum()),
                "nodes_visited": nodes,
                "train_success": float(np.mean(t["success"].to_numpy())),
                "s": time.time() - t0,
            }
        )
        print(name, rows[-1], flush=True)
    out[name] = rows
    (HERE / "se4_learner.json").write_text(json.dumps(out, indent=1))
