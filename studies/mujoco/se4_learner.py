"""SE4 under the `mujoco` profile: is it the body and physics or the learner that holds
generalisation back? (issue 23, item 6)

Each variant is trained on SE4 with the paper's budget (10,000 trials), 3 seeds, and then:

- tested in testing mode at the 100 grid nodes and at the 100 untrained locations, K = 5
  trials each (`se4_nodes.tested`): success where it trained and between;
- the memoriser and the oracle of its own training log (`se4_memoriser.memorise`): at each
  untrained location, the plan that succeeded most often at the nearest training nodes with
  successes (memoriser), and whether any of their 50 most frequent plans succeeds (oracle, an
  upper bound for a learner that carries plans from the nodes it trained at).

The random density and the robust-plan ceiling of the same scene are the reproduction's
(docs/results/mujoco/ceiling.json). Variants: the profile as it is, and the 2002 author's
once-per-reach Hand Position update (`hpUpdate reach`), under `mujoco` and `original`.

    python studies/mujoco/se4_learner.py [VARIANT ...] [--out FILE.json]

Under `mujoco` a run took 13-20 minutes with the memoriser while three other jobs shared this
project's 2 cores (`s` in the JSON). With Randomness 1 (SE4's table) every training plan is
uniform whatever the learner, so a seed's training trials are the same in every variant that
changes only the learner: the memoriser and the oracle are those of the base variant, and
`--no-memoriser` skips them.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "studies" / "se4_learner"))
from se4_memoriser import memorise  # noqa: E402
from se4_nodes import K, tested  # noqa: E402

from ilgm import session  # noqa: E402
from ilgm.experiments.conditions import training_conditions  # noqa: E402
from ilgm.reproduce.ceiling import ceiling_conditions  # noqa: E402
from ilgm.reproduce.pipeline import source_digest  # noqa: E402

VARIANTS = {
    "mujoco": {"profile": "mujoco"},
    "mujoco + hpUpdate=reach": {"profile": "mujoco", "hpUpdate": "reach"},
    "original": {"profile": "original"},
    "original + hpUpdate=reach": {"profile": "original", "hpUpdate": "reach"},
    # what might concentrate the learned distributions (the pilot's untested levers)
    "mujoco + Randomness=0.5": {"profile": "mujoco", "Randomness": "0.5"},
    "mujoco + eta=5": {"profile": "mujoco", "eta": "5"},
    "mujoco + negReinforcement=0": {"profile": "mujoco", "negReinforcement": "0"},
    "mujoco + testChoice=fires": {"profile": "mujoco", "testChoice": "fires"},
    "mujoco + eta=5, testChoice=fires": {"profile": "mujoco", "eta": "5", "testChoice": "fires"},
    "mujoco + eta=20, testChoice=fires": {"profile": "mujoco", "eta": "20", "testChoice": "fires"},
    "mujoco + eta=20, testChoice=fires, Randomness=0.5": {
        "profile": "mujoco",
        "eta": "20",
        "testChoice": "fires",
        "Randomness": "0.5",
    },
    "mujoco + eta=20, testChoice=fires, Randomness=0.2": {
        "profile": "mujoco",
        "eta": "20",
        "testChoice": "fires",
        "Randomness": "0.2",
    },
    "mujoco + eta=5, testChoice=fires, Randomness=0.5": {
        "profile": "mujoco",
        "eta": "5",
        "testChoice": "fires",
        "Randomness": "0.5",
    },
}
SEEDS = (0, 1, 2)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("variants", nargs="*", default=list(VARIANTS))
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("se4_learner.json")))
    ap.add_argument("--seeds", default=",".join(map(str, SEEDS)))
    ap.add_argument(
        "--no-memoriser", action="store_true", help="the learner's tests only (half the time)"
    )
    a = ap.parse_args()
    target = pathlib.Path(a.out)
    out: dict = json.loads(target.read_text()) if target.is_file() else {"variants": {}}
    out.update(
        K=K,
        source_sha256=source_digest(),
        commit=subprocess.run(
            ["git", "rev-parse", "HEAD"], capture_output=True, text=True, cwd=ROOT
        ).stdout.strip(),
    )
    seeds = [int(s) for s in a.seeds.split(",")]
    for name in a.variants:
        ov = VARIANTS[name]
        rows = []
        for seed in seeds:
            d = tempfile.mkdtemp(prefix="se4l-")
            t0 = time.time()
            session.train("se4", d, seed=seed, overrides=ov, progress=False, force=True)
            run = session.load_run(d)
            nodes = tested(run, training_conditions(run.config), 1000 + seed)
            between = tested(run, ceiling_conditions(run.config), 2000 + seed)
            r = {} if a.no_memoriser else memorise(d, run.config)
            r.update(
                seed=seed,
                at_nodes=float(nodes.sum() / (K * len(nodes))),
                untrained=float(between.sum() / (K * len(between))),
                untrained_locations_with_success=int((between > 0).sum()),
                s=round(time.time() - t0, 1),
            )
            rows.append(r)
            print(name, r, flush=True)
        out["variants"][name] = {"overrides": ov, "runs": rows}
        target.write_text(json.dumps(out, indent=1) + "\n")


if __name__ == "__main__":
    main()
