"""`mujoco.rollout` for the six-direction holds: the same verdicts, and at what speed?
(issue 29, item 3's lever "mujoco.rollout for independent trials")

    python studies/physics_speed/rollout.py CORPUS.pkl [N]

For the first N (default 100) simulated trials of collect.py's corpus: the judge's posture
(after the back-off) squeezed and settled as the lift test does it, then the holds with the
load along +x, -x, +y, +z, -z (the -y one is the lift test's own hold) run three ways from
that one state: (a) the package's way, one after another on one MjData (mj_setState between
them, `direction_hold_s` each, no early stop); (b) `mujoco.rollout` with one thread; (c) with
two (one MjData a thread; a model copy a direction, its gravity turned). Each direction's
verdict (the slip in the hand's frame under `max_slip_m`) is compared with (a), and each
way's time summed. Prints one line a way; nothing is written.
"""

import copy
import math
import pickle
import sys
import time
from dataclasses import replace

import mujoco
import numpy as np
from mujoco import rollout

from ilgm.physics_engine import lift as L
from ilgm.physics_engine.judge import out_of_the_object
from ilgm.physics_engine.params import DEFAULT_PARAMS as P

records = pickle.load(open(sys.argv[1], "rb"))
n = int(sys.argv[2]) if len(sys.argv) > 2 else 100
sim = [r for r in records if r["out"].simulated][:n]
UNITS = [u for k, u in enumerate(L._UNIT) if k != L._DOWN]
SPEC = mujoco.mjtState.mjSTATE_FULLPHYSICS
times = {"sequential": 0.0, "rollout, 1 thread": 0.0, "rollout, 2 threads": 0.0}
agree = {k: [] for k in times}
pools: dict = {}
for r in sim:
    kept = r["params"]  # the run's friction and density, the rest the profile's now
    p = replace(P, friction=kept.friction, object_density_kg_m3=kept.object_density_kg_m3)
    q, _, after = out_of_the_object(r["q"], r["scene"], p)
    if after > p.max_overlap_m:
        continue
    rig = L._rig(r["scene"], p, "ours", False, "servo")
    m, d = rig.m, rig.d
    L._set_posture(mujoco, rig, q, p)
    m.opt.gravity[:] = 0.0
    mujoco.mj_forward(m, d)
    L._settle(mujoco, m, d, L._steps(p.settle_s, p.timestep_s), p, True)
    start = L._in_hand(d, rig.hand, rig.obj)
    state = np.empty(mujoco.mj_stateSize(m, SPEC))
    mujoco.mj_getState(m, d, state, SPEC)
    warm = d.qacc_warmstart.copy()
    ctrl = d.ctrl.copy()  # the servos' targets (a user input: not in the physics state)
    squeezed = L._state(mujoco, m, d)
    nstep = L._steps(p.direction_hold_s, p.timestep_s)

    def slip_of(final: np.ndarray, model, hand=rig.hand, obj=rig.obj, start=start) -> float:
        dd = mujoco.MjData(model)
        mujoco.mj_setState(model, dd, final, SPEC)
        mujoco.mj_forward(model, dd)
        return float(np.linalg.norm(L._in_hand(dd, hand, obj) - start))

    # (a) the package's way
    t0 = time.perf_counter()
    ref = []
    for u in UNITS:
        L._restore(mujoco, m, d, squeezed)
        m.opt.gravity[:] = p.gravity_m_s2 * u
        mujoco.mj_step(m, d, nstep)
        ref.append(float(np.linalg.norm(L._in_hand(d, rig.hand, rig.obj) - start)))
    times["sequential"] += time.perf_counter() - t0
    m.opt.gravity[:] = [0.0, -p.gravity_m_s2, 0.0]
    held_ref = [math.isfinite(s) and s < p.max_slip_m for s in ref]
    agree["sequential"].extend([True] * len(UNITS))
    # (b), (c) rollout: a model copy a direction, its gravity turned
    key = id(m)
    if key not in pools:
        models = []
        for u in UNITS:
            mm = copy.copy(m)
            mm.opt.gravity[:] = p.gravity_m_s2 * u
            models.append(mm)
        pools[key] = (models, [mujoco.MjData(m) for _ in range(2)])
    models, datas = pools[key]
    for name, nthread in (("rollout, 1 thread", 1), ("rollout, 2 threads", 2)):
        t0 = time.perf_counter()
        out, _ = rollout.rollout(
            models, datas[:nthread], np.tile(state, (len(UNITS), 1)),
            np.tile(ctrl, (len(UNITS), nstep, 1)),
            nstep=nstep, initial_warmstart=np.tile(warm, (len(UNITS), 1)),
        )  # fmt: skip
        times[name] += time.perf_counter() - t0
        held = [
            math.isfinite(s) and s < p.max_slip_m
            for s in (slip_of(out[k, -1], models[k]) for k in range(len(UNITS)))
        ]
        agree[name].extend(a == b for a, b in zip(held, held_ref, strict=True))
print(f"{len(agree['sequential']) // len(UNITS)} trials x {len(UNITS)} directions, MuJoCo "
      f"{mujoco.__version__}")  # fmt: skip
for k in times:
    a = np.array(agree[k])
    print(f"{k}: {times[k]:.2f} s in all; verdicts as the package's {100 * a.mean():.1f}%")
