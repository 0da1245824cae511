"""Posture checks: a posture's frames and its segments' gaps to the object and the table.

The hand's segments are checked against the object (the arm never reaches it first), every
segment against the table; with collisionModel = points the arm's against the object too, as
the simulator's test has it. A ball about the hand gives one lower bound for all hand segments:
the signed distance is 1-Lipschitz, so the solid's distance from the ball's centre less its
radius bounds every hand capsule's gap. Segments provably farther than `cut` keep that bound
and no contact point (`ilgm.world.contact.capsule_gap`).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    HAND_SEGMENTS,
    IS_HAND,
    N_SEGMENTS,
    SEGMENT_RADIUS,
    SUBTREE_JOINTS,
    SUBTREE_N_JOINTS,
    SUBTREE_N_SEGMENTS,
    SUBTREE_SEGMENTS,
)
from ilgm.body.kinematics import all_frames, joint_frame, segment_ends
from ilgm.world.contact import capsule_gap
from ilgm.world.solids import signed_distance

THICKEST_HAND_SEGMENT = float(SEGMENT_RADIUS[HAND_SEGMENTS].max())


@nb.njit(cache=True, inline="always")
def object_gap(p, i, solid, cut, centreline, points):
    """Segment i's gap, surface point and normal against the object, into the posture: from
    its skin, or from its centre line (contactModel = centreline, the simulator's segments),
    or (`points`: collisionModel = points) as the simulator's collision test sees it."""
    if points:
        point_gap(p, i, solid)
        return
    a, b = p.seg_a, p.seg_b
    radius = 0.0 if centreline else SEGMENT_RADIUS[i]
    g, x0, x1, x2, n0, n1, n2, _ = capsule_gap(
        solid, a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2], radius, cut
    )
    p.object_gap[i] = g
    p.object_point[i, 0], p.object_point[i, 1], p.object_point[i, 2] = x0, x1, x2
    p.object_normal[i, 0], p.object_normal[i, 1], p.object_normal[i, 2] = n0, n1, n2


@nb.njit(cache=True, inline="always")
def point_gap(p, i, solid):
    """The simulator's collision test (`Object3d.segmentCollision`, `new_segmentCollision`:
    `inside` of a segment's distal end or of its middle): segment i's gap is the smaller
    signed distance of those two points, its surface point and inward normal that point's."""
    a, b = p.seg_a[i], p.seg_b[i]
    best, n0, n1, n2 = signed_distance(solid, b[0], b[1], b[2])
    x0, x1, x2 = b[0], b[1], b[2]
    m0, m1, m2 = 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]), 0.5 * (a[2] + b[2])
    d, k0, k1, k2 = signed_distance(solid, m0, m1, m2)
    if d < best:
        best, n0, n1, n2, x0, x1, x2 = d, k0, k1, k2, m0, m1, m2
    p.object_gap[i] = best
    p.object_point[i, 0] = x0 - best * n0
    p.object_point[i, 1] = x1 - best * n1
    p.object_point[i, 2] = x2 - best * n2
    p.object_normal[i, 0], p.object_normal[i, 1], p.object_normal[i, 2] = -n0, -n1, -n2


@nb.njit(cache=True, inline="always")
def table_gap(p, i, table, cut):
    a, b = p.seg_a, p.seg_b
    p.table_gap[i] = capsule_gap(
        table, a[i, 0], a[i, 1], a[i, 2], b[i, 0], b[i, 1], b[i, 2], SEGMENT_RADIUS[i], cut
    )[0]


@nb.njit(cache=True, inline="always")
def hand_ball(p):
    """A ball containing every hand capsule: (centre, radius)."""
    n = HAND_SEGMENTS.shape[0]
    c0 = c1 = c2 = 0.0
    for k in range(n):
        i = HAND_SEGMENTS[k]
        c0 += p.seg_a[i, 0] + p.seg_b[i, 0]
        c1 += p.seg_a[i, 1] + p.seg_b[i, 1]
        c2 += p.seg_a[i, 2] + p.seg_b[i, 2]
    c0, c1, c2 = c0 / (2 * n), c1 / (2 * n), c2 / (2 * n)
    r2 = 0.0
    for k in range(n):
        i = HAND_SEGMENTS[k]
        r2 = max(
            r2, (p.seg_a[i, 0] - c0) ** 2 + (p.seg_a[i, 1] - c1) ** 2 + (p.seg_a[i, 2] - c2) ** 2
        )
        r2 = max(
            r2, (p.seg_b[i, 0] - c0) ** 2 + (p.seg_b[i, 1] - c1) ** 2 + (p.seg_b[i, 2] - c2) ** 2
        )
    # relative slack for rounding
    return c0, c1, c2, np.sqrt(r2) * (1.0 + 1e-12) + 1e-9 + THICKEST_HAND_SEGMENT


@nb.njit(cache=True)
def check_body(p, solid, table, has_table, cut, centreline, points):
    """The whole posture p (its angles set): frames, segments, gaps (against the object from
    the segments' centre lines with `centreline`, from their distal ends and middles with
    `points`, the arm's segments then included)."""
    # array views: compiled once (jt_step and the body's Python API pass plain arrays)
    all_frames(p.q[:], p.rot[:], p.pos[:], p.trig[:], p.joint_offset[:], p.joint_axis[:])
    for i in range(N_SEGMENTS):
        segment_ends(p.rot, p.pos, i, p.seg_a, p.seg_b, p.segment_start, p.segment_end)
        p.object_gap[i] = np.inf
        p.table_gap[i] = np.inf
        for a in range(3):
            p.object_point[i, a] = 0.0
            p.object_normal[i, a] = 0.0
    c0, c1, c2, rad = hand_ball(p)
    bound = signed_distance(solid, c0, c1, c2)[0] - rad
    for k in range(HAND_SEGMENTS.shape[0]):
        i = HAND_SEGMENTS[k]
        if bound > cut:
            p.object_gap[i] = bound
        else:
            object_gap(p, i, solid, cut, centreline, points)
    if points:  # `Object3d.segmentCollision` tests every segment, the arm's too
        for i in range(N_SEGMENTS):
            if not IS_HAND[i]:
                point_gap(p, i, solid)
    if has_table:
        bound = signed_distance(table, c0, c1, c2)[0] - rad
        for i in range(N_SEGMENTS):
            if bound > cut and IS_HAND[i]:
                p.table_gap[i] = bound
            else:
                table_gap(p, i, table, cut)


@nb.njit(cache=True)
def contact_model_gaps(p, solid, cut, centreline):
    """The hand segments' object gaps again by the contact model (skin or centre line), the
    posture's frames as they are: after a movement steered by point gaps (collisionModel =
    points), the contacts are found as the contact model finds them."""
    for k in range(HAND_SEGMENTS.shape[0]):
        object_gap(p, HAND_SEGMENTS[k], solid, cut, centreline, False)


@nb.njit(cache=True)
def check_digit_joint(p, j, solid, table, has_table, cut, centreline, points):
    """Posture p after digit joint j alone moved (the rest already checked): only j's subtree
    is recomputed, to the same numbers a whole check would give."""
    for n in range(SUBTREE_N_JOINTS[j]):
        joint_frame(p.q, p.rot, p.pos, p.trig, SUBTREE_JOINTS[j, n], p.joint_offset, p.joint_axis)
    for n in range(SUBTREE_N_SEGMENTS[j]):
        i = SUBTREE_SEGMENTS[j, n]
        segment_ends(p.rot, p.pos, i, p.seg_a, p.seg_b, p.segment_start, p.segment_end)
        object_gap(p, i, solid, cut, centreline, points)
        if has_table:
            table_gap(p, i, table, cut)
