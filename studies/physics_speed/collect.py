"""Collect the physics judge's inputs from short `mujoco` runs: every call of
ilgm.physics_engine.judge.judge during training (and a test), with its verdict, into a
pickle (the corpus that speed.py re-judges).

    python studies/physics_speed/collect.py OUT.pkl se1b:3000:100 se4:3000:100 ...

Each EXPERIMENT:TRIALS:SEED trains that run (profile mujoco) into a temporary folder.
Seeds 100 and above only (tuning seeds, D19).
"""

import pickle
import sys
import tempfile
import time

import numpy as np

import ilgm.physics_engine.judge as J
from ilgm.session.api import train

records = []
_orig = J.judge


def recording(q_final, scene, normals, params=J.DEFAULT_PARAMS, **kw):
    t0 = time.perf_counter()
    out = _orig(q_final, scene, normals, params, **kw)
    records.append(
        dict(
            q=np.array(q_final),
            scene=scene,
            normals=np.array(normals),
            kw=kw,
            params=params,
            out=out,
            t=time.perf_counter() - t0,
            source=current,
        )
    )
    return out


J.judge = recording
current = ""
for spec in sys.argv[2:]:
    exp, trials, seed = spec.split(":")
    current = spec
    with tempfile.TemporaryDirectory() as d:
        t0 = time.time()
        train(
            exp,
            d + "/run",
            trials=int(trials),
            seed=int(seed),
            overrides={"profile": "mujoco"},
            progress=False,
        )
        n = sum(r["source"] == spec for r in records)
        print(f"{spec}: {time.time() - t0:.0f} s, {n} judged", flush=True)
with open(sys.argv[1], "wb") as f:
    pickle.dump(records, f)
sim = [r for r in records if r["out"].simulated]
print(
    f"{len(records)} judged, {len(sim)} simulated, "
    f"median simulated {1000 * np.median([r['t'] for r in sim]):.1f} ms"
)
