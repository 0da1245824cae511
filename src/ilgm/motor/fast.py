"""Movement generation compiled whole: the fast twin of `ilgm.motor.movement.execute`.

`execute_fast` runs MG steps 1-7 (transport, approach, enclosure reflex, contact list, with the
automatic palm orientation of eqs. 21-23 and the push directions of D1) as ONE numba function
over plain arrays, and builds the `Trial` record once at the end. `movement.execute` stays the
readable reference and the test oracle: the kernel below follows it step for step (the same
order of operations, the same MotorSettings tolerances, the same bisection), so both give the
same contacts; tests/motor/test_fast.py checks it on thousands of random plans.

What differs, and why it does not change results:

- No BLAS. The reference's kernels use numpy matrix products, which numba hands to BLAS; here
  every product is written out. Postures agree to rounding (1e-12 units), far below every
  tolerance; the distance arithmetic itself (`_sdf`, `_segment_gap`) is the reference's
  (`ilgm.world.sdf`) term for term, so gaps at one posture agree bit for bit.
- Less work per posture check. Only comparisons of the gaps with the tolerances steer the
  movement (touch_tolerance, -penetration_tolerance); a gap's value matters only for a
  segment that touches. So a capsule provably farther than touch_tolerance (a lower bound from
  a bounding sphere, or from the golden-section search's bracket) is marked free without
  finishing its search; a capsule that may touch gets the reference's exact search.
  During the enclosure reflex only the moved digit's joints and segments are recomputed.
- The palm as a virtual finger (D10, `motor/virtual_palm.py`) is computed here too, so that
  `ilgm.trial_fast.run_trial_fast` makes one compiled call per trial plus the grasp error.

Compiled functions call only functions of this file: numba's on-disk cache is keyed on the
defining file alone, so a kernel that called another file's function could keep a stale copy.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    DIGITS,
    ELBOW_JOINT,
    FINGER_JOINTS,
    HAND_JOINT,
    HAND_SEGMENTS,
    JOINT_AXIS,
    JOINT_INDEX,
    JOINT_OFFSET,
    JOINT_PARENT,
    LOWER,
    N_JOINTS,
    N_SEGMENTS,
    PALM_SEGMENTS,
    SEGMENT_END,
    SEGMENT_JOINT,
    SEGMENT_NAMES,
    SEGMENT_RADIUS,
    SEGMENT_START,
    SEGMENTS,
    SHOULDER,
    UPPER,
    WRIST_JOINT,
    WRIST_JOINTS,
    arm_reach_length,
    check_posture,
    reach_target_point,
)
from ilgm.motor.movement import _CHAINS, _SUBTREE, DEFAULT_SETTINGS, MotorSettings
from ilgm.motor.plan import MotorPlan
from ilgm.motor.trial import Contact, Trial
from ilgm.world.scene import Scene
from ilgm.world.sdf import KIND_BOX, KIND_POLYTOPE

__all__ = ["STAT_NAMES", "execute_fast", "packed_scene", "trial_stats"]

# ---------------------------------------------------------------------------------------------
# The body as constant arrays (numba freezes module-level arrays into the compiled code).

_PARENT = JOINT_PARENT.copy()
_OFFSET = JOINT_OFFSET.copy()
_AXIS = JOINT_AXIS.copy()
_BASE = SHOULDER.copy()
_SEG_JOINT = SEGMENT_JOINT.copy()
_SEG_START = SEGMENT_START.copy()
_SEG_END = SEGMENT_END.copy()
_SEG_RADIUS = SEGMENT_RADIUS.copy()
_HAND_SEGS = HAND_SEGMENTS.copy()
_ARM = ARM_JOINTS.copy()
_WRIST = WRIST_JOINTS.copy()
_LO = LOWER.copy()
_HI = UPPER.copy()
_FINGERS = FINGER_JOINTS.copy()
_IS_PALM = np.zeros(N_SEGMENTS, dtype=np.bool_)
_IS_PALM[PALM_SEGMENTS] = True
_IS_HAND = np.zeros(N_SEGMENTS, dtype=np.bool_)
_IS_HAND[HAND_SEGMENTS] = True
_HAND_RMAX = float(SEGMENT_RADIUS[HAND_SEGMENTS].max())
_PITCH = JOINT_INDEX["wrist_pitch"]
_INDEX_MCP = JOINT_INDEX["index_mcp"]
_LITTLE_MCP = JOINT_INDEX["little_mcp"]
_HAND = HAND_JOINT
_ELBOW = ELBOW_JOINT
_WRIST_J = WRIST_JOINT
_NS = N_SEGMENTS
_NJ = N_JOINTS


def _descendants(j: int) -> list[int]:
    out = []
    for k in range(N_JOINTS):
        a = k
        while a >= 0 and a != j:
            a = int(JOINT_PARENT[a])
        if a == j:
            out.append(k)
    return out  # parents before children: joints are numbered so


def _padded(rows: list[list[int]], width: int) -> tuple[np.ndarray, np.ndarray]:
    arr = np.full((len(rows), width), -1, dtype=np.int64)
    n = np.zeros(len(rows), dtype=np.int64)
    for i, r in enumerate(rows):
        arr[i, : len(r)] = r
        n[i] = len(r)
    return arr, n


# For each digit joint: the segments it moves (movement._SUBTREE) and the joints whose frames
# it moves (itself and its descendants). Rows of other joints are empty.
_SUB_SEGS, _SUB_NSEG = _padded(
    [list(_SUBTREE[j]) if j in _SUBTREE else [] for j in range(N_JOINTS)], 4
)
_SUB_JOINTS, _SUB_NJ = _padded(
    [_descendants(j) if j in _SUBTREE else [] for j in range(N_JOINTS)], 4
)
# For each segment: the digit joints whose flexion moves it (movement._CHAINS, D1).
_CHAIN, _CHAIN_N = _padded([list(_CHAINS[i]) for i in range(N_SEGMENTS)], 4)

# Digits as groups of hand segments for the broad phase: the palm (metacarpals) and each
# digit's phalanges. _GROUP_OF[seg] is the group of a hand segment.
_GROUP_NAMES = ("palm", *DIGITS)
_GROUP_SEGS, _GROUP_N = _padded(
    [[i for i in HAND_SEGMENTS if SEGMENTS[i].digit == g] for g in _GROUP_NAMES], 4
)

# Outcome and reason codes the kernel returns (the Python wrapper turns them into text).
OUT_CONTACT = 0
OUT_NO_CONTACT = 1
OUT_TABLE = 2
WHY_TRANSPORT_TABLE = 0
WHY_APPROACH_TABLE = 1
WHY_NO_TOUCH = 2
WHY_ENCLOSURE_TABLE = 3
WHY_CLOSED = 4

# Counters of the work a trial does (`trial_stats`).
STAT_NAMES = (
    "full_checks",  # posture checks of the whole body (transport, approach, their bisection)
    "subtree_checks",  # checks of one digit joint's subtree (enclosure reflex, its bisection)
    "capsule_queries",  # capsule-solid queries asked
    "broad_phase_skips",  # of those, answered by a bounding sphere
    "searches",  # golden-section searches begun
    "searches_cut",  # of those, stopped early: the capsule is provably not touching
    "sdf_calls",  # signed-distance evaluations
    "steps",  # postures recorded
)
N_STATS = len(STAT_NAMES)
_ST_FULL, _ST_SUB, _ST_QUERY, _ST_BROAD, _ST_SEARCH, _ST_CUT, _ST_SDF, _ST_STEPS = range(N_STATS)

# ---------------------------------------------------------------------------------------------
# Signed distance and capsule queries: ilgm.world.sdf's arithmetic, term for term, without
# temporary arrays (scalars in, scalars out).


@nb.njit(cache=True)
def _sdf(kind, center, rot, planes, verts, faces, dims, x0, x1, x2):
    """(distance, outward normal) of world point x: `ilgm.world.sdf.sdf` without allocation."""
    d0 = x0 - center[0]
    d1 = x1 - center[1]
    d2 = x2 - center[2]
    lx = rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2
    ly = rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2
    lz = rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2
    n0 = 0.0
    n1 = 0.0
    n2 = 0.0
    if kind == KIND_POLYTOPE:
        best = -1e300
        kb = 0
        for k in range(planes.shape[0]):
            v = planes[k, 0] * lx + planes[k, 1] * ly + planes[k, 2] * lz - planes[k, 3]
            if v > best:
                best = v
                kb = k
        dist = best
        n0 = planes[kb, 0]
        n1 = planes[kb, 1]
        n2 = planes[kb, 2]
        if best > 0.0:
            px = lx - best * n0
            py = ly - best * n1
            pz = lz - best * n2
            inside = True
            nv = faces.shape[1]
            for e in range(nv):
                ia = faces[kb, e]
                ib = faces[kb, (e + 1) % nv]
                ex = verts[ib, 0] - verts[ia, 0]
                ey = verts[ib, 1] - verts[ia, 1]
                ez = verts[ib, 2] - verts[ia, 2]
                wx = px - verts[ia, 0]
                wy = py - verts[ia, 1]
                wz = pz - verts[ia, 2]
                cx = ey * wz - ez * wy
                cy = ez * wx - ex * wz
                cz = ex * wy - ey * wx
                if cx * n0 + cy * n1 + cz * n2 < 0.0:
                    inside = False
                    break
            if not inside:
                best_d2 = 1e300
                bx = 0.0
                by = 0.0
                bz = 0.0
                for f in range(faces.shape[0]):
                    for e in range(nv):
                        ia = faces[f, e]
                        ib = faces[f, (e + 1) % nv]
                        if ia > ib:
                            continue
                        ax_ = verts[ia, 0]
                        ay_ = verts[ia, 1]
                        az_ = verts[ia, 2]
                        ex = verts[ib, 0] - ax_
                        ey = verts[ib, 1] - ay_
                        ez = verts[ib, 2] - az_
                        t = ((lx - ax_) * ex + (ly - ay_) * ey + (lz - az_) * ez) / (
                            ex * ex + ey * ey + ez * ez
                        )
                        t = min(1.0, max(0.0, t))
                        cx = ax_ + t * ex
                        cy = ay_ + t * ey
                        cz = az_ + t * ez
                        dd = (lx - cx) ** 2 + (ly - cy) ** 2 + (lz - cz) ** 2
                        if dd < best_d2:
                            best_d2 = dd
                            bx = cx
                            by = cy
                            bz = cz
                dist = np.sqrt(best_d2)
                n0 = (lx - bx) / dist
                n1 = (ly - by) / dist
                n2 = (lz - bz) / dist
    elif kind == KIND_BOX:
        q0 = abs(lx) - dims[0]
        q1 = abs(ly) - dims[1]
        q2 = abs(lz) - dims[2]
        m0 = max(q0, 0.0)
        m1 = max(q1, 0.0)
        m2 = max(q2, 0.0)
        outside = np.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
        if outside > 0.0:
            dist = outside
            n0 = np.sign(lx) * m0 / outside
            n1 = np.sign(ly) * m1 / outside
            n2 = np.sign(lz) * m2 / outside
        else:
            if q0 >= q1 and q0 >= q2:
                dist = q0
                n0 = 1.0 if lx >= 0 else -1.0
            elif q1 >= q2:
                dist = q1
                n1 = 1.0 if ly >= 0 else -1.0
            else:
                dist = q2
                n2 = 1.0 if lz >= 0 else -1.0
    else:
        rad = np.sqrt(ly * ly + lz * lz)
        if rad > 1e-12:
            ry = ly / rad
            rz = lz / rad
        else:
            ry = 1.0
            rz = 0.0
        dr = rad - dims[0]
        dx = abs(lx) - dims[1]
        sx = 1.0 if lx >= 0 else -1.0
        if dr > 0.0 and dx > 0.0:
            dist = np.sqrt(dr * dr + dx * dx)
            n0 = sx * dx / dist
            n1 = ry * dr / dist
            n2 = rz * dr / dist
        elif dr > dx:
            dist = dr
            n1 = ry
            n2 = rz
        else:
            dist = dx
            n0 = sx
    w0 = rot[0, 0] * n0 + rot[0, 1] * n1 + rot[0, 2] * n2
    w1 = rot[1, 0] * n0 + rot[1, 1] * n1 + rot[1, 2] * n2
    w2 = rot[2, 0] * n0 + rot[2, 1] * n1 + rot[2, 2] * n2
    return dist, w0, w1, w2


@nb.njit(cache=True)
def _segment_gap(a0, a1, a2, b0, b1, b2, radius, kind, center, rot, planes, verts, faces, dims,
                 cut, stats):
    """`ilgm.world.sdf.segment_gap` (gap, surface point, inward normal), plus an early stop.

    With `cut` finite the search stops as soon as the gap is provably above `cut` (convexity
    and the 1-Lipschitz distance bound the minimum from below), returning (that lower bound,
    flag 1). Otherwise (flag 0) it returns exactly what the reference returns."""
    e0 = b0 - a0
    e1 = b1 - a1
    e2 = b2 - a2
    m0 = 0.5 * (a0 + b0)
    m1 = 0.5 * (a1 + b1)
    m2 = 0.5 * (a2 + b2)
    half = 0.5 * np.sqrt(0.0 + e0 * e0 + e1 * e1 + e2 * e2)
    stats[_ST_SDF] += 1
    dmid, nm0, nm1, nm2 = _sdf(kind, center, rot, planes, verts, faces, dims, m0, m1, m2)
    if dmid - half - radius > cut:
        # provably clear of `cut` (1-Lipschitz bound): no search
        return dmid - half - radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
    if dmid - half - radius > 5.0:
        # the reference's 1-Lipschitz skip, with its returned values
        g = dmid - half - radius
        return g, m0 - dmid * nm0, m1 - dmid * nm1, m2 - dmid * nm2, -nm0, -nm1, -nm2, 0
    stats[_ST_SEARCH] += 1
    length = 2.0 * half
    invphi = 0.6180339887498949
    lo = 0.0
    hi = 1.0
    c = hi - invphi * (hi - lo)
    d = lo + invphi * (hi - lo)
    fc, _, _, _ = _sdf(kind, center, rot, planes, verts, faces, dims,
                       a0 + c * e0, a1 + c * e1, a2 + c * e2)
    fd, _, _, _ = _sdf(kind, center, rot, planes, verts, faces, dims,
                       a0 + d * e0, a1 + d * e1, a2 + d * e2)
    stats[_ST_SDF] += 2
    for _ in range(22):
        if cut < 1e300:
            # Lower bound on min f over [0, 1]: the minimiser lies in [lo, hi] (f is convex)
            # and f is length-Lipschitz in t; from c and d: on [lo, c] f >= fc - L (c - lo),
            # on [d, hi] f >= fd - L (hi - d), on [c, d] f >= (fc + fd - L (d - c)) / 2.
            lb = min(fc - length * (c - lo), fd - length * (hi - d),
                     0.5 * (fc + fd - length * (d - c)))
            if lb - radius > cut:
                stats[_ST_CUT] += 1
                return lb - radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1
        if fc < fd:
            hi = d
            d = c
            fd = fc
            c = hi - invphi * (hi - lo)
            fc, _, _, _ = _sdf(kind, center, rot, planes, verts, faces, dims,
                               a0 + c * e0, a1 + c * e1, a2 + c * e2)
        else:
            lo = c
            c = d
            fc = fd
            d = lo + invphi * (hi - lo)
            fd, _, _, _ = _sdf(kind, center, rot, planes, verts, faces, dims,
                               a0 + d * e0, a1 + d * e1, a2 + d * e2)
        stats[_ST_SDF] += 1
    t = 0.5 * (lo + hi)
    best_t = t
    best, nb0, nb1, nb2 = _sdf(kind, center, rot, planes, verts, faces, dims,
                               a0 + t * e0, a1 + t * e1, a2 + t * e2)
    fe, ne0, ne1, ne2 = _sdf(kind, center, rot, planes, verts, faces, dims, a0 + 0.0 * e0,
                             a1 + 0.0 * e1, a2 + 0.0 * e2)
    if fe < best:
        best = fe
        nb0 = ne0
        nb1 = ne1
        nb2 = ne2
        best_t = 0.0
    fe, ne0, ne1, ne2 = _sdf(kind, center, rot, planes, verts, faces, dims, a0 + 1.0 * e0,
                             a1 + 1.0 * e1, a2 + 1.0 * e2)
    if fe < best:
        best = fe
        nb0 = ne0
        nb1 = ne1
        nb2 = ne2
        best_t = 1.0
    stats[_ST_SDF] += 3
    x0 = a0 + best_t * e0
    x1 = a1 + best_t * e1
    x2 = a2 + best_t * e2
    return (best - radius, x0 - best * nb0, x1 - best * nb1, x2 - best * nb2, -nb0, -nb1, -nb2,
            0)


# ---------------------------------------------------------------------------------------------
# Kinematics into a pool of posture slots. A slot holds one posture's joint angles, frames,
# segment endpoints and gaps: (Q, R, P, SG, OG, OP, ON, TG), the first index the slot.


@nb.njit(cache=True, inline="always")
def _frame(q, j, R, P, s):
    """Joint j's world frame in slot s from its parent's (`kinematics._fk`'s formulas)."""
    x = _AXIS[j, 0]
    y = _AXIS[j, 1]
    z = _AXIS[j, 2]
    c = np.cos(q[j])
    sn = np.sin(q[j])
    t = 1.0 - c
    m00 = t * x * x + c
    m01 = t * x * y - sn * z
    m02 = t * x * z + sn * y
    m10 = t * x * y + sn * z
    m11 = t * y * y + c
    m12 = t * y * z - sn * x
    m20 = t * x * z - sn * y
    m21 = t * y * z + sn * x
    m22 = t * z * z + c
    p = _PARENT[j]
    if p < 0:
        for a in range(3):
            P[s, j, a] = _BASE[a] + _OFFSET[j, a]
        R[s, j, 0, 0] = m00
        R[s, j, 0, 1] = m01
        R[s, j, 0, 2] = m02
        R[s, j, 1, 0] = m10
        R[s, j, 1, 1] = m11
        R[s, j, 1, 2] = m12
        R[s, j, 2, 0] = m20
        R[s, j, 2, 1] = m21
        R[s, j, 2, 2] = m22
    else:
        for a in range(3):
            r0 = R[s, p, a, 0]
            r1 = R[s, p, a, 1]
            r2 = R[s, p, a, 2]
            P[s, j, a] = P[s, p, a] + r0 * _OFFSET[j, 0] + r1 * _OFFSET[j, 1] + r2 * _OFFSET[j, 2]
            R[s, j, a, 0] = r0 * m00 + r1 * m10 + r2 * m20
            R[s, j, a, 1] = r0 * m01 + r1 * m11 + r2 * m21
            R[s, j, a, 2] = r0 * m02 + r1 * m12 + r2 * m22


@nb.njit(cache=True, inline="always")
def _segment_ends(i, R, P, SG, s):
    j = _SEG_JOINT[i]
    for a in range(3):
        SG[s, i, 0, a] = (
            P[s, j, a]
            + R[s, j, a, 0] * _SEG_START[i, 0]
            + R[s, j, a, 1] * _SEG_START[i, 1]
            + R[s, j, a, 2] * _SEG_START[i, 2]
        )
        SG[s, i, 1, a] = (
            P[s, j, a]
            + R[s, j, a, 0] * _SEG_END[i, 0]
            + R[s, j, a, 1] * _SEG_END[i, 1]
            + R[s, j, a, 2] * _SEG_END[i, 2]
        )


@nb.njit(cache=True, inline="always")
def _query(s, i, SG, solid, cut, stats):
    kind, center, rot, planes, verts, faces, dims = solid
    stats[_ST_QUERY] += 1
    return _segment_gap(
        SG[s, i, 0, 0], SG[s, i, 0, 1], SG[s, i, 0, 2], SG[s, i, 1, 0], SG[s, i, 1, 1],
        SG[s, i, 1, 2], _SEG_RADIUS[i], kind, center, rot, planes, verts, faces, dims, cut,
        stats,
    )


@nb.njit(cache=True)
def _object_gap(s, i, pool, obj, cut, stats):
    Q, R, P, SG, OG, OP, ON, TG = pool
    g, p0, p1, p2, n0, n1, n2, _ = _query(s, i, SG, obj, cut, stats)
    OG[s, i] = g
    OP[s, i, 0] = p0
    OP[s, i, 1] = p1
    OP[s, i, 2] = p2
    ON[s, i, 0] = n0
    ON[s, i, 1] = n1
    ON[s, i, 2] = n2


@nb.njit(cache=True)
def _hand_ball_clear(s, pool, solid, cut, stats):
    """Whether the sphere around all hand segments is provably farther than `cut` from the
    solid (then so is every hand capsule: the distance is 1-Lipschitz). Returns the bound."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    c0 = 0.0
    c1 = 0.0
    c2 = 0.0
    nh = _HAND_SEGS.shape[0]
    for k in range(nh):
        i = _HAND_SEGS[k]
        c0 += SG[s, i, 0, 0] + SG[s, i, 1, 0]
        c1 += SG[s, i, 0, 1] + SG[s, i, 1, 1]
        c2 += SG[s, i, 0, 2] + SG[s, i, 1, 2]
    c0 /= 2 * nh
    c1 /= 2 * nh
    c2 /= 2 * nh
    r2 = 0.0
    for k in range(nh):
        i = _HAND_SEGS[k]
        for e in range(2):
            d = (SG[s, i, e, 0] - c0) ** 2 + (SG[s, i, e, 1] - c1) ** 2 + (SG[s, i, e, 2] - c2) ** 2
            if d > r2:
                r2 = d
    kind, center, rot, planes, verts, faces, dims = solid
    stats[_ST_SDF] += 1
    dist, _, _, _ = _sdf(kind, center, rot, planes, verts, faces, dims, c0, c1, c2)
    # slack for rounding, and the thickest hand capsule
    bound = dist - np.sqrt(r2) * (1.0 + 1e-12) - 1e-9 - _HAND_RMAX
    return bound > cut, bound


@nb.njit(cache=True)
def _check_full(s, q, pool, obj, has_table, tab, cut, stats):
    """The whole posture q into slot s (`movement._World.check` without `moved`)."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    stats[_ST_FULL] += 1
    for j in range(_NJ):
        Q[s, j] = q[j]
    for j in range(_NJ):
        _frame(q, j, R, P, s)
    for i in range(_NS):
        _segment_ends(i, R, P, SG, s)
        OG[s, i] = np.inf
        TG[s, i] = np.inf
        for a in range(3):
            OP[s, i, a] = 0.0
            ON[s, i, a] = 0.0
    clear, bound = _hand_ball_clear(s, pool, obj, cut, stats)
    if clear:
        stats[_ST_BROAD] += _HAND_SEGS.shape[0]
        for k in range(_HAND_SEGS.shape[0]):
            OG[s, _HAND_SEGS[k]] = bound
    else:
        for k in range(_HAND_SEGS.shape[0]):
            _object_gap(s, _HAND_SEGS[k], pool, obj, cut, stats)
    if has_table:
        clear, bound = _hand_ball_clear(s, pool, tab, cut, stats)
        for i in range(_NS):
            if clear and _IS_HAND[i]:
                stats[_ST_BROAD] += 1
                TG[s, i] = bound
            else:
                TG[s, i] = _query(s, i, SG, tab, cut, stats)[0]


@nb.njit(cache=True)
def _copy_slot(src, dst, pool):
    Q, R, P, SG, OG, OP, ON, TG = pool
    Q[dst] = Q[src]
    R[dst] = R[src]
    P[dst] = P[src]
    SG[dst] = SG[src]
    OG[dst] = OG[src]
    OP[dst] = OP[src]
    ON[dst] = ON[src]
    TG[dst] = TG[src]


@nb.njit(cache=True)
def _check_sub(s, q, j, base, pool, obj, has_table, tab, cut, stats):
    """Posture q, which differs from slot `base` only in digit joint j, into slot s: only j's
    subtree is recomputed, the other segments keep base's gaps (`_World.check(q, moved, base)`).
    """
    Q, R, P, SG, OG, OP, ON, TG = pool
    stats[_ST_SUB] += 1
    if s != base:
        _copy_slot(base, s, pool)
    for k in range(_NJ):
        Q[s, k] = q[k]
    for k in range(_SUB_NJ[j]):
        _frame(q, _SUB_JOINTS[j, k], R, P, s)
    for k in range(_SUB_NSEG[j]):
        i = _SUB_SEGS[j, k]
        _segment_ends(i, R, P, SG, s)
        _object_gap(s, i, pool, obj, cut, stats)
        if has_table:
            TG[s, i] = _query(s, i, SG, tab, cut, stats)[0]


_FREE = 0
_TOUCH = 1
_TABLE = 2
_INSIDE = 3


@nb.njit(cache=True)
def _check(s, q, j, base, pool, obj, has_table, tab, cut, stats):
    if j < 0:
        _check_full(s, q, pool, obj, has_table, tab, cut, stats)
    else:
        _check_sub(s, q, j, base, pool, obj, has_table, tab, cut, stats)


@nb.njit(cache=True)
def _worst(s, pool, j):
    """(smallest object gap, smallest table gap) over all segments (j < 0) or j's subtree."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    og = np.inf
    tg = np.inf
    if j < 0:
        for i in range(_NS):
            og = min(og, OG[s, i])
            tg = min(tg, TG[s, i])
    else:
        for k in range(_SUB_NSEG[j]):
            i = _SUB_SEGS[j, k]
            og = min(og, OG[s, i])
            tg = min(tg, TG[s, i])
    return og, tg


@nb.njit(cache=True)
def _classify(s, pool, j, tt, pt):
    og, tg = _worst(s, pool, j)
    if og < -pt or tg < -pt:
        return _INSIDE
    if tg <= tt:
        return _TABLE
    if og <= tt:
        return _TOUCH
    return _FREE


@nb.njit(cache=True)
def _bisect(free, hit, j, pool, qa, qb, qm, nbis, tt, pt, obj, has_table, tab, cut, stats):
    """`movement._bisect`: back the step from slot `free` to slot `hit` off to the first
    touch; the result lands in slot `hit`."""
    Q = pool[0]
    for k in range(_NJ):
        qa[k] = Q[free, k]
        qb[k] = Q[hit, k]
    for _ in range(nbis):
        for k in range(_NJ):
            qm[k] = 0.5 * (qa[k] + qb[k])
        _check(hit, qm, j, free, pool, obj, has_table, tab, cut, stats)
        c = _classify(hit, pool, j, tt, pt)
        if c == _INSIDE:
            for k in range(_NJ):
                qb[k] = qm[k]
        elif c == _FREE:
            for k in range(_NJ):
                qa[k] = qm[k]
        else:
            return
    # the band was not hit: the last free posture
    _check(hit, qa, j, free, pool, obj, has_table, tab, cut, stats)


@nb.njit(cache=True)
def _jt_step(s, pool, target, eff_joint, eff_local, max_step, qn):
    """`ik.jt_step` from slot s's posture (its frames are already there) into qn; returns the
    error before the step."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    p = np.empty(3)
    for a in range(3):
        p[a] = (
            P[s, eff_joint, a]
            + R[s, eff_joint, a, 0] * eff_local[0]
            + R[s, eff_joint, a, 1] * eff_local[1]
            + R[s, eff_joint, a, 2] * eff_local[2]
        )
    e0 = target[0] - p[0]
    e1 = target[1] - p[1]
    e2 = target[2] - p[2]
    err = np.sqrt(e0**2 + e1**2 + e2**2)
    na = _ARM.shape[0]
    jac = np.empty((3, na))
    for c in range(na):
        j = _ARM[c]
        w0 = R[s, j, 0, 0] * _AXIS[j, 0] + R[s, j, 0, 1] * _AXIS[j, 1] + R[s, j, 0, 2] * _AXIS[j, 2]
        w1 = R[s, j, 1, 0] * _AXIS[j, 0] + R[s, j, 1, 1] * _AXIS[j, 1] + R[s, j, 1, 2] * _AXIS[j, 2]
        w2 = R[s, j, 2, 0] * _AXIS[j, 0] + R[s, j, 2, 1] * _AXIS[j, 1] + R[s, j, 2, 2] * _AXIS[j, 2]
        d0 = p[0] - P[s, j, 0]
        d1 = p[1] - P[s, j, 1]
        d2 = p[2] - P[s, j, 2]
        jac[0, c] = w1 * d2 - w2 * d1
        jac[1, c] = w2 * d0 - w0 * d2
        jac[2, c] = w0 * d1 - w1 * d0
    g = np.empty(na)
    for c in range(na):
        g[c] = jac[0, c] * e0 + jac[1, c] * e1 + jac[2, c] * e2
    jg0 = 0.0
    jg1 = 0.0
    jg2 = 0.0
    for c in range(na):
        jg0 += jac[0, c] * g[c]
        jg1 += jac[1, c] * g[c]
        jg2 += jac[2, c] * g[c]
    den = jg0**2 + jg1**2 + jg2**2
    for k in range(_NJ):
        qn[k] = Q[s, k]
    if den <= 1e-300:
        return err
    eta = (e0 * jg0 + e1 * jg1 + e2 * jg2) / den
    biggest = 0.0
    for c in range(na):
        g[c] = eta * g[c]
        biggest = max(biggest, abs(g[c]))
    if biggest > max_step:
        for c in range(na):
            g[c] = g[c] * (max_step / biggest)
    for c in range(na):
        j = _ARM[c]
        val = qn[j] + g[c]
        if val < _LO[j]:
            val = _LO[j]
        elif val > _HI[j]:
            val = _HI[j]
        qn[j] = val
    return err


@nb.njit(cache=True)
def _norm3(x0, x1, x2):
    return np.sqrt(x0 * x0 + x1 * x1 + x2 * x2)


@nb.njit(cache=True)
def _auto_palm_pitch(s, pool, o):
    """`movement._auto_palm_pitch`: eqs. 21-23 through the extension/flexion joint."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    pk = P[s, _LITTLE_MCP]
    ix = P[s, _INDEX_MCP]
    wr = P[s, _WRIST_J]
    el = P[s, _ELBOW]
    u0 = pk[0] - ix[0]
    u1 = pk[1] - ix[1]
    u2 = pk[2] - ix[2]
    v0 = wr[0] - ix[0]
    v1 = wr[1] - ix[1]
    v2 = wr[2] - ix[2]
    # the paper's left-handed cross product: the coordinate formula negated (eq. 21)
    x0 = -(u1 * v2 - u2 * v1)
    x1 = -(u2 * v0 - u0 * v2)
    x2 = -(u0 * v1 - u1 * v0)
    nx = _norm3(x0, x1, x2)
    x0 /= nx
    x1 /= nx
    x2 /= nx
    y0 = wr[0] - el[0]
    y1 = wr[1] - el[1]
    y2 = wr[2] - el[2]
    ny = _norm3(y0, y1, y2)
    y0 /= ny
    y1 /= ny
    y2 /= ny
    d0 = o[0] - ix[0]  # eq. 22
    d1 = o[1] - ix[1]
    d2 = o[2] - ix[2]
    xd = x0 * d0 + x1 * d1 + x2 * d2
    yd = y0 * d0 + y1 * d1 + y2 * d2
    p0 = xd * x0 + yd * y0
    p1 = xd * x1 + yd * y1
    p2 = xd * x2 + yd * y2
    nrm = _norm3(p0, p1, p2)
    pitch = Q[s, _PITCH]
    if nrm < 1e-12:
        return pitch
    phi = -np.arccos(min(1.0, max(-1.0, (p0 * x0 + p1 * x1 + p2 * x2) / nrm)))  # eq. 23
    if phi == 0.0:
        return pitch
    a0 = R[s, _PITCH, 0, 0] * _AXIS[_PITCH, 0] + R[s, _PITCH, 0, 1] * _AXIS[_PITCH, 1] + R[
        s, _PITCH, 0, 2] * _AXIS[_PITCH, 2]
    a1 = R[s, _PITCH, 1, 0] * _AXIS[_PITCH, 0] + R[s, _PITCH, 1, 1] * _AXIS[_PITCH, 1] + R[
        s, _PITCH, 1, 2] * _AXIS[_PITCH, 2]
    a2 = R[s, _PITCH, 2, 0] * _AXIS[_PITCH, 0] + R[s, _PITCH, 2, 1] * _AXIS[_PITCH, 1] + R[
        s, _PITCH, 2, 2] * _AXIS[_PITCH, 2]
    # turn in the sense that brings X toward d_prj: dX/dpitch = axis x X
    c0 = a1 * x2 - a2 * x1
    c1 = a2 * x0 - a0 * x2
    c2 = a0 * x1 - a1 * x0
    sign = 1.0 if c0 * p0 + c1 * p1 + c2 * p2 >= 0 else -1.0
    return min(max(pitch - sign * phi, _LO[_PITCH]), _HI[_PITCH])


@nb.njit(cache=True)
def _record(s, pool, phase, path_q, path_phase, path_rot, n):
    Q, R = pool[0], pool[1]
    for k in range(_NJ):
        path_q[n, k] = Q[s, k]
    path_phase[n] = phase
    for a in range(3):
        for b in range(3):
            path_rot[n, a, b] = R[s, _HAND, a, b]
    return n + 1


@nb.njit(cache=True)
def _set_wrist(qn, s, pool, step, auto_palm, o, wr, w0, wrist_steps):
    if auto_palm:
        qn[_PITCH] = _auto_palm_pitch(s, pool, o)
    else:
        frac = min(1.0, step / wrist_steps)
        for k in range(3):
            qn[_WRIST[k]] = w0[k] + (wr[k] - w0[k]) * frac


@nb.njit(cache=True)
def _push_direction(s, pool, seg, out):
    """`movement.push_direction` (PUSH_MODEL "digit") into out[0:3]."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    if _IS_PALM[seg]:
        for a in range(3):
            out[a] = -R[s, _HAND, a, 1]  # the palm normal, hand frame's -y
        return
    d0 = 0.0
    d1 = 0.0
    d2 = 0.0
    for k in range(_CHAIN_N[seg]):
        j = _CHAIN[seg, k]
        w0 = R[s, j, 0, 0] * _AXIS[j, 0] + R[s, j, 0, 1] * _AXIS[j, 1] + R[s, j, 0, 2] * _AXIS[j, 2]
        w1 = R[s, j, 1, 0] * _AXIS[j, 0] + R[s, j, 1, 1] * _AXIS[j, 1] + R[s, j, 1, 2] * _AXIS[j, 2]
        w2 = R[s, j, 2, 0] * _AXIS[j, 0] + R[s, j, 2, 1] * _AXIS[j, 1] + R[s, j, 2, 2] * _AXIS[j, 2]
        r0 = OP[s, seg, 0] - P[s, j, 0]
        r1 = OP[s, seg, 1] - P[s, j, 1]
        r2 = OP[s, seg, 2] - P[s, j, 2]
        d0 += w1 * r2 - w2 * r1
        d1 += w2 * r0 - w0 * r2
        d2 += w0 * r1 - w1 * r0
    n = _norm3(d0, d1, d2)
    if n < 1e-12:
        for a in range(3):
            out[a] = ON[s, seg, a]
        return
    out[0] = d0 / n
    out[1] = d1 / n
    out[2] = d2 / n


@nb.njit(cache=True)
def _execute(q0, via, o, v, wr, w0, auto_palm, eff_joint, eff_local, fl, it, obj, has_table,
             tab, cap, stats):
    """MG steps 1-7 (`movement.execute`); see `execute_kernel` for the arguments."""
    via_tol, app_step, max_step, enc_step, tt, pt = fl[0], fl[1], fl[2], fl[3], fl[4], fl[5]
    max_transport, wrist_steps, enc_iter, nbis = it[0], it[1], it[2], it[3]
    # Only comparisons with the tolerances steer the movement: a capsule provably above
    # touch_tolerance need not be measured exactly (the margin dwarfs rounding).
    cut = tt + 1e-6
    pool = (
        np.empty((2, _NJ)),
        np.empty((2, _NJ, 3, 3)),
        np.empty((2, _NJ, 3)),
        np.empty((2, _NS, 2, 3)),
        np.empty((2, _NS)),
        np.empty((2, _NS, 3)),
        np.empty((2, _NS, 3)),
        np.empty((2, _NS)),
    )
    qa = np.empty(_NJ)
    qb = np.empty(_NJ)
    qm = np.empty(_NJ)
    qn = np.empty(_NJ)
    path_q = np.empty((cap, _NJ))
    path_phase = np.empty(cap, dtype=np.int8)
    path_rot = np.empty((cap, 3, 3))
    cur = 0
    new = 1
    _check(cur, q0, -1, cur, pool, obj, has_table, tab, cut, stats)
    n = _record(cur, pool, 0, path_q, path_phase, path_rot, 0)

    # MG step 2: transport to the via point.
    step = 0
    via_reached = False
    err = np.inf
    event = _FREE
    for _ in range(max_transport):
        err = _jt_step(cur, pool, via, eff_joint, eff_local, max_step, qn)
        if err < via_tol:
            via_reached = True
            break
        step += 1
        _set_wrist(qn, cur, pool, step, auto_palm, o, wr, w0, wrist_steps)
        # move(): check, bisect back if inside
        _check(new, qn, -1, cur, pool, obj, has_table, tab, cut, stats)
        event = _classify(new, pool, -1, tt, pt)
        if event == _INSIDE:
            _bisect(cur, new, -1, pool, qa, qb, qm, nbis, tt, pt, obj, has_table, tab, cut,
                    stats)
            event = _classify(new, pool, -1, tt, pt)
            if event == _FREE:
                event = _TOUCH if _worst(new, pool, -1)[0] <= tt else _TABLE
        cur, new = new, cur
        n = _record(cur, pool, 0, path_q, path_phase, path_rot, n)
        if event != _FREE:
            break
    via_res = err
    dist = np.nan
    outcome = OUT_CONTACT
    why = WHY_CLOSED
    if event == _TABLE:
        outcome = OUT_TABLE
        why = WHY_TRANSPORT_TABLE
    elif event == _FREE:
        # MG step 3: approach from the via point toward o, fingers flexing at rate v.
        P, R = pool[2], pool[1]
        p0 = np.empty(3)
        for a in range(3):
            p0[a] = (
                P[cur, eff_joint, a]
                + R[cur, eff_joint, a, 0] * eff_local[0]
                + R[cur, eff_joint, a, 1] * eff_local[1]
                + R[cur, eff_joint, a, 2] * eff_local[2]
            )
        n_app = max(1, int(np.ceil(_norm3(o[0] - p0[0], o[1] - p0[1], o[2] - p0[2]) / app_step)))
        nf = _FINGERS.shape[0]
        q_f0 = np.empty(nf)
        for k in range(nf):
            q_f0[k] = pool[0][cur, _FINGERS[k]]
        target = np.empty(3)
        for k in range(1, n_app + 1):
            frac = k / n_app
            for a in range(3):
                target[a] = p0[a] + (o[a] - p0[a]) * frac
            _jt_step(cur, pool, target, eff_joint, eff_local, max_step, qn)
            step += 1
            _set_wrist(qn, cur, pool, step, auto_palm, o, wr, w0, wrist_steps)
            for f in range(nf):
                jf = _FINGERS[f]
                qn[jf] = q_f0[f] + (_HI[jf] * v - q_f0[f]) * frac
            _check(new, qn, -1, cur, pool, obj, has_table, tab, cut, stats)
            event = _classify(new, pool, -1, tt, pt)
            if event == _INSIDE:
                _bisect(cur, new, -1, pool, qa, qb, qm, nbis, tt, pt, obj, has_table, tab, cut,
                        stats)
                event = _classify(new, pool, -1, tt, pt)
                if event == _FREE:
                    event = _TOUCH if _worst(new, pool, -1)[0] <= tt else _TABLE
            cur, new = new, cur
            n = _record(cur, pool, 1, path_q, path_phase, path_rot, n)
            if event != _FREE:
                break
        if event == _TABLE:
            outcome = OUT_TABLE
            why = WHY_APPROACH_TABLE
        elif event == _FREE:
            P, R = pool[2], pool[1]
            pe = np.empty(3)
            for a in range(3):
                pe[a] = (
                    P[cur, eff_joint, a]
                    + R[cur, eff_joint, a, 0] * eff_local[0]
                    + R[cur, eff_joint, a, 1] * eff_local[1]
                    + R[cur, eff_joint, a, 2] * eff_local[2]
                )
            dist = _norm3(pe[0] - o[0], pe[1] - o[1], pe[2] - o[2])
            outcome = OUT_NO_CONTACT
            why = WHY_NO_TOUCH
    if outcome == OUT_CONTACT:
        # MG step 5: the enclosure reflex.
        table_touched = False
        stopped = np.zeros(_NJ, dtype=np.bool_)
        nf = _FINGERS.shape[0]
        for _ in range(enc_iter):
            moved = False
            for f in range(nf):
                j = _FINGERS[f]
                if stopped[j]:
                    continue
                og, tg = _worst(cur, pool, j)
                if og <= tt or tg <= tt:
                    stopped[j] = True
                    continue
                Q = pool[0]
                for k in range(_NJ):
                    qn[k] = Q[cur, k]
                qn[j] = min(qn[j] + enc_step, _HI[j])
                _check(new, qn, j, cur, pool, obj, has_table, tab, cut, stats)
                c = _classify(new, pool, j, tt, pt)
                if c == _INSIDE:
                    _bisect(cur, new, j, pool, qa, qb, qm, nbis, tt, pt, obj, has_table, tab,
                            cut, stats)
                    c = _classify(new, pool, j, tt, pt)
                cur, new = new, cur
                moved = True
                if c == _TABLE:
                    table_touched = True
                if c != _FREE or qn[j] >= _HI[j]:
                    stopped[j] = True
            if moved:
                n = _record(cur, pool, 2, path_q, path_phase, path_rot, n)
            done = True
            for f in range(nf):
                if not stopped[_FINGERS[f]]:
                    done = False
                    break
            if done:
                break
        if table_touched or _worst(cur, pool, -1)[1] <= tt:
            outcome = OUT_TABLE
            why = WHY_ENCLOSURE_TABLE
    stats[_ST_STEPS] += n
    return cur, pool, outcome, why, via_reached, via_res, dist, n, path_q, path_phase, path_rot


@nb.njit(cache=True)
def _finish(cur, pool, outcome, tt):
    """The table-hit mask, the contact list (MG step 6) and the palm frame of slot cur."""
    Q, R, P, SG, OG, OP, ON, TG = pool
    table_hit = np.zeros(_NS, dtype=np.bool_)
    for i in range(_NS):
        table_hit[i] = TG[cur, i] <= tt
    nmax = _HAND_SEGS.shape[0]
    c_seg = np.empty(nmax, dtype=np.int64)
    c_pt = np.empty((nmax, 3))
    c_n = np.empty((nmax, 3))
    c_d = np.empty((nmax, 3))
    c_gap = np.empty(nmax)
    m = 0
    if outcome != OUT_NO_CONTACT:
        palm_best = -1
        for k in range(nmax):
            i = _HAND_SEGS[k]
            if OG[cur, i] > tt:
                continue
            if _IS_PALM[i]:
                if palm_best < 0 or OG[cur, i] < OG[cur, palm_best]:
                    palm_best = i
                continue
            m += 1  # slot 0 stays free for the palm
            c_seg[m] = i
        first = 0
        if palm_best >= 0:
            c_seg[0] = palm_best
        else:
            first = 1
        for r in range(first, m + 1):
            i = c_seg[r]
            for a in range(3):
                c_pt[r, a] = OP[cur, i, a]
                c_n[r, a] = ON[cur, i, a]
            c_gap[r] = OG[cur, i]
            _push_direction(cur, pool, i, c_d[r])
        m = m + 1 - first
        if first:
            c_seg = c_seg[1:]
            c_pt = c_pt[1:]
            c_n = c_n[1:]
            c_d = c_d[1:]
            c_gap = c_gap[1:]
    center = np.empty(3)
    normal = np.empty(3)
    for a in range(3):
        center[a] = (P[cur, _INDEX_MCP, a] + P[cur, _LITTLE_MCP, a] + P[cur, _WRIST_J, a]) / 3.0
        normal[a] = -R[cur, _HAND, a, 1]
    q_final = Q[cur].copy()
    return (table_hit, m, c_seg[:m].copy(), c_pt[:m].copy(), c_n[:m].copy(), c_d[:m].copy(),
            c_gap[:m].copy(), center, normal, q_final)


@nb.njit(cache=True)
def _ray_cast(o0, o1, o2, d0, d1, d2, max_dist, solid):
    """`ilgm.world.sdf.ray_cast`: (t, point, inward normal), t = -1 for a miss."""
    kind, center, rot, planes, verts, faces, dims = solid
    t = 0.0
    for _ in range(200):
        x0 = o0 + t * d0
        x1 = o1 + t * d1
        x2 = o2 + t * d2
        dist, n0, n1, n2 = _sdf(kind, center, rot, planes, verts, faces, dims, x0, x1, x2)
        if dist < 1e-4:
            return t, x0, x1, x2, -n0, -n1, -n2
        t += dist
        if t > max_dist:
            break
    return -1.0, o0, o1, o2, 0.0, 0.0, 0.0


@nb.njit(cache=True)
def _virtual_palm(m, c_seg, c_n, c_d, center, normal, obj, palm_threshold, out):
    """`virtual_palm.virtual_palm_contact` (D10) for a trial whose outcome is "contact":
    whether the palm joins as a virtual finger; its point, inward normal and gap go to
    out[0:3], out[3:6], out[6] (it pushes along the palm normal)."""
    if m == 0 or _IS_PALM[c_seg[0]]:
        return False
    push = 0.0
    for r in range(m):
        dn = c_d[r, 0] * c_n[r, 0] + c_d[r, 1] * c_n[r, 1] + c_d[r, 2] * c_n[r, 2]
        nn = c_n[r, 0] * normal[0] + c_n[r, 1] * normal[1] + c_n[r, 2] * normal[2]
        push += dn * nn  # negative: the fingers push the object toward the palm
    if push >= 0:
        return False
    nrm = _norm3(normal[0], normal[1], normal[2])
    t, x0, x1, x2, n0, n1, n2 = _ray_cast(center[0], center[1], center[2], normal[0] / nrm,
                                          normal[1] / nrm, normal[2] / nrm, palm_threshold, obj)
    if t < 0 or t > palm_threshold:
        return False
    out[0] = x0
    out[1] = x1
    out[2] = x2
    out[3] = n0
    out[4] = n1
    out[5] = n2
    out[6] = t
    return True


@nb.njit(cache=True)
def _plan_inputs(o, h, r, has_r, w0):
    """The via point o + h (eq. 17) and the wrist target in radians (w0 without r)."""
    a = h[0] * (np.pi / 180.0)
    b = h[1] * (np.pi / 180.0)
    via = np.empty(3)
    via[0] = o[0] + h[2] * np.cos(b) * np.sin(a)
    via[1] = o[1] + h[2] * np.sin(b)
    via[2] = o[2] + -h[2] * np.cos(b) * np.cos(a)
    wr = np.empty(3)
    for k in range(3):
        wr[k] = r[k] * (np.pi / 180.0) if has_r else w0[k]
    return via, wr


@nb.njit(cache=True)
def execute_kernel(q0, o, v, h, r, has_r, w0, auto_palm, eff_joint, eff_local, fl, it, obj,
                   has_table, tab, cap, palm_threshold, stats):
    """One trial's movement (MG steps 1-7) and, for palm_threshold >= 0, the palm's virtual
    contact (D10), over plain arrays.

    q0 (19,) start posture; o (3,) object centre; v enclosure rate; h (3,) (azimuth deg,
    elevation deg, radius); r (3,) wrist target degrees, used when has_r; w0 (3,) wrist start
    radians; eff_joint, eff_local the Reach2Target point; fl = (via_tolerance, approach_step,
    max_joint_step, enclosure_step, touch_tolerance, penetration_tolerance) and it =
    (max_transport_steps, wrist_steps, enclosure_iterations, bisection_steps) of
    MotorSettings; obj, tab the packed solids (`Solid.packed()`); cap the path's capacity;
    stats (N_STATS,) int64 counters, added to.
    """
    via, wr = _plan_inputs(o, h, r, has_r, w0)
    cur, pool, outcome, why, via_reached, via_res, dist, n, path_q, path_phase, path_rot = (
        _execute(q0, via, o, v, wr, w0, auto_palm, eff_joint, eff_local, fl, it, obj, has_table,
                 tab, cap, stats)
    )
    table_hit, m, c_seg, c_pt, c_n, c_d, c_gap, center, normal, q_final = _finish(
        cur, pool, outcome, fl[4]
    )
    vp = np.empty(7)
    has_vp = False
    if outcome == OUT_CONTACT and palm_threshold >= 0:
        has_vp = _virtual_palm(m, c_seg, c_n, c_d, center, normal, obj, palm_threshold, vp)
    far = _norm3(via[0] - _BASE[0], via[1] - _BASE[1], via[2] - _BASE[2])
    return (outcome, why, via_reached, via_res, dist, far, path_q[:n].copy(),
            path_phase[:n].copy(), path_rot[:n].copy(), q_final, table_hit, c_seg, c_pt, c_n,
            c_d, c_gap, center, normal, has_vp, vp)


# ---------------------------------------------------------------------------------------------
# The Python side: packing (cached per scene and settings) and the Trial record.

_SCENES: dict[int, tuple] = {}
_SETTINGS: dict[int, tuple] = {}
_STARTS: dict[tuple, np.ndarray] = {}
_TARGETS: dict[str, tuple] = {}
_CACHE_MAX = 512
_REASONS = {
    WHY_TRANSPORT_TABLE: "the arm or hand hit the table on the way to the via point",
    WHY_APPROACH_TABLE: "the arm or hand hit the table during the approach",
    WHY_ENCLOSURE_TABLE: "a digit hit the table during the enclosure reflex",
    WHY_CLOSED: "the hand touched the object and the enclosure reflex closed it",
}
_OUTCOMES = {OUT_CONTACT: "contact", OUT_NO_CONTACT: "no contact", OUT_TABLE: "table collision"}
_NO_TABLE = (
    KIND_BOX,
    np.zeros(3),
    np.eye(3),
    np.zeros((1, 4)),
    np.zeros((1, 3)),
    np.zeros((1, 1), np.int64),
    np.ones(3),
)
_CONTACT_NAMES = tuple("palm" if _IS_PALM[i] else SEGMENT_NAMES[i] for i in range(N_SEGMENTS))


def _packed_solid(solid) -> tuple:
    kind, center, rot, planes, verts, faces, dims = solid.packed()
    f64 = np.float64
    return (
        int(kind),
        np.ascontiguousarray(center, dtype=f64),
        np.ascontiguousarray(rot, dtype=f64),
        np.ascontiguousarray(planes, dtype=f64),
        np.ascontiguousarray(verts, dtype=f64),
        np.ascontiguousarray(faces, dtype=np.int64),
        np.ascontiguousarray(dims, dtype=f64),
    )


def packed_scene(scene: Scene) -> tuple:
    """(object solid, has_table, table solid, centre o) as the kernel takes them; cached per
    Scene object (scenes are immutable)."""
    hit = _SCENES.get(id(scene))
    if hit is not None and hit[0] is scene:
        return hit[1]
    if not isinstance(scene, Scene):
        raise TypeError(f"execute: scene must be a Scene, got {type(scene).__name__}")
    t = scene.table_solid()
    packed = (
        _packed_solid(scene.object_solid()),
        t is not None,
        _packed_solid(t) if t is not None else _NO_TABLE,
        np.ascontiguousarray(scene.center, dtype=np.float64),
    )
    if len(_SCENES) >= _CACHE_MAX:
        _SCENES.clear()
    _SCENES[id(scene)] = (scene, packed)  # the entry holds the scene: its id stays unique
    return packed


def _packed_settings(s: MotorSettings) -> tuple:
    hit = _SETTINGS.get(id(s))
    if hit is not None and hit[0] is s:
        return hit[1]
    if not isinstance(s, MotorSettings):
        raise TypeError(f"execute: settings must be MotorSettings, got {type(s).__name__}")
    fl = np.array(
        [
            s.via_tolerance,
            s.approach_step,
            s.max_joint_step,
            s.enclosure_step,
            s.touch_tolerance,
            s.penetration_tolerance,
        ],
        dtype=np.float64,
    )
    it = np.array(
        [s.max_transport_steps, s.wrist_steps, s.enclosure_iterations, s.bisection_steps],
        dtype=np.int64,
    )
    w0 = np.radians(np.asarray(s.start_wrist_deg, dtype=np.float64))
    packed = (fl, it, w0)
    if len(_SETTINGS) >= _CACHE_MAX:
        _SETTINGS.clear()
    _SETTINGS[id(s)] = (s, packed)
    return packed


def _start_posture(start_arm_deg, w0: np.ndarray) -> np.ndarray:
    key = (None if start_arm_deg is None else tuple(float(x) for x in start_arm_deg),
           w0.tobytes())
    q = _STARTS.get(key)
    if q is None:
        q = np.zeros(N_JOINTS)
        if start_arm_deg is not None:
            q[ARM_JOINTS] = np.radians(np.asarray(start_arm_deg, dtype=np.float64))
        q[WRIST_JOINTS] = w0
        check_posture(q, "execute start posture")
        if len(_STARTS) >= _CACHE_MAX:
            _STARTS.clear()
        _STARTS[key] = q
    return q


def _target(code: str) -> tuple:
    hit = _TARGETS.get(code) if isinstance(code, str) else None
    if hit is None:
        joint, local = reach_target_point(code)  # validates the code
        hit = (int(joint), np.ascontiguousarray(local, dtype=np.float64), arm_reach_length(code))
        _TARGETS[code] = hit
    return hit


def _kernel_args(plan, scene, reach_target, auto_palm, settings, start_arm_deg, palm_threshold,
                 stats):
    if not isinstance(plan, MotorPlan):
        raise TypeError(f"execute: plan must be a MotorPlan, got {type(plan).__name__}")
    if auto_palm and plan.r is not None:
        raise ValueError("execute: auto_palm drives the wrist, so plan.r must be None")
    eff_joint, eff_local, reach = _target(reach_target)
    obj, has_table, tab, o = packed_scene(scene)
    fl, it, w0 = _packed_settings(settings)
    q0 = _start_posture(start_arm_deg, w0)
    h = np.array(plan.h, dtype=np.float64)
    has_r = plan.r is not None
    r = np.array(plan.r, dtype=np.float64) if has_r else w0
    # path capacity: the start, every transport step, the approach (at most the effector's
    # distance to o in approach steps; the effector stays within reach of the shoulder) and
    # every reflex iteration
    span = float(np.sqrt(np.sum((o - SHOULDER) ** 2))) + reach
    cap = 3 + int(it[0]) + int(math.ceil(span / fl[1])) + int(it[2])
    args = (q0, o, float(plan.v), h, r, has_r, w0, bool(auto_palm), eff_joint, eff_local, fl,
            it, obj, has_table, tab, cap, float(palm_threshold), stats)
    return args, reach


def _reason(why: int, via_reached: bool, via_res: float, far: float, reach: float,
            dist: float) -> str:
    if why != WHY_NO_TOUCH:
        return _REASONS[why]
    if not via_reached:
        why_text = (
            f"the via point was not reached (residual {via_res:.0f} units"
            + (
                f"; it lies {far:.0f} units from the shoulder, beyond the arm's reach "
                f"of {reach:.0f}"
                if far > reach
                else ""
            )
            + ")"
        )
    else:
        why_text = "the via point was reached"
    return (
        f"the approach ended without touching the object "
        f"({why_text}; the effector stopped {dist:.0f} units from the object's "
        "centre)"
    )


def _trial(plan: MotorPlan, res: tuple, reach: float) -> Trial:
    (outcome, why, via_reached, via_res, dist, far, path_q, path_phase, path_rot, q_final,
     table_hit, c_seg, c_pt, c_n, c_d, c_gap, center, normal, _has_vp, _vp) = res
    names = _CONTACT_NAMES
    contacts = tuple(
        Contact(names[c_seg[k]], c_pt[k], c_n[k], c_d[k], float(c_gap[k]))
        for k in range(c_seg.shape[0])
    )
    collided = tuple(SEGMENT_NAMES[i] for i in np.flatnonzero(table_hit))
    via_res = float(via_res)
    return Trial(
        plan=plan,
        contacts=contacts,
        outcome=_OUTCOMES[outcome],
        reason=_reason(why, bool(via_reached), via_res, float(far), reach, float(dist)),
        via_reached=bool(via_reached),
        via_residual=via_res,
        table_collision=bool(collided),
        collided_segments=collided,
        q_final=q_final,
        path_q=path_q,
        path_phase=path_phase,
        path_hand_rotation=path_rot,
        palm_center=center,
        palm_normal=normal,
    )


_STATS = np.zeros(N_STATS, dtype=np.int64)


def execute_fast(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
) -> Trial:
    """`ilgm.motor.execute`, compiled: the same arguments, the same `Trial` (contacts equal
    to the reference's to rounding; see the module docstring)."""
    args, reach = _kernel_args(plan, scene, reach_target, auto_palm, settings, start_arm_deg,
                               -1.0, _STATS)
    return _trial(plan, execute_kernel(*args), reach)


def trial_stats(reset: bool = False) -> dict[str, int]:
    """The work counters (STAT_NAMES) summed over the fast trials run so far in this process."""
    out = {k: int(v) for k, v in zip(STAT_NAMES, _STATS, strict=True)}
    if reset:
        _STATS[:] = 0
    return out
