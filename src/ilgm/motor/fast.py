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


@nb.njit(cache=True, inline="always")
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
