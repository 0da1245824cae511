"""Export the lift test's rigs and starting states for the MJX check (check_mjx.py).

    python studies/physics_gpu/export.py CORPUS.pkl OUT.npz [N]

CORPUS.pkl: studies/physics_speed/collect.py's corpus of judge calls. For the first N (default
300) simulated ones: each scene's rig as MJCF (the judge's: no table, the arm passing through
the object, the servo arm), the posture the judge starts from (after the back-off) with its
servo targets, and the package's own verdicts (the six directions' slips, the grip), so that
an engine run elsewhere (MJX, without ilgm installed) can be compared trial by trial.
"""

import pickle
import sys
from dataclasses import replace

import numpy as np

from ilgm.physics_engine import lift as L
from ilgm.physics_engine.judge import out_of_the_object
from ilgm.physics_engine.mjcf import scene_mjcf
from ilgm.physics_engine.params import DEFAULT_PARAMS as P

records = pickle.load(open(sys.argv[1], "rb"))
n = int(sys.argv[3]) if len(sys.argv) > 3 else 300
sim = [r for r in records if r["out"].simulated]
sim = sim[:: max(1, len(sim) // n)][:n]  # spread over the corpus's runs and scenes
xmls, scene_of, qpos, ctrl, slips, grip = {}, [], [], [], [], []
for r in sim:
    p = replace(
        P, friction=r["params"].friction, object_density_kg_m3=r["params"].object_density_kg_m3
    )
    key = (r["scene"], p)
    if key not in xmls:
        xmls[key] = (len(xmls), scene_mjcf(r["scene"], p, table=False, arm_holds=False))
    q, _, _ = out_of_the_object(r["q"], r["scene"], p)
    rig = L._rig(r["scene"], p, "ours", False, "servo")
    L._set_posture(__import__("mujoco"), rig, q, p)
    qpos.append(rig.d.qpos.copy())
    ctrl.append(rig.d.ctrl.copy())
    scene_of.append(xmls[key][0])
    res = L.lift_test(q, r["scene"], p, lift=True, directions=True, arm_holds=False)
    slips.append(res.direction_slips_m)
    grip.append(bool(res.grip))
order = sorted(xmls.values())
np.savez_compressed(
    sys.argv[2],
    xml=np.array([x for _, x in order]),
    scene=np.array(scene_of),
    qpos=np.array(qpos, dtype=object),
    ctrl=np.array(ctrl, dtype=object),
    slips=np.array(slips),
    grip=np.array(grip),
    settle_s=P.settle_s,
    hold_s=P.direction_hold_s,
    timestep_s=P.timestep_s,
    gravity=P.gravity_m_s2,
    max_slip_m=P.max_slip_m,
    hand_body=L.HAND_BODY,
)
print(f"{len(sim)} trials, {len(order)} rigs, {sum(grip)} grips -> {sys.argv[2]}")
