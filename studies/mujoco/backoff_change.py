"""Did the back-off's rewrite (the joints the reflex flexes, the thumb's rotation too; coarse
steps then bisection; a digit deep even fully open left as it is) change any verdict of the
physics success model? (issue 23; the committed reproduction was made before it)

900 random plans that pass the necessary condition (300 each of SE4, SE1b, SE3, the untrained
learner in testing mode): the posture handed to MuJoCo by the old back-off (written out here:
the thumb's rotation kept, 0.5 degree steps to the lower limit) and by the package's; where
they differ and both are simulated, the lift test of each.

    python studies/mujoco/backoff_change.py
"""

import math
from dataclasses import replace

import numpy as np

from ilgm.body.arm_hand import JOINTS
from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.motor import MotorSettings
from ilgm.physics.judge import (
    _DIGIT_OF,
    _SEGMENTS_OF,
    METRES_PER_UNIT,
    _overlaps,
    may_hold,
    out_of_the_object,
)
from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested
from ilgm.trial import EvaluationParams

lower = np.radians([jt.lower_deg for jt in JOINTS])
OLD = {
    d: np.array(
        [
            j
            for j, jt in enumerate(JOINTS)
            if jt.name.startswith(d + "_") and jt.name != "thumb_rotation"
        ]
    )
    for d in _SEGMENTS_OF
}


def old(q0, scene):
    q = np.array(q0)
    limit = 0.001 / METRES_PER_UNIT
    step = math.radians(0.5)
    depth = _overlaps(q, scene, "ours")
    deep = {_DIGIT_OF[i] for i in np.flatnonzero(depth > limit) if _DIGIT_OF[i] is not None}
    for d in sorted(deep):
        for _ in range(360):
            if _overlaps(q, scene, "ours", _SEGMENTS_OF[d])[_SEGMENTS_OF[d]].max() <= limit:
                break
            q[OLD[d]] = np.maximum(q[OLD[d]] - step, lower[OLD[d]])
    return q, float(_overlaps(q, scene, "ours").max()) * METRES_PER_UNIT


n = diff = deep = 0
verdict_diff = 0
both_sim = [0]
phys_diff = [0]
for exp in ("se4", "se1b", "se3"):
    cfg = load_config(exp, {"profile": "mujoco"})
    conds = ceiling_conditions(cfg)
    L = make_learner(cfg)
    rng = np.random.default_rng(4)
    pc = replace(EvaluationParams.from_config(cfg), success_model="criterion")
    st = MotorSettings.from_config(cfg)
    k = 0
    draws = 0
    while k < 300 and draws < 60000:
        c = conds[draws % len(conds)]
        draws += 1
        tr = trial_as_tested(cfg, L.plan(c.affordance, rng, testing=True), c, pc, st)[0].trial
        nm = np.array([x.normal for x in tr.contacts]).reshape(-1, 3)
        if tr.table_collision or not may_hold(nm):
            continue
        k += 1
        n += 1
        qn, b, an = out_of_the_object(tr.q_final, c.scene)
        qo, ao = old(tr.q_final, c.scene)
        deep += b > 0.001
        if not np.array_equal(qn, qo):
            diff += 1
            verdict_diff += (an <= 0.001) != (ao <= 0.001)
            if an <= 0.001 and ao <= 0.001:
                from ilgm.physics.lift import lift_test

                rn = lift_test(qn, c.scene, lift=True, arm_holds=False, stop_early=True)
                ro = lift_test(qo, c.scene, lift=True, arm_holds=False, stop_early=True)
                both_sim[0] += 1
                phys_diff[0] += (rn.lifted and rn.opposed) != (ro.lifted and ro.opposed)
print("simulated both ways", both_sim, "lifted differs", phys_diff)
print(
    "trials passing the condition",
    n,
    "deep >1mm",
    deep,
    "postures differ",
    diff,
    "of which simulated-or-not differs",
    verdict_diff,
)
