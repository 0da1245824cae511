"""SE4, how far a successful grasp carries (issue 14). Random plans (the untrained learner's,
testing mode, as `ilgm ceiling` draws them) are tried at the 100 training nodes until
SUCCESSES of them succeed; each successful plan is then executed unchanged with the object
moved off its node by a fraction of the grid step, in 8 directions of the (PAR, MER) patch,
and scored as a test scores it. The share that still succeeds, per shift, is what a learner
that stores plans per node and carries them unchanged to a nearby location can at best keep:
the paper's test locations lie half a step off the nodes in both PAR and MER (0.71 of a step
from each of the four nearest nodes). Shift 0 is the control (a trial is deterministic: 1).

From a profile, the profile and each switch alone turned to the other profile's value (the
ablation's variants), so that the switch that makes grasps fragile shows. Run from the
repository root:

    python studies/se4_shift/se4_shift.py original   # writes from-original.json beside it
    python studies/se4_shift/se4_shift.py paper      # from-paper.json
    python studies/se4_shift/se4_shift.py paper original mujoco --base-only  # bases.json

With --base-only, only each profile itself (no switch turned), into bases.json; under the
`mujoco` profile a success is a grasp held in MuJoCo (successModel physics).
"""

import json
import math
import pathlib
import sys
import time

from ilgm.analysis.intervals import wilson
from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner, training_conditions
from ilgm.motor import MotorSettings
from ilgm.reproduce.ablation import variants
from ilgm.reproduce.ceiling import _success
from ilgm.reproduce.runner import off_grid_conditions
from ilgm.reproduce.se4 import grid_steps
from ilgm.session.loop import make_streams
from ilgm.trial import EvaluationParams

SUCCESSES = 60  # successful plans per variant
FRACTIONS = (0.0, 0.01, 0.05, 0.2, 0.5, 0.71)  # of the grid step
DIRECTIONS = 8
HERE = pathlib.Path(__file__).parent


def survival(label: str, overrides: dict, successes: int = SUCCESSES, seed: int = 0) -> dict:
    config = load_config("se4", overrides)
    nodes = training_conditions(config)
    learner = make_learner(config)
    rng = make_streams(seed, ("test",))["test"]
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    dp, dm = grid_steps(config)
    found, tried = [], 0
    while len(found) < successes and tried < 400 * successes:
        cond = nodes[tried % len(nodes)]
        tried += 1
        plan = learner.plan(cond.affordance, rng, testing=True)
        if _success(config, plan, cond, params, settings):
            found.append((cond, plan))
    rows = []
    for f in FRACTIONS:
        k = n = 0
        for i in range(DIRECTIONS):
            a = 2.0 * math.pi * i / DIRECTIONS
            for cond, plan in found:
                p, m = cond.location
                moved = off_grid_conditions(
                    config, [(p + f * dp * math.sin(a), m + f * dm * math.cos(a))]
                )[0]
                k += _success(config, plan, moved, params, settings)
                n += 1
        ci = wilson(k, n) if n else None
        rows.append({"fraction": f, "kept": k, "n": n, "share": k / n if n else None, "ci95": ci})
    shares = " ".join(f"{r['share']:.2f}" for r in rows if r["share"] is not None)
    print(f"{label}: density {len(found)}/{tried}; kept at {FRACTIONS}: {shares}", flush=True)
    return {
        "label": label,
        "overrides": overrides,
        "seed": seed,
        "plans_tried": tried,
        "successes": len(found),
        "grid_step_deg": [dp, dm],
        "grid_radius": config.gridRAD,
        "rows": rows,
    }


def _provenance() -> dict:
    import subprocess

    from ilgm.reproduce.pipeline import source_digest

    commit = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True)
    return {"source_sha256": source_digest(), "commit": commit.stdout.strip()}


if __name__ == "__main__":
    if "--base-only" in sys.argv:
        bases = [a for a in sys.argv[1:] if a != "--base-only"] or ["paper", "original"]
        t0 = time.time()
        runs = [survival(b, {"profile": b}) for b in bases]
        out = {"fractions": FRACTIONS, "directions": DIRECTIONS, "runs": runs, **_provenance()}
        out["wall_s"] = time.time() - t0
        (HERE / "bases.json").write_text(json.dumps(out, indent=1) + "\n")
        print(f"{out['wall_s']:.0f} s")
        sys.exit(0)
    base = sys.argv[1] if len(sys.argv) > 1 else "original"
    t0 = time.time()
    runs = [survival(label, ov) for label, ov in variants(base)]
    out = {"base": base, "fractions": FRACTIONS, "directions": DIRECTIONS, "runs": runs}
    out.update(_provenance())
    out["wall_s"] = time.time() - t0
    (HERE / f"from-{base}.json").write_text(json.dumps(out, indent=1) + "\n")
    print(f"{out['wall_s']:.0f} s")
