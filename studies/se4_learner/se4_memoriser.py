"""SE4, what the paper's 10,000 training trials hold (issue 14): a memoriser's ceiling. A run
is trained (the learner's own choices, the paper's SE4 budget); its training log gives, per
grid node, the plans (v, h, r units) that succeeded there. At each untrained test location
the memoriser takes the successful plans of the training nodes around it (the four corners of
its square; at the extrapolated locations beyond the grid's edge, the nodes at the nearest
grid distance that have successes) and executes one unchanged, as a test scores it:

- `memoriser`: the plan that succeeded most often there in training (ties: the first found);
- `oracle`: whether any of those plans succeeds at the test location (an upper bound for any
  learner that carries plans from the nodes it trained at);

beside the trained learner's own test success at the same locations. Where the memoriser is
near the learner, the training data, not the learning rule, bounds SE4. Run from the
repository root:

    python studies/se4_learner/se4_memoriser.py   # writes se4_memoriser.json beside it
    python studies/se4_learner/se4_memoriser.py original   # one variant, into the same file
"""

import collections
import glob
import json
import pathlib
import sys
import tempfile
import time

import pyarrow.parquet as pq

sys.path.insert(0, str(pathlib.Path(__file__).parent))
from se4_fixed_plan import SIM_LEARNER, _unit_plan  # noqa: E402
from se4_nodes import K, tested  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.experiments.conditions import make_learner, training_conditions  # noqa: E402
from ilgm.motor import MotorSettings  # noqa: E402
from ilgm.reproduce.ceiling import _success, ceiling_conditions  # noqa: E402
from ilgm.reproduce.se4 import grid_steps  # noqa: E402
from ilgm.trial import EvaluationParams  # noqa: E402

VARIANTS = {
    "paper + costModel=simulator, the simulator's learner": SIM_LEARNER,
    "the same, Randomness=0.5": {**SIM_LEARNER, "Randomness": "0.5"},
    "paper": {"profile": "paper"},
    "original": {"profile": "original"},
}
SEEDS = (0, 1, 2)
HERE = pathlib.Path(__file__).parent


def memorise(run_dir: str, config) -> dict:
    files = sorted(glob.glob(f"{run_dir}/log/train-*.parquet"))
    log = pq.ParquetDataset(files).read().to_pydict()
    dp, dm = grid_steps(config)
    nodes = training_conditions(config)
    # Grid coordinates (integers) of each node; the log's location is the node's (PAR, MER).
    p0 = min(c.location[0] for c in nodes)
    m0 = min(c.location[1] for c in nodes)

    def grid(p, m):
        return (p - p0) / dp, (m - m0) / dm

    wins: dict = collections.defaultdict(collections.Counter)
    cols = ("loc_par", "loc_mer", "success", "v_index", "h_index", "r_index")
    visited = set()
    successes = 0
    for p, m, success, v, h, r in zip(*(log[c] for c in cols), strict=True):
        node = tuple(round(x) for x in grid(p, m))
        visited.add(node)
        if success:
            successes += 1
            wins[node][(v, h, r)] += 1
    learner = make_learner(config)
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    mem = orc = none = 0
    tests = ceiling_conditions(config)
    for cond in tests:
        gp, gm = grid(*cond.location)
        by_d = collections.defaultdict(list)
        for key in wins:
            by_d[round((key[0] - gp) ** 2 + (key[1] - gm) ** 2, 6)].append(key)
        if not by_d:
            none += 1
            continue
        nearest = by_d[min(by_d)]
        counts = collections.Counter()
        for key in nearest:
            counts.update(wins[key])
        plans = [k for k, _ in counts.most_common()]
        results = [
            _success(config, _unit_plan(learner, *map(int, k)), cond, params, settings)
            for k in plans[:50]
        ]
        mem += results[0]
        orc += any(results)
    return {
        "tests": len(tests),
        "memoriser": mem / len(tests),
        "oracle": orc / len(tests),
        "nodes_visited": len(visited),
        "nodes_with_success": len(wins),
        "training_successes": successes,
        "locations_without_candidates": none,
    }


if __name__ == "__main__":
    target = HERE / "se4_memoriser.json"
    names = sys.argv[1:] or list(VARIANTS)
    out: dict = json.loads(target.read_text()) if sys.argv[1:] else {"variants": {}}
    t_all = time.time()
    for name in names:
        ov = VARIANTS[name]
        rows = []
        for seed in SEEDS:
            d = tempfile.mkdtemp(prefix="se4m-")
            session.train("se4", d, seed=seed, overrides=ov, progress=False, force=True)
            run = session.load_run(d)
            between = tested(run, ceiling_conditions(run.config), 2000 + seed)
            r = memorise(d, run.config)
            r.update(seed=seed, learner=float(between.sum() / (K * len(between))))
            rows.append(r)
            print(name, r, flush=True)
        out["variants"][name] = {"overrides": ov, "runs": rows}
        target.write_text(json.dumps(out, indent=1) + "\n")
    out.setdefault("wall_s", {})
    if not isinstance(out["wall_s"], dict):
        out["wall_s"] = {"all before": out["wall_s"]}
    out["wall_s"][" + ".join(names)] = time.time() - t_all
    target.write_text(json.dumps(out, indent=1) + "\n")
