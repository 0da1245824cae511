"""MG step 5: the enclosure (grasp) reflex.

Once the hand touches the object, each digit joint flexes on its own, 0.15 rad a step and at
most 40 steps (the original simulator's figures), until a segment it moves touches the object
or the table, or it reaches its limit. A step that ends inside a solid is backed off to the
first touch. Only the segments a joint moves are re-checked.

With the simulator's synergy (switch enclosureModel, `enclosure_synergy`) every digit joint
turns at once by a fixed ratio of the step, and the reflex stops when the thumb's, the index's
and the middle finger's joints are all blocked (Object3d.java, its GRASP1 phase). With a
collision model that keeps a step into the object (collisionModel inside or points), each
joint moves as the simulator's `collisionRotate` moves it (`grasp1`): it turns its step
first and is blocked when what it moves is then inside the object, the step kept; a joint at
its limit is blocked too.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    FINGER_JOINTS,
    N_JOINTS,
    SYNERGY_COUNTED,
    SYNERGY_JOINTS,
    SYNERGY_RATIOS,
    UPPER,
)
from ilgm.motor.moves import check, move
from ilgm.motor.state import FREE, TABLE, WHOLE_BODY, accept, copy_posture, smallest_gaps
from ilgm.motor.transport import record
from ilgm.motor.trial import PHASE_ENCLOSURE


@nb.njit(cache=True)
def blocked(cur, j, s):
    """What digit joint j moves touches the object or the table already."""
    og, tg = smallest_gaps(cur, j)
    return og <= s.touch_tolerance or tg <= s.touch_tolerance


@nb.njit(cache=True)
def flex(cur, new, j, target, s, solid, table, has_table):
    """One reflex step of digit joint j to `target`, backed off to the first touch and
    accepted; how it ended (FREE, TOUCH or TABLE)."""
    new.q[j] = target
    c = move(cur, new, j, s, solid, table, has_table)
    accept(cur, new, j)
    return c


# Each digit joint alone (ours): every joint at the full step, every one counted, a joint at
# its limit done.
ALONE_JOINTS = FINGER_JOINTS
ALONE_RATIOS = np.ones(FINGER_JOINTS.shape[0])
ALONE_COUNTED = np.ones(FINGER_JOINTS.shape[0], dtype=np.bool_)


@nb.njit(cache=True)
def enclosure_reflex(cur, new, s, solid, table, has_table, path, n):
    """Close the hand on contact, from posture `cur` (each step tried in `new`, equal to `cur`
    but in the joint moved, then accepted): each digit joint alone, or the simulator's synergy
    (`s.synergy`). Returns (whether a digit touched the table, n)."""
    if s.synergy and s.keep_inside:
        return grasp1(cur, new, s, solid, table, has_table, path, n)
    # one call with values, not two with Literal[bool] flags: close_hand compiles once
    if s.synergy:
        joints, ratios, counted = SYNERGY_JOINTS, SYNERGY_RATIOS, SYNERGY_COUNTED
    else:
        joints, ratios, counted = ALONE_JOINTS, ALONE_RATIOS, ALONE_COUNTED
    return close_hand(
        cur, new, s, solid, table, has_table, path, n, joints, ratios, counted, not s.synergy
    )


@nb.njit(cache=True)
def grasp1(cur, new, s, solid, table, has_table, path, n):
    """The simulator's GRASP1 (`Object3d.tickBabble`, `collisionRotate`): at each of at most
    `enclosure_iterations` steps every synergy joint not yet blocked turns by its ratio x
    `enclosure_step`, and is blocked if a segment it moves is then inside the object (gap
    below 0: the step is kept) or touches the table, or if it stood at its limit. The reflex
    ends once the counted joints are all blocked."""
    table_touched = False
    stopped = np.zeros(N_JOINTS, dtype=np.bool_)
    copy_posture(new, cur)
    for _ in range(s.enclosure_iterations):
        for k in range(SYNERGY_JOINTS.shape[0]):
            j = SYNERGY_JOINTS[k]
            if stopped[j]:
                continue
            target = min(cur.q[j] + SYNERGY_RATIOS[k] * s.enclosure_step, UPPER[j])
            if target <= cur.q[j]:  # at its limit: `collisionRotate` with ang = 0
                stopped[j] = True
                continue
            new.q[j] = target
            check(new, j, s, solid, table, has_table)
            og, tg = smallest_gaps(new, j)
            accept(cur, new, j)
            table_touched = table_touched or tg <= s.touch_tolerance
            stopped[j] = og < 0.0 or tg <= s.touch_tolerance
        n = record(path, n, cur, np.int64(PHASE_ENCLOSURE))
        done = True
        for k in range(SYNERGY_JOINTS.shape[0]):
            done = done and (stopped[SYNERGY_JOINTS[k]] or not SYNERGY_COUNTED[k])
        if done:
            break
    return table_touched, n


@nb.njit(cache=True)
def close_hand(
    cur, new, s, solid, table, has_table, path, n, joints, ratios, counted, limit_stops
):  # fmt: skip
    """The reflex: at each of at most `enclosure_iterations` steps every joint of `joints` not
    yet stopped turns by its ratio x `enclosure_step` (to its limit at most), in that order. A
    joint stops once a segment it moves touches the object or the table, and stays stopped;
    at its limit it stops too with `limit_stops` (ours), else it stays still uncounted (the
    simulator counts touches alone). The reflex ends when the `counted` joints have all
    stopped, or nothing moved."""
    table_touched = False
    stopped = np.zeros(N_JOINTS, dtype=np.bool_)
    copy_posture(new, cur)
    for _ in range(s.enclosure_iterations):
        moved = False
        for k in range(joints.shape[0]):
            j = joints[k]
            if stopped[j]:
                continue
            if blocked(cur, j, s):
                stopped[j] = True
                continue
            target = min(cur.q[j] + ratios[k] * s.enclosure_step, UPPER[j])
            if not limit_stops and target <= cur.q[j]:
                continue
            c = flex(cur, new, j, target, s, solid, table, has_table)
            moved = True
            if c == TABLE:
                table_touched = True
            if c != FREE or (limit_stops and target >= UPPER[j]):
                stopped[j] = True
        if moved:
            n = record(path, n, cur, np.int64(PHASE_ENCLOSURE))
        done = True
        for k in range(joints.shape[0]):
            if counted[k] and not stopped[joints[k]]:
                done = False
        if done or not moved:
            break
    table_gap = smallest_gaps(cur, np.int64(WHOLE_BODY))[1]
    table_touched = table_touched or table_gap <= s.touch_tolerance
    return table_touched, n
