"""SE4, where the learned plans fail (issue 14): each variant trained with the paper's budget
(3 seeds), then tested in testing mode at the 100 training nodes and at the 100 untrained
locations (K trials each). Beside the shift survival (studies/se4_shift), this tells a
learner that does not find what works at the nodes (low success there) from plans that do not
carry to the locations between them (success at the nodes, not between). Run from the
repository root:

    python studies/se4_learner/se4_nodes.py           # writes se4_nodes.json beside it
    python studies/se4_learner/se4_nodes.py learner   # se4_nodes_learner.json
"""

import json
import pathlib
import sys
import tempfile
import time

import numpy as np

from ilgm import session
from ilgm.experiments.conditions import training_conditions
from ilgm.reproduce.ceiling import ceiling_conditions
from ilgm.session.loop import TestLoop

VARIANTS = {
    "paper": {"profile": "paper"},
    "paper + costModel=simulator": {"profile": "paper", "costModel": "simulator"},
    "paper + costModel=simulator, MAXREACH=1": {
        "profile": "paper",
        "costModel": "simulator",
        "MAXREACH": "1",
    },
    "paper + costModel=simulator, Randomness=0.5": {
        "profile": "paper",
        "costModel": "simulator",
        "Randomness": "0.5",
    },
    "paper + costModel=simulator, MAXBABBLE=30000": {
        "profile": "paper",
        "costModel": "simulator",
        "MAXBABBLE": "30000",
    },
    "original": {"profile": "original"},
}
# The simulator's learner (switches e-h, j of the `original` profile) on the paper profile's
# mechanics with the simulator's cost: does the learner's side move SE4 where grasps carry?
SIM = {"profile": "paper", "costModel": "simulator"}
LEARNER_VARIANTS = {
    "paper + costModel=simulator, hpLearning=alone": {**SIM, "hpLearning": "alone"},
    "paper + costModel=simulator, contactRepeats=30": {**SIM, "contactRepeats": "30"},
    "paper + costModel=simulator, se4Coding=nearest": {**SIM, "se4Coding": "nearest"},
    "paper + costModel=simulator, the simulator's learner": {
        **SIM,
        "hpLearning": "alone",
        "contactRepeats": "30",
        "testChoice": "fires",
        "se4Coding": "nearest",
        "viaMiss": "abort",
    },
}
SEEDS = (0, 1, 2)
K = 5
HERE = pathlib.Path(__file__).parent


def tested(run, conds, seed: int) -> np.ndarray:
    loop = TestLoop(run.config, run.learner, [(-1, c) for c in conds], K * len(conds), seed)
    ok = np.zeros(len(conds))
    for _ in range(loop.total):
        i = loop.trial % len(conds)
        ok[i] += loop.step().evaluation.success
    return ok


if __name__ == "__main__":
    learner = len(sys.argv) > 1 and sys.argv[1] == "learner"
    variants = LEARNER_VARIANTS if learner else VARIANTS
    target = HERE / ("se4_nodes_learner.json" if learner else "se4_nodes.json")
    out: dict = {"K": K, "variants": {}}
    tmp = tempfile.mkdtemp(prefix="se4n-")
    t_all = time.time()
    for v, (name, ov) in enumerate(variants.items()):
        rows = []
        for seed in SEEDS:
            d = f"{tmp}/{v}-{seed}"
            t0 = time.time()
            session.train("se4", d, seed=seed, overrides=ov, progress=False, force=True)
            run = session.load_run(d)
            nodes = tested(run, training_conditions(run.config), 1000 + seed)
            between = tested(run, ceiling_conditions(run.config), 2000 + seed)
            rows.append(
                {
                    "seed": seed,
                    "at_nodes": float(nodes.sum() / (K * len(nodes))),
                    "untrained": float(between.sum() / (K * len(between))),
                    "nodes_with_success": int((nodes > 0).sum()),
                    "untrained_with_success": int((between > 0).sum()),
                    "s": time.time() - t0,
                }
            )
            print(name, rows[-1], flush=True)
        out["variants"][name] = {"overrides": ov, "runs": rows}
        target.write_text(json.dumps(out, indent=1) + "\n")
    out["wall_s"] = time.time() - t_all
    target.write_text(json.dumps(out, indent=1) + "\n")
