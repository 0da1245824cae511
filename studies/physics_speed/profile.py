"""Where a physics verdict's time goes: MuJoCo's own timers over the judge's verdicts, and the
steps a verdict takes (issue 29, item 3: "whatever a profile of the lift test shows").

    python studies/physics_speed/profile.py CORPUS.pkl [N]

CORPUS.pkl: collect.py's corpus. The first N (default 200) simulated trials are judged again
as the profile judges them (`physicsTest both`), the verdict cache emptied first; MuJoCo's
timers (mjData.timer, summed over every step of every verdict) give each stage's share of a
step, and the steps are counted by the verdict's outcome (a grip runs every phase to its end;
a drop stops early). Prints a table; nothing is written.
"""

import pickle
import sys
import time
from collections import defaultdict
from dataclasses import replace

import mujoco
import numpy as np

from ilgm.physics_engine import lift as L
from ilgm.physics_engine.judge import forget_verdicts, judge
from ilgm.physics_engine.params import DEFAULT_PARAMS as P

records = pickle.load(open(sys.argv[1], "rb"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 200
sim = [r for r in records if r["out"].simulated][:n]
forget_verdicts()
STAGES = [t for t in mujoco.mjtTimer.__members__.values() if t != mujoco.mjtTimer.mjNTIMER]
total = defaultdict(float)
steps_by, time_by = defaultdict(list), defaultdict(list)
for r in sim:
    p = replace(
        P, friction=r["params"].friction, object_density_kg_m3=r["params"].object_density_kg_m3
    )
    rig = L._rig(r["scene"], p, "ours", False, "servo")
    # mj_resetData clears the rig's timers as each lift test starts (the six holds restore
    # a state, which leaves them): after the judge they hold that one verdict's figures
    t0 = time.perf_counter()
    out = judge(r["q"], r["scene"], r["normals"], p, test="both")
    dt = time.perf_counter() - t0
    if not out.simulated:
        continue
    for t in STAGES:
        total[t.name] += rig.d.timer[t].duration
    k = "grip" if out.grip else ("lifted, not a grip" if out.lifted else "dropped")
    steps_by[k].append(rig.d.timer[mujoco.mjtTimer.mjTIMER_STEP].number)
    time_by[k].append(dt)
step = total["mjTIMER_STEP"]
print(f"{len(sim)} simulated trials; MuJoCo {mujoco.__version__}")
print("| stage | share of mj_step |\n|---|---|")
for name in ("mjTIMER_POS_KINEMATICS", "mjTIMER_POS_INERTIA", "mjTIMER_POS_COLLISION",
             "mjTIMER_POS_MAKE", "mjTIMER_VELOCITY", "mjTIMER_ACTUATION", "mjTIMER_CONSTRAINT",
             "mjTIMER_ADVANCE"):  # fmt: skip
    print(f"| {name[8:].lower()} | {100 * total[name] / step:.0f}% |")
print("\n| verdict | trials | steps, median | judge's time, median | a step, median |")
print("|---|---|---|---|---|")
for k in ("grip", "lifted, not a grip", "dropped"):
    if steps_by[k]:
        s, t = np.array(steps_by[k]), np.array(time_by[k])
        print(
            f"| {k} | {len(s)} | {np.median(s):.0f} | {1000 * np.median(t):.1f} ms "
            f"| {1e6 * np.median(t / s):.1f} us |"
        )
