"""The physics judge re-run on a corpus of its own inputs (collect.py) with one setting
changed at a time: its time a test and how many verdicts it keeps.

    python studies/physics_speed/speed.py CORPUS.pkl VARIANT [VARIANT ...]

A VARIANT is `name` (a key of VARIANTS below). Prints one line a variant: the simulated
trials' median and mean time (ms), and the verdicts (lift test, six-direction grip) that
agree with the first variant named (e.g. `ref`, the protocol at 1 ms) on the same trials.
"""

import json
import pickle
import sys
import time
from dataclasses import replace

import numpy as np

from ilgm.physics_engine.judge import judge
from ilgm.physics_engine.lift import lift_test
from ilgm.physics_engine.params import DEFAULT_PARAMS as P
from ilgm.physics_engine.params import FRICTION_MODELS

VARIANTS = {
    "ref": (replace(P, timestep_s=0.001), "servo"),
    "weld": (replace(P, timestep_s=0.001), "welded"),
    "dt2": (replace(P, timestep_s=0.002), "servo"),
    "weld_dt2": (replace(P, timestep_s=0.002), "welded"),
    "weld_dt2_dir05": (replace(P, timestep_s=0.002, direction_hold_s=0.5), "welded"),
    "weld_dt2_dir03": (replace(P, timestep_s=0.002, direction_hold_s=0.3), "welded"),
    "dt2_lift1": (replace(P, timestep_s=0.002, shake_s=0.5), "servo"),
    "dt2_short": (replace(P, timestep_s=0.002, shake_s=0.5, lift_s=0.25), "servo"),
    "dt2_hold05": (replace(P, timestep_s=0.002, hold_s=0.5, direction_hold_s=0.5), "servo"),
    "dt25": (replace(P, timestep_s=0.0025), "servo"),
    # the friction models of the tag physicsFrictionModel (at the profile's 2 ms)
    **{f"friction_{k}": (replace(P, **v), "servo") for k, v in FRICTION_MODELS.items()},
    "dt3": (replace(P, timestep_s=0.003), "servo"),
}

records = pickle.load(open(sys.argv[1], "rb"))
sim = [r for r in records if r["out"].simulated]
limit = int(sys.argv[-1]) if sys.argv[-1].isdigit() else len(sim)
names = [a for a in sys.argv[2:] if not a.isdigit()]
sim = sim[:limit]
results = {}
for name in names:
    params, arm = VARIANTS[name]
    times, lift, grip, lift_times = [], [], [], []
    for r in sim:
        p = replace(
            params,
            friction=r["params"].friction,
            object_density_kg_m3=r["params"].object_density_kg_m3,
        )
        kw = dict(r["kw"])
        t0 = time.perf_counter()
        out = judge(r["q"], r["scene"], r["normals"], p, arm=arm, test="lift", **kw)
        times.append(time.perf_counter() - t0)
        lift.append(bool(out.lifted))
        grip.append(bool(out.grip))
        if out.simulated:  # the lift test alone (no six directions), as the judge runs it
            q = r["q"]
            from ilgm.physics_engine.judge import out_of_the_object

            q, _, _ = out_of_the_object(q, r["scene"], p, kw.get("hand", "ours"))
            t0 = time.perf_counter()
            lift_test(
                q,
                r["scene"],
                p,
                lift=True,
                arm_holds=False,
                arm=arm,
                stop_early=True,
                hand=kw.get("hand", "ours"),
            )
            lift_times.append(time.perf_counter() - t0)
    results[name] = dict(times=times, lift=lift, grip=grip, lift_times=lift_times)
    t = 1000 * np.array(times)
    line = f"{name}: {len(sim)} simulated, judge median {np.median(t):.1f} ms, mean {t.mean():.1f}"
    line += f"; lift test median {1000 * np.median(lift_times):.1f} ms"
    line += f", lifted {sum(lift)}, grip {sum(grip)}"
    if name != names[0]:  # against the first variant named
        ref = results[names[0]]
        same_l = np.mean(np.array(lift) == np.array(ref["lift"]))
        same_g = np.mean(np.array(grip) == np.array(ref["grip"]))
        line += f"; verdicts kept: lift {100 * same_l:.1f}%, grip {100 * same_g:.1f}%"
    print(line, flush=True)
json.dump(
    {k: {kk: list(map(float, vv)) for kk, vv in v.items()} for k, v in results.items()},
    open("/tmp/speed_results.json", "w"),
)
