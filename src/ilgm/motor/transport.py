"""MG steps 2-3: transport the hand to the via point, then approach the object.

2. Jacobian-transpose steps (eq. 20) bring the Reach2Target point (or, hpRanges = simulator,
   the wrist) to the via point o + h while
   the wrist interpolates linearly from its start toward r (or, in SE1a, follows the automatic
   palm orientation of eqs. 21-23).
3. Steps toward o along the straight line from where the transport ended, the wrist still
   interpolating, the fingers flexing at rate v (v = 1 closes the hand fully by the end).

Every step checks the hand against the object and every segment against the table, and a step
that ends inside a solid is backed off to the first touch (`ilgm.motor.moves.move`). Contact
is checked during transport too (the paper checks it only in step 3): a hand that passed
through the object on its way to a far-side via point would be a ghost (docs/decisions.md).
With transportContact = ignore the transport is that ghost, as the simulator's REACH1 was: it
stops only at the table, and the approach starts wherever the hand ended, inside the object
or not (a posture inside it counts as a touch: the reflex closes from there).
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    FINGER_JOINTS,
    HAND_JOINT,
    N_JOINTS,
    PITCH_JOINT,
    UPPER,
    WRIST_JOINTS,
)
from ilgm.body.ik import jt_step
from ilgm.body.kinematics import point_of
from ilgm.motor.moves import check, move
from ilgm.motor.palm_orientation import auto_palm_pitch
from ilgm.motor.state import FREE, WHOLE_BODY, accept, smallest_gaps
from ilgm.motor.trial import PHASE_APPROACH, PHASE_TRANSPORT

# A plan as the movement takes it (angles in radians): a record, as a posture is.
COMMAND = np.dtype(
    [
        ("via", np.float64, (3,)),  # the via point o + h (eq. 17)
        ("center", np.float64, (3,)),  # o, the object's centre
        ("v", np.float64),  # enclosure rate
        ("wrist_target", np.float64, (3,)),  # r: bank, pitch, heading
        ("wrist_start", np.float64, (3,)),
        ("auto_palm", np.bool_),  # SE1a: the pitch follows eqs. 21-23 instead of r
        ("effector_joint", np.int64),  # the Reach2Target point: fixed in this joint's frame
        ("effector_local", np.float64, (3,)),  # at this point of it
        ("via_joint", np.int64),  # the point the transport brings to the via point (the
        ("via_local", np.float64, (3,)),  # Reach2Target point, or the wrist: hpRanges)
    ],
    align=True,
)


class Path(NamedTuple):
    """Every posture of the movement."""

    q: np.ndarray  # (capacity, 19)
    phase: np.ndarray  # (capacity,) PHASE_*
    hand_rotation: np.ndarray  # (capacity, 3, 3) the hand frame


@nb.njit(cache=True)
def new_path(capacity):
    return Path(
        np.empty((capacity, N_JOINTS)),
        np.empty(capacity, dtype=np.int8),
        np.empty((capacity, 3, 3)),
    )


@nb.njit(cache=True)
def record(path, n, p, phase):
    """Append posture p to the path (n postures so far); returns the new count. The path's
    capacity bounds every movement (`execute.movement` sizes it); a posture beyond it is
    dropped rather than written out of bounds."""
    if n >= path.q.shape[0]:
        return n
    for j in range(N_JOINTS):
        path.q[n, j] = p.q[j]
    path.phase[n] = phase
    for a in range(3):
        for b in range(3):
            path.hand_rotation[n, a, b] = p.rot[HAND_JOINT, a, b]
    return n + 1


@nb.njit(cache=True)
def effector(p, cmd):
    l = cmd.effector_local
    return point_of(p.rot, p.pos, cmd.effector_joint, l[0], l[1], l[2])


@nb.njit(cache=True)
def set_wrist(q, cur, cmd, step, wrist_steps):
    """The wrist of the next posture q: linear from its start toward r over wrist_steps steps,
    or the automatic palm orientation from the current posture's frames."""
    if cmd.auto_palm:
        q[PITCH_JOINT] = auto_palm_pitch(cur, cmd.center)
        return
    frac = min(1.0, step / wrist_steps)
    for k in range(3):
        w0 = cmd.wrist_start[k]
        q[WRIST_JOINTS[k]] = w0 + (cmd.wrist_target[k] - w0) * frac


@nb.njit(cache=True)
def step_toward(cur, new, joint, l, t0, t1, t2, s):
    """new.q = cur.q with the arm stepped so that point l of joint's frame moves toward t
    (eq. 20); returns the error before it."""
    # the record's fields as plain array views ([:]): the type the body's Python API passes,
    # so jt_step compiles once
    return jt_step(
        cur.q[:], cur.rot[:], cur.pos[:], t0, t1, t2, joint, l[0], l[1], l[2], s.max_joint_step,
        new.q[:],
    )  # fmt: skip


@nb.njit(cache=True)
def arm_step_toward(cur, new, cmd, t0, t1, t2, s):
    """A step of the Reach2Target point toward t."""
    return step_toward(cur, new, cmd.effector_joint, cmd.effector_local, t0, t1, t2, s)


@nb.njit(cache=True)
def transport(cur, new, cmd, s, solid, table, has_table, path, n):
    """MG step 2, from posture `cur` (each step is tried in `new`, then accepted). Returns
    (event, via reached, via residual, steps, n): event is FREE, or TOUCH/TABLE where the hand
    met something."""
    step = 0
    err = np.inf
    event = FREE
    via = cmd.via
    for _ in range(s.max_transport_steps):
        # the Reach2Target point, or the wrist (hpRanges = simulator), to the via point
        err = step_toward(cur, new, cmd.via_joint, cmd.via_local, via[0], via[1], via[2], s)
        if err < s.via_tolerance:
            return FREE, True, err, step, n
        step += 1
        if not s.wrist_at_approach:  # wristTiming = at_approach: REACH1 leaves it unrotated
            set_wrist(new.q, cur, cmd, step, s.wrist_steps)
        if s.ghost_transport and not table_met(new, s, solid, table, has_table):
            event = FREE  # transportContact = ignore: the object is not in the way
        else:
            event = move(cur, new, np.int64(WHOLE_BODY), s, solid, table, has_table)
        accept(cur, new, np.int64(WHOLE_BODY))
        n = record(path, n, cur, np.int64(PHASE_TRANSPORT))
        if event != FREE:
            break
    return event, False, err, step, n


@nb.njit(cache=True)
def table_met(p, s, solid, table, has_table):
    """Check posture p (its angles set) and say whether a segment touches or enters the
    table (the object's gaps are measured too, for the approach that follows)."""
    check(p, np.int64(WHOLE_BODY), s, solid, table, has_table)
    return smallest_gaps(p, np.int64(WHOLE_BODY))[1] <= s.touch_tolerance


@nb.njit(cache=True)
def approach(cur, new, cmd, s, solid, table, has_table, path, n, step):
    """MG step 3, from where the transport ended toward o, the fingers pre-flexing to v of
    their range. Returns (event, the effector's distance from o, n)."""
    o = cmd.center
    p0, p1, p2 = effector(cur, cmd)
    dist = np.sqrt((o[0] - p0) ** 2 + (o[1] - p1) ** 2 + (o[2] - p2) ** 2)
    n_app = max(1, int(np.ceil(dist / s.approach_step)))
    q_f0 = np.empty(FINGER_JOINTS.shape[0])
    for f in range(FINGER_JOINTS.shape[0]):
        q_f0[f] = cur.q[FINGER_JOINTS[f]]
    event = FREE
    for k in range(1, n_app + 1):
        frac = k / n_app
        arm_step_toward(
            cur, new, cmd, p0 + (o[0] - p0) * frac, p1 + (o[1] - p1) * frac,
            p2 + (o[2] - p2) * frac, s,
        )  # fmt: skip
        step += 1
        # wristTiming = at_approach: at r from the approach's first step (REACH2's
        # constrainedRotate); a step into the object is bisected back toward the posture
        # before it, the unrotated wrist among it
        set_wrist(new.q, cur, cmd, s.wrist_steps if s.wrist_at_approach else step, s.wrist_steps)
        if not s.synergy:  # the simulator's synergy: no flexion during the approach
            for f in range(FINGER_JOINTS.shape[0]):
                j = FINGER_JOINTS[f]
                new.q[j] = q_f0[f] + (UPPER[j] * cmd.v - q_f0[f]) * frac
        event = move(cur, new, np.int64(WHOLE_BODY), s, solid, table, has_table)
        accept(cur, new, np.int64(WHOLE_BODY))
        n = record(path, n, cur, np.int64(PHASE_APPROACH))
        if event != FREE:
            break
    e0, e1, e2 = effector(cur, cmd)
    dist = np.sqrt((e0 - o[0]) ** 2 + (e1 - o[1]) ** 2 + (e2 - o[2]) ** 2)
    return event, dist, n
