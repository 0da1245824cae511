"""The trial's changing record: a posture and what the world says of it.

A `Posture` holds the joint angles and everything computed from them: the joints' world
frames, the segments' capsule axes, and for each segment its gap to the object (with the
surface point and inward normal where it may touch) and its gap to the table. The movement
keeps two: the current posture and the one being tried (MuJoCo's mjData plays this role).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    N_JOINTS,
    N_SEGMENTS,
    SUBTREE_JOINTS,
    SUBTREE_N_JOINTS,
    SUBTREE_N_SEGMENTS,
    SUBTREE_SEGMENTS,
    hand_geometry,
)
from ilgm.world.solids import records

# How a posture stands against the world (classify).
FREE = 0  # no segment within touch tolerance
TOUCH = 1  # a segment touches the object
TABLE = 2  # a segment touches the table
INSIDE = 3  # a segment is deeper than the penetration tolerance in a solid

WHOLE_BODY = -1  # "every segment", where a digit joint's subtree could be named
# Compiled callers pass it as np.int64(WHOLE_BODY): a bare global is a Literal[int](-1) to
# numba, which would compile move, check and their callees a second time for it.


# A posture is a record (numpy structured type): compiled functions pass it as a pointer,
# without the reference counting that arrays and tuples of arrays cost on every call.
POSTURE = np.dtype(
    [
        ("q", np.float64, (N_JOINTS,)),  # joint angles, radians
        ("rot", np.float64, (N_JOINTS, 3, 3)),  # joint frames
        ("pos", np.float64, (N_JOINTS, 3)),  # joint origins
        ("trig", np.float64, (N_JOINTS, 3)),  # per joint: angle, its cosine and sine
        ("seg_a", np.float64, (N_SEGMENTS, 3)),  # segment capsule axis start
        ("seg_b", np.float64, (N_SEGMENTS, 3)),  # and end
        ("object_gap", np.float64, (N_SEGMENTS,)),  # skin to object (a lower bound where far)
        ("object_point", np.float64, (N_SEGMENTS, 3)),  # nearest surface point (if near)
        ("object_normal", np.float64, (N_SEGMENTS, 3)),  # inward surface normal there
        ("table_gap", np.float64, (N_SEGMENTS,)),  # skin to table (inf without a table)
        # the hand model's geometry (handModel; constant over a trial, never copied)
        ("joint_offset", np.float64, (N_JOINTS, 3)),
        ("joint_axis", np.float64, (N_JOINTS, 3)),
        ("segment_start", np.float64, (N_SEGMENTS, 3)),
        ("segment_end", np.float64, (N_SEGMENTS, 3)),
    ],
    align=True,
)


def new_postures(n: int = 2, hand: str = "ours") -> np.ndarray:
    """n postures (the current one and the one being tried) of a hand model, no cosines and
    sines yet."""
    g = hand_geometry(hand)
    p = records(POSTURE, n)
    p["trig"] = np.nan
    p["joint_offset"] = g.joint_offset
    p["joint_axis"] = g.joint_axis
    p["segment_start"] = g.segment_start
    p["segment_end"] = g.segment_end
    return p


@nb.njit(cache=True)
def accept(cur, new, j):
    """The tried posture becomes the current one: all of it (j = WHOLE_BODY) or what digit
    joint j moves."""
    if j < 0:
        copy_posture(cur, new)
    else:
        copy_subtree(cur, new, j)


@nb.njit(cache=True)
def copy_posture(dst, src):
    for j in range(N_JOINTS):
        dst.q[j] = src.q[j]
        for a in range(3):
            dst.pos[j, a] = src.pos[j, a]
            dst.trig[j, a] = src.trig[j, a]
            for b in range(3):
                dst.rot[j, a, b] = src.rot[j, a, b]
    for i in range(N_SEGMENTS):
        for a in range(3):
            dst.seg_a[i, a] = src.seg_a[i, a]
            dst.seg_b[i, a] = src.seg_b[i, a]
            dst.object_point[i, a] = src.object_point[i, a]
            dst.object_normal[i, a] = src.object_normal[i, a]
        dst.object_gap[i] = src.object_gap[i]
        dst.table_gap[i] = src.table_gap[i]
    # (element by element throughout: a slice assignment compiles numba's broadcasting and
    # its error messages once per field shape, seconds of the first start)


@nb.njit(cache=True)
def copy_subtree(dst, src, j):
    """Copy what digit joint j moves (its angle, its subtree's frames and segments) from src
    to dst: two postures that differ in j alone are then equal."""
    dst.q[j] = src.q[j]
    for n in range(SUBTREE_N_JOINTS[j]):
        k = SUBTREE_JOINTS[j, n]
        for a in range(3):
            dst.pos[k, a] = src.pos[k, a]
            dst.trig[k, a] = src.trig[k, a]
            for b in range(3):
                dst.rot[k, a, b] = src.rot[k, a, b]
    for n in range(SUBTREE_N_SEGMENTS[j]):
        i = SUBTREE_SEGMENTS[j, n]
        for a in range(3):
            dst.seg_a[i, a] = src.seg_a[i, a]
            dst.seg_b[i, a] = src.seg_b[i, a]
            dst.object_point[i, a] = src.object_point[i, a]
            dst.object_normal[i, a] = src.object_normal[i, a]
        dst.object_gap[i] = src.object_gap[i]
        dst.table_gap[i] = src.table_gap[i]


@nb.njit(cache=True, inline="always")
def smallest_gaps(p, j):
    """(smallest object gap, smallest table gap) over every segment (j = WHOLE_BODY) or over
    the segments digit joint j moves."""
    og = np.inf
    tg = np.inf
    if j < 0:
        for i in range(p.object_gap.shape[0]):
            og = min(og, p.object_gap[i])
            tg = min(tg, p.table_gap[i])
    else:
        for n in range(SUBTREE_N_SEGMENTS[j]):
            i = SUBTREE_SEGMENTS[j, n]
            og = min(og, p.object_gap[i])
            tg = min(tg, p.table_gap[i])
    return og, tg


@nb.njit(cache=True, inline="always")
def classify(p, j, touch_tolerance, penetration_tolerance):
    """FREE, TOUCH, TABLE or INSIDE for the segments of `smallest_gaps(p, j)`: a gap within
    touch_tolerance touches; deeper than penetration_tolerance is inside."""
    og, tg = smallest_gaps(p, j)
    if og < -penetration_tolerance or tg < -penetration_tolerance:
        return INSIDE
    if tg <= touch_tolerance:
        return TABLE
    if og <= touch_tolerance:
        return TOUCH
    return FREE
