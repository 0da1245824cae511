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

With reachModel = simulator both steps are the 2002 simulator's (`Object3d.tickBabble`):
REACH1 in ticks of five fixed-gain Jacobian-transpose steps of the wrist until the error at a
tick's start is below 3, REACH2 in ticks of five such jumps toward o, a colliding posture
blended back toward the last free one (`reach2`).
"""

from __future__ import annotations

from typing import NamedTuple

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    FINGER_JOINTS,
    HAND_JOINT,
    LOWER,
    N_JOINTS,
    PITCH_JOINT,
    UPPER,
    WRIST_JOINT,
    WRIST_JOINTS,
)
from ilgm.body.ik import jt_step
from ilgm.body.kinematics import all_frames, arm_jacobian_column, point_of
from ilgm.motor.moves import check, move
from ilgm.motor.palm_orientation import auto_palm_pitch
from ilgm.motor.state import FREE, TABLE, TOUCH, WHOLE_BODY, accept, smallest_gaps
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


# The simulator's REACH1 and REACH2 (reachModel = simulator; Object3d.tickBabble and its
# jacobianTranspose, the steps' gain fixed: its `rate` argument is unused).
REACH1_TICKS = 50  # babbleReach1MaxTick = 250 / babbleGradIt
REACH2_TICKS = 16  # babbleReach2MaxTick = 80 / babbleGradIt
SIM_STEPS = 5  # babbleGradIt: Jacobian-transpose steps a tick
SIM_GAIN = 5e-7  # dq = J_wrist^T e x this
SIM_MAX_STEP = 0.1  # rad, per arm joint and step
SIM_ZERO = 3.0  # babbleZero: a reach within this of its target is done
BACKOFF_W = 0.05  # weighted_restoreAngles(lastOK, w): w grows by this at each try
BACKOFF_TRIES = 400  # the simulator's loop has no bound; ours stops here


@nb.njit(cache=True)
def simulator_step(p, joint, local, t):
    """One of the simulator's Jacobian-transpose steps, in place on posture p: the arm joints
    move by clip(J_wrist^T e x SIM_GAIN, SIM_MAX_STEP), e from point `local` of `joint`'s
    frame to t (its analytic Jacobian is the wrist's whatever point it reaches with), within
    the joint limits. Returns |e| before the step."""
    all_frames(p.q[:], p.rot[:], p.pos[:], p.trig[:], p.joint_offset[:], p.joint_axis[:])
    x0, x1, x2 = point_of(p.rot, p.pos, joint, local[0], local[1], local[2])
    e0, e1, e2 = t[0] - x0, t[1] - x1, t[2] - x2
    w = p.pos[WRIST_JOINT]
    for c in range(ARM_JOINTS.shape[0]):
        a0, a1, a2 = arm_jacobian_column(p.rot, p.pos, c, w[0], w[1], w[2])
        dq = min(SIM_MAX_STEP, max(-SIM_MAX_STEP, (a0 * e0 + a1 * e1 + a2 * e2) * SIM_GAIN))
        j = ARM_JOINTS[c]
        p.q[j] = min(max(p.q[j] + dq, LOWER[j]), UPPER[j])
    return np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)


@nb.njit(cache=True)
def transport(cur, new, cmd, s, solid, table, has_table, path, n):
    """MG step 2, from posture `cur` (each step is tried in `new`, then accepted). Returns
    (event, via reached, via residual, steps, n): event is FREE, or TOUCH/TABLE where the hand
    met something."""
    step = 0
    err = np.inf
    event = FREE
    via = cmd.via
    sim = s.simulator_reach
    tick_err = np.inf
    for k in range(REACH1_TICKS * SIM_STEPS if sim else s.max_transport_steps):
        # the Reach2Target point, or the wrist (hpRanges = simulator), to the via point
        if sim:
            # REACH1: the error measured as a tick starts, the tick's steps taken, then the
            # test on that error
            if k % SIM_STEPS == 0 and tick_err < SIM_ZERO:
                return FREE, True, tick_err, step, n
            for i in range(N_JOINTS):
                new.q[i] = cur.q[i]
            err = simulator_step(new, cmd.via_joint, cmd.via_local, via)
            if k % SIM_STEPS == 0:
                tick_err = err
        else:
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
    if sim and event == FREE and tick_err < SIM_ZERO:
        return FREE, True, tick_err, step, n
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


@nb.njit(cache=True)
def reach2(cur, new, cmd, s, solid, table, has_table, path, n):
    """MG step 3 as the simulator's REACH2 (reachModel = simulator), from the via posture
    `cur`. Each tick sets the wrist to r at once and takes SIM_STEPS of the simulator's
    Jacobian-transpose steps (`simulator_step`, the Reach2Target point toward o); the fingers
    stay. A posture with a gap below 0 is blended back toward the last free posture (lastOK:
    the via posture, the wrist unturned, after no free tick yet; the last free tick's
    posture after one), q = w q_ok + (1 - w) q for w = 0.05, 0.10, ... cumulatively, until
    it is free, and the approach ends there as REACH2OK did. The simulator's w has no bound:
    where q_ok itself is not free, w passes 1 and the blend extrapolates, amplifying round-off
    until some posture is free (BACKOFF_TRIES at most here; the simulator's angles left their
    limits there, ours stay within them). The effector within SIM_ZERO of o as a tick starts
    ends it without contact, and so does the last tick. Returns (event, the effector's
    distance from o, n)."""
    o = cmd.center
    for _ in range(REACH2_TICKS):
        for k in range(N_JOINTS):
            new.q[k] = cur.q[k]
        set_wrist(new.q, cur, cmd, s.wrist_steps, s.wrist_steps)  # r at once
        # the tick's distance is the one before its steps (`dis = reach_error()` first)
        dist = simulator_step(new, cmd.effector_joint, cmd.effector_local, o)
        for _ in range(SIM_STEPS - 1):
            simulator_step(new, cmd.effector_joint, cmd.effector_local, o)
        check(new, np.int64(WHOLE_BODY), s, solid, table, has_table)
        og, tg = smallest_gaps(new, np.int64(WHOLE_BODY))
        if dist < SIM_ZERO or (og >= 0.0 and tg >= 0.0):
            accept(cur, new, np.int64(WHOLE_BODY))  # cur: lastOK
            n = record(path, n, cur, np.int64(PHASE_APPROACH))
            if dist < SIM_ZERO:  # REACH2FAIL: at the centre before a collision was seen
                return FREE, dist, n
            continue
        event = TOUCH if og < 0.0 else TABLE
        w_back = 0.0
        for _ in range(BACKOFF_TRIES):
            if og >= 0.0 and tg >= 0.0:
                break
            w_back += BACKOFF_W
            for k in range(N_JOINTS):  # (within the joint limits, which bind only past w = 1)
                q = w_back * cur.q[k] + (1.0 - w_back) * new.q[k]
                new.q[k] = min(max(q, LOWER[k]), UPPER[k])
            check(new, np.int64(WHOLE_BODY), s, solid, table, has_table)
            og, tg = smallest_gaps(new, np.int64(WHOLE_BODY))
        accept(cur, new, np.int64(WHOLE_BODY))
        n = record(path, n, cur, np.int64(PHASE_APPROACH))
        p0, p1, p2 = effector(cur, cmd)
        return event, np.sqrt((o[0] - p0) ** 2 + (o[1] - p1) ** 2 + (o[2] - p2) ** 2), n
    p0, p1, p2 = effector(cur, cmd)
    return FREE, np.sqrt((o[0] - p0) ** 2 + (o[1] - p1) ** 2 + (o[2] - p2) ** 2), n
