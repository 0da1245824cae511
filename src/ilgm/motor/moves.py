"""Moving the hand one step: try a posture, and if it ends inside a solid, back it off by
bisection to the first touch (MG steps 2, 3 and 5 all move this way)."""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.motor.collision import check_body, check_digit_joint
from ilgm.motor.state import FREE, INSIDE, TABLE, TOUCH, classify, smallest_gaps


@nb.njit(cache=True)
def check(p, j, s, solid, table, has_table):
    """Check posture p, its angles set: the whole body (j < 0) or digit joint j's subtree
    (p differs from a checked posture in q[j] alone), with the Steps `s`."""
    if j < 0:
        check_body(p, solid, table, has_table, s.cut, s.centreline, s.point_collisions)
    else:
        check_digit_joint(p, j, solid, table, has_table, s.cut, s.centreline, s.point_collisions)


@nb.njit(cache=True)
def bisect_to_touch(free, hit, j, s, solid, table, has_table):
    """Back the step from `free` to `hit` (which ends inside a solid) off to the first touch:
    the posture between them whose gap is within the touch band; the result lands in `hit`.
    If the band is never met (the gap jumps, e.g. at a solid's edge), the last free posture."""
    n = free.q.shape[0]
    qa = np.empty(n)
    qb = np.empty(n)
    for k in range(n):
        qa[k], qb[k] = free.q[k], hit.q[k]
    for _ in range(s.bisection_steps):
        for k in range(n):
            hit.q[k] = 0.5 * (qa[k] + qb[k])
        check(hit, j, s, solid, table, has_table)
        c = classify(hit, j, s.touch_tolerance, s.penetration_tolerance)
        if c == INSIDE:
            for k in range(n):
                qb[k] = hit.q[k]
        elif c == FREE:
            for k in range(n):
                qa[k] = hit.q[k]
        else:
            return
    for k in range(n):
        hit.q[k] = qa[k]
    check(hit, j, s, solid, table, has_table)


@nb.njit(cache=True)
def move(cur, new, j, s, solid, table, has_table):
    """Try `new` (its angles set; for a digit joint j >= 0 equal to `cur` but in q[j]): check
    it, back it off to the first touch if it ends inside a solid, and say how it stands
    (FREE, TOUCH or TABLE)."""
    check(new, j, s, solid, table, has_table)
    c = classify(new, j, s.touch_tolerance, s.penetration_tolerance)
    if c == INSIDE and j >= 0 and s.keep_inside:
        # collisionModel = inside: the simulator's reflex keeps the step that enters the
        # object (`collisionRotate` blocks the joint, nothing is undone); the table still
        # stops it at the touch
        tg = smallest_gaps(new, j)[1]
        if tg >= -s.penetration_tolerance:
            return TABLE if tg <= s.touch_tolerance else TOUCH
    if c == INSIDE:
        bisect_to_touch(cur, new, j, s, solid, table, has_table)
        c = classify(new, j, s.touch_tolerance, s.penetration_tolerance)
        if j < 0 and c == FREE:  # the band was not met: stop at the last free posture
            c = TOUCH if smallest_gaps(new, j)[0] <= s.touch_tolerance else TABLE
    return c
