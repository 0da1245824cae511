"""Movement generation compiled whole: the fast twin of `ilgm.motor.movement.execute`.

`execute_fast` runs MG steps 1-7 (transport, approach, enclosure reflex, contact list, with the
automatic palm orientation of eqs. 21-23 and the push directions of D1) as ONE numba function
over plain arrays, and builds the `Trial` record once at the end. `movement.execute` stays the
readable reference and the test oracle: the kernel follows it step for step (the same order of
operations, the same MotorSettings tolerances, the same bisection) and reproduces its
arithmetic, so that both give the same trial bit for bit (tests/motor/test_fast.py).

Three things make it fast without changing a result:

- Plain arrays. A posture (angles, frames, segments, gaps) is one row of a float64 array, a
  solid one float64 array; no tuples of arrays cross a call (numba counts references to each
  array a call receives, and that counting cost a third of the time).
- Less work per posture check. Only comparisons of the gaps with the tolerances steer the
  movement, and only a touching segment's gap, point and normal are reported. So a capsule
  provably farther than touch_tolerance (a lower bound from a bounding sphere, or from the
  golden-section search's bracket) is marked free without finishing its search; a capsule that
  may touch gets the reference's search, step for step. During the enclosure reflex only the
  moved digit's joints and segments are recomputed. The dodecahedron's edge search visits only
  the edges of faces the point lies outside of (the nearest edge is among them).
- The same rounding as the reference. The reference's small matrix products go to BLAS, which
  fuses multiply-adds in a fixed pattern; here each product is computed in that pattern
  (checked against BLAS once per process, `arithmetic()`; where it does not hold, BLAS is
  called). This matters: at the wrist's pitch limits the automatic palm orientation
  degenerates and its turn is decided by the last bits (docs/benchmarks.md).

The palm as a virtual finger (D10, `motor/virtual_palm.py`) and which contacts bear force (D1,
`trial.bears_force`) are computed here too, so that `ilgm.trial_fast.run_trial_fast` makes one
compiled call per trial plus the grasp error.
Compiled functions call only functions of this file: numba's on-disk cache is keyed on the
defining file alone, so a kernel calling another file's function could keep a stale copy.
"""

from __future__ import annotations

import math

import numba as nb
import numpy as np
from llvmlite import ir
from numba.core import types
from numba.extending import intrinsic

from ilgm.body.arm_hand import (
    ARM_JOINTS,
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
from ilgm.world.objects import Solid
from ilgm.world.scene import Scene
from ilgm.world.sdf import KIND_BOX, KIND_POLYTOPE

__all__ = [
    "N_STATS",
    "STAT_NAMES",
    "arithmetic",
    "capsule_gap",
    "execute_fast",
    "execute_kernel",
    "kernel_args",
    "pack_solid",
    "solid_distance",
    "trial_from_kernel",
    "trial_stats",
]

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

# A posture is one row of a float64 array: joint angles, frames (rotation row-major, origin),
# segment endpoints, object gaps with surface points and inward normals, table gaps, and each
# joint's cosine and sine (a joint that did not move needs no new ones: the same numbers).
_OQ = 0
_OR = _OQ + _NJ
_OP = _OR + 9 * _NJ
_OSG = _OP + 3 * _NJ
_OOG = _OSG + 6 * _NS
_OOP = _OOG + _NS
_OON = _OOP + 3 * _NS
_OTG = _OON + 3 * _NS
_OCS = _OTG + _NS  # per joint: the angle its cosine and sine below were computed for
STATE_WIDTH = _OCS + 3 * _NJ

# Outcome and reason codes the kernel returns (the Python side turns them into text).
OUT_CONTACT = 0
OUT_NO_CONTACT = 1
OUT_TABLE = 2
WHY_TRANSPORT_TABLE = 0
WHY_APPROACH_TABLE = 1
WHY_NO_TOUCH = 2
WHY_ENCLOSURE_TABLE = 3
WHY_CLOSED = 4

# Counters of the work done (`trial_stats`).
STAT_NAMES = (
    "trials",
    "full_checks",  # posture checks of the whole body (transport, approach, their bisection)
    "subtree_checks",  # checks of one digit joint's subtree (enclosure reflex, its bisection)
    "capsule_queries",  # capsule-solid queries
    "ball_skips",  # capsule queries answered by a bound: a ball (hand, dodecahedron), box faces
    "searches",  # golden-section searches begun
    "searches_cut",  # of those, stopped early: the capsule is provably not touching
    "sdf_calls",  # signed-distance evaluations
    "steps",  # postures recorded
)
N_STATS = len(STAT_NAMES)
(_ST_TRIALS, _ST_FULL, _ST_SUB, _ST_QUERY, _ST_BALL, _ST_SEARCH, _ST_CUT, _ST_SDF, _ST_STEPS) = (
    range(N_STATS)
)

# ---------------------------------------------------------------------------------------------
# The workspace. A trial's state is one float64 array W: two posture rows (the current posture
# and the one being tried: joint angles, frames, segment endpoints, gaps), scratch, the work
# counters, then the object's and the table's arrays. The compiled functions take a raw
# pointer P to W's data and scalars: numba increments and decrements a reference count (an
# atomic operation) for each array a call receives, and at thousands of calls a trial that
# counting took a third of the time. W lives in `execute_kernel` for the whole trial.

_ROW = STATE_WIDTH
_W_QS = 2 * _ROW  # 4 postures of 19: bisection's a, b and midpoint; the posture to try
_W_JAC = _W_QS + 4 * _NJ  # the arm Jacobian, 3 x 4 row-major
_W_E = _W_JAC + 12
_W_G = _W_E + 3
_W_JG = _W_G + 4
_W_STATS = _W_JG + 3 + 1
_W_SOLIDS = _W_STATS + N_STATS
_QA, _QB, _QM, _QN = _W_QS, _W_QS + _NJ, _W_QS + 2 * _NJ, _W_QS + 3 * _NJ
# How the two posture rows differ: in everything (_ALL), in digit joint j's subtree alone
# (j >= 0: after a reflex step of j), or not at all (_SAME).
_W_DIRTY = _W_STATS - 1
_ALL = -1
_SAME = -2


@intrinsic
def _data(typingctx, arr):
    """The data pointer of a float64 array (indexable, not reference counted)."""
    sig = types.CPointer(arr.dtype)(arr)

    def codegen(context, builder, signature, args):
        return context.make_array(signature.args[0])(context, builder, args[0]).data

    return sig, codegen


# ---------------------------------------------------------------------------------------------
# The reference's rounding. Its small matrix products go to BLAS (numba and numpy both call
# OpenBLAS), whose kernels fuse multiply-adds in a fixed pattern. A last-bit difference would be
# harmless almost everywhere, but not in the automatic palm orientation: at the wrist's pitch
# limits the palm normal is parallel to the forearm, the projection of eq. 22 degenerates and
# the sense of the turn is decided by rounding. So each product is computed as BLAS computes it:
# in the fused pattern found for this machine's OpenBLAS (mode 0, checked against BLAS once per
# process by `_calibrate`), or by calling BLAS itself (mode 1, slower) where it does not hold.

BLAS_EMULATED = 0
BLAS_CALLED = 1


@intrinsic
def _fma(typingctx, a, b, c):
    """a * b + c rounded once (LLVM's fma intrinsic)."""
    sig = types.float64(types.float64, types.float64, types.float64)

    def codegen(context, builder, signature, args):
        d = ir.DoubleType()
        fn = builder.module.declare_intrinsic("llvm.fma", [d], ir.FunctionType(d, [d, d, d]))
        return builder.call(fn, args)

    return sig, codegen


@nb.njit(cache=True)
def _fused3(a0, a1, a2, b0, b1, b2):
    """a . b as OpenBLAS's dot and 3 x 3 matrix product compute it: a chain of fused steps."""
    return _fma(a2, b2, _fma(a1, b1, a0 * b0))


@nb.njit(cache=True)
def _gemv_row(a0, a1, a2, x0, x1, x2):
    """One row of a 3 x 3 matrix times a vector as OpenBLAS's gemv computes it."""
    return _fma(a2, x2, _fma(a0, x0, a1 * x1))


# The small helpers below are inlined where they are called (inline="always"): a call to a
# compiled function costs two atomic reference-count updates for each array it receives. Their
# BLAS-calling branches live in separate functions, which only mode 1 calls.


@nb.njit(cache=True, inline="always")
def _dot3(a0, a1, a2, b0, b1, b2, mode):
    """np.dot of two 3-vectors (numpy's `linalg.norm` is the square root of x . x)."""
    if mode == BLAS_EMULATED:
        return _fused3(a0, a1, a2, b0, b1, b2)
    return _dot3_blas(a0, a1, a2, b0, b1, b2)


@nb.njit(cache=True)
def _dot3_blas(a0, a1, a2, b0, b1, b2):
    x = np.empty(3)
    y = np.empty(3)
    x[0], x[1], x[2] = a0, a1, a2
    y[0], y[1], y[2] = b0, b1, b2
    return np.dot(x, y)


@nb.njit(cache=True, inline="always")
def _norm(x0, x1, x2, mode):
    """np.linalg.norm of a 3-vector."""
    return np.sqrt(_dot3(x0, x1, x2, x0, x1, x2, mode))


@nb.njit(cache=True, inline="always")
def _mv3(P, o, x0, x1, x2, mode):
    """M @ x for the row-major 3 x 3 matrix M = P[o:o + 9]."""
    if mode == BLAS_EMULATED:
        return (
            _gemv_row(P[o], P[o + 1], P[o + 2], x0, x1, x2),
            _gemv_row(P[o + 3], P[o + 4], P[o + 5], x0, x1, x2),
            _gemv_row(P[o + 6], P[o + 7], P[o + 8], x0, x1, x2),
        )
    return _mv3_blas(P, o, x0, x1, x2)


@nb.njit(cache=True)
def _mv3_blas(P, o, x0, x1, x2):
    m = np.empty((3, 3))
    for a in range(3):
        for b in range(3):
            m[a, b] = P[o + 3 * a + b]
    x = np.empty(3)
    x[0], x[1], x[2] = x0, x1, x2
    y = m @ x
    return y[0], y[1], y[2]


@nb.njit(cache=True)
def _jt_products(P, mode):
    """g = jac.T @ e and jg = jac @ g for the 3 x 4 arm Jacobian (`ik.jt_step`)."""
    J, E, G, JG = _W_JAC, _W_E, _W_G, _W_JG
    if mode == BLAS_EMULATED:
        for c in range(4):
            P[G + c] = _fma(P[J + c], P[E], P[J + 4 + c] * P[E + 1]) + P[J + 8 + c] * P[E + 2]
        for r in range(3):
            P[JG + r] = (P[J + 4 * r] * P[G] + P[J + 4 * r + 2] * P[G + 2]) + (
                P[J + 4 * r + 1] * P[G + 1] + P[J + 4 * r + 3] * P[G + 3]
            )
    else:
        _jt_products_blas(P)


@nb.njit(cache=True)
def _jt_products_blas(P):
    J, E, G, JG = _W_JAC, _W_E, _W_G, _W_JG
    jac = np.empty((3, 4))
    e = np.empty(3)
    for r in range(3):
        e[r] = P[E + r]
        for c in range(4):
            jac[r, c] = P[J + 4 * r + c]
    g = jac.T @ e
    jg = jac @ g
    for c in range(4):
        P[G + c] = g[c]
    for r in range(3):
        P[JG + r] = jg[r]


# ---------------------------------------------------------------------------------------------
# Solids as flat arrays: kind, centre, rotation (row-major), dims, the counts, the bounding
# radius, a flag, then (polytopes) the face planes, each face's edges (start vertex a and
# b - a, as `ilgm.world.sdf.sdf` forms them) and the edge list in the order sdf visits edges:
# the mask of its two faces, a, b - a and (b - a).(b - a). The differences are the ones the
# reference computes at each call, computed once: the same numbers.

_S_KIND = 0
_S_C = 1
_S_R = 4
_S_D = 13
_S_K = 16  # face planes
_S_NV = 17  # vertices per face
_S_E = 19  # edges
_S_RAD = 20  # radius of a ball about the centre containing the solid
_S_MASK = 21  # 1: the edge search may skip edges of faces the point is inside of
_S_HEAD = 24
# A point within this of a face plane counts as outside it for the edge search (rounding).
_FACE_SLACK = 1e-5


def pack_solid(solid: Solid) -> np.ndarray:
    """A `Solid` as the flat float64 array the kernel takes."""
    kind, center, rot, planes, verts, faces, dims = solid.packed()
    kind = int(kind)
    head = np.zeros(_S_HEAD)
    head[_S_KIND] = kind
    head[_S_C : _S_C + 3] = center
    head[_S_R : _S_R + 9] = np.asarray(rot, dtype=np.float64).reshape(9)
    head[_S_D : _S_D + 3] = dims
    if kind != KIND_POLYTOPE:
        d = np.asarray(dims, dtype=np.float64)
        head[_S_RAD] = float(np.linalg.norm(d)) if kind == KIND_BOX else float(np.hypot(d[0], d[1]))
        return head
    planes = np.asarray(planes, dtype=np.float64)
    verts = np.asarray(verts, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    k, nv = faces.shape
    edges = []
    for f in range(k):
        for e in range(nv):
            ia, ib = int(faces[f, e]), int(faces[f, (e + 1) % nv])
            if ia > ib:
                continue
            other = [
                g
                for g in range(k)
                for e2 in range(nv)
                if faces[g, e2] == ib and faces[g, (e2 + 1) % nv] == ia
            ]
            edges.append((ia, ib, f, other[0] if other else f))
    # Skipping edges is exact when the nearest point's edges all belong to faces the point
    # lies outside of: true where every two faces meeting at a vertex are less than 90 degrees
    # apart (the dodecahedron: 63.4), with at most 63 faces (a bit mask).
    ok = k <= 63 and all(
        planes[f, :3] @ planes[g, :3] > 0.0
        for v in range(verts.shape[0])
        for f in range(k)
        if v in faces[f]
        for g in range(k)
        if v in faces[g]
    )
    head[_S_K], head[_S_NV], head[_S_E] = k, nv, len(edges)
    head[_S_RAD] = float(np.max(np.linalg.norm(verts, axis=1)))
    head[_S_MASK] = 1.0 if ok else 0.0
    face_edges = np.array(
        [
            [
                (*verts[faces[f, e]], *(verts[faces[f, (e + 1) % nv]] - verts[faces[f, e]]))
                for e in range(nv)
            ]
            for f in range(k)
        ],
        dtype=np.float64,
    )
    edge_rows = []
    for ia, ib, fa, fb in edges:
        ev = verts[ib] - verts[ia]
        ee = ev[0] * ev[0] + ev[1] * ev[1] + ev[2] * ev[2]
        edge_rows.append((float((1 << fa) | (1 << fb)), *verts[ia], *ev, ee))
    return np.concatenate(
        [
            head,
            planes.reshape(-1),
            face_edges.reshape(-1),
            np.array(edge_rows, dtype=np.float64).reshape(-1),
        ]
    )


@nb.njit(cache=True)
def _sdf(P, so, x0, x1, x2, mode):
    """(distance, outward normal) of world point x to the solid at P[so:]:
    `ilgm.world.sdf.sdf`, term for term."""
    kind = int(P[so + _S_KIND])
    d0 = x0 - P[so + _S_C]
    d1 = x1 - P[so + _S_C + 1]
    d2 = x2 - P[so + _S_C + 2]
    r = so + _S_R
    # local = rot^T (x - c)
    lx = P[r] * d0 + P[r + 3] * d1 + P[r + 6] * d2
    ly = P[r + 1] * d0 + P[r + 4] * d1 + P[r + 7] * d2
    lz = P[r + 2] * d0 + P[r + 5] * d1 + P[r + 8] * d2
    n0 = 0.0
    n1 = 0.0
    n2 = 0.0
    if kind == KIND_POLYTOPE:
        k = int(P[so + _S_K])
        nv = int(P[so + _S_NV])
        op = so + _S_HEAD
        ofe = op + 4 * k
        oe = ofe + 6 * k * nv
        best = -1e300
        kb = 0
        mask = 0
        for f in range(k):
            p = op + 4 * f
            v = P[p] * lx + P[p + 1] * ly + P[p + 2] * lz - P[p + 3]
            if v > best:
                best = v
                kb = f
            if v > -_FACE_SLACK:
                mask |= 1 << f
        dist = best
        n0 = P[op + 4 * kb]
        n1 = P[op + 4 * kb + 1]
        n2 = P[op + 4 * kb + 2]
        if best > 0.0:
            # outside: the projection onto the most violated face plane, if inside that face
            px = lx - best * n0
            py = ly - best * n1
            pz = lz - best * n2
            inside = True
            for e in range(nv):
                q = ofe + 6 * (kb * nv + e)
                ex, ey, ez = P[q + 3], P[q + 4], P[q + 5]
                wx, wy, wz = px - P[q], py - P[q + 1], pz - P[q + 2]
                cx = ey * wz - ez * wy
                cy = ez * wx - ex * wz
                cz = ex * wy - ey * wx
                if cx * n0 + cy * n1 + cz * n2 < 0.0:
                    inside = False
                    break
            if not inside:
                # else the nearest edge (or vertex); only edges of faces x is outside of, in
                # the reference's order, so that ties resolve alike
                if P[so + _S_MASK] == 0.0:
                    mask = -1
                best_d2 = 1e300
                bx = 0.0
                by = 0.0
                bz = 0.0
                for q in range(oe, oe + 8 * int(P[so + _S_E]), 8):
                    if (mask & int(P[q])) == 0:
                        continue
                    ax, ay, az = P[q + 1], P[q + 2], P[q + 3]
                    ex, ey, ez = P[q + 4], P[q + 5], P[q + 6]
                    t = ((lx - ax) * ex + (ly - ay) * ey + (lz - az) * ez) / P[q + 7]
                    t = min(1.0, max(0.0, t))
                    cx = ax + t * ex
                    cy = ay + t * ey
                    cz = az + t * ez
                    dd = (lx - cx) ** 2 + (ly - cy) ** 2 + (lz - cz) ** 2
                    if dd < best_d2:
                        best_d2 = dd
                        bx, by, bz = cx, cy, cz
                dist = np.sqrt(best_d2)
                n0 = (lx - bx) / dist
                n1 = (ly - by) / dist
                n2 = (lz - bz) / dist
    elif kind == KIND_BOX:
        q0 = abs(lx) - P[so + _S_D]
        q1 = abs(ly) - P[so + _S_D + 1]
        q2 = abs(lz) - P[so + _S_D + 2]
        m0 = max(q0, 0.0)
        m1 = max(q1, 0.0)
        m2 = max(q2, 0.0)
        outside = np.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
        if outside > 0.0:
            dist = outside
            n0 = np.sign(lx) * m0 / outside
            n1 = np.sign(ly) * m1 / outside
            n2 = np.sign(lz) * m2 / outside
        elif q0 >= q1 and q0 >= q2:
            dist = q0
            n0 = 1.0 if lx >= 0 else -1.0
        elif q1 >= q2:
            dist = q1
            n1 = 1.0 if ly >= 0 else -1.0
        else:
            dist = q2
            n2 = 1.0 if lz >= 0 else -1.0
    else:
        # capped cylinder, axis along local x: radius dims[0], half length dims[1]
        rad = np.sqrt(ly * ly + lz * lz)
        if rad > 1e-12:
            ry = ly / rad
            rz = lz / rad
        else:
            ry = 1.0
            rz = 0.0
        dr = rad - P[so + _S_D]
        dx = abs(lx) - P[so + _S_D + 1]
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
    w0, w1, w2 = _mv3(P, r, n0, n1, n2, mode)  # rot @ nl, as numba's BLAS in the reference
    return dist, w0, w1, w2


@nb.njit(cache=True)
def _segment_gap(P, so, a0, a1, a2, b0, b1, b2, radius, cut, mode):
    """`ilgm.world.sdf.segment_gap` of the capsule (a, b, radius) and the solid at P[so:]:
    (gap, surface point, inward normal, cut). The query stops as soon as the gap is provably
    above `cut`, returning (that lower bound, zeros, cut = True); otherwise (cut = False) it
    returns exactly the reference's values."""
    P[_W_STATS + _ST_QUERY] += 1.0
    e0 = b0 - a0
    e1 = b1 - a1
    e2 = b2 - a2
    m0 = 0.5 * (a0 + b0)
    m1 = 0.5 * (a1 + b1)
    m2 = 0.5 * (a2 + b2)
    half = 0.5 * np.sqrt(0.0 + e0 * e0 + e1 * e1 + e2 * e2)
    if P[so + _S_KIND] == KIND_POLYTOPE:
        # the segment against a ball containing the solid (cheaper than one distance)
        c0 = P[so + _S_C] - a0
        c1 = P[so + _S_C + 1] - a1
        c2 = P[so + _S_C + 2] - a2
        ee = e0 * e0 + e1 * e1 + e2 * e2
        t = (c0 * e0 + c1 * e1 + c2 * e2) / ee if ee > 0.0 else 0.0
        t = min(1.0, max(0.0, t))
        far = np.sqrt((c0 - t * e0) ** 2 + (c1 - t * e1) ** 2 + (c2 - t * e2) ** 2)
        lb = far * (1.0 - 1e-12) - P[so + _S_RAD] - radius
        if lb > cut:
            P[_W_STATS + _ST_BALL] += 1.0
            return lb, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
    elif P[so + _S_KIND] == KIND_BOX:
        # A box's distance is at least each face plane's, which is linear along the segment:
        # the largest over the faces of the smaller of its two ends bounds the gap below (the
        # long arm segments over the table need no search).
        r = so + _S_R
        da0, da1, da2 = a0 - P[so + _S_C], a1 - P[so + _S_C + 1], a2 - P[so + _S_C + 2]
        db0, db1, db2 = b0 - P[so + _S_C], b1 - P[so + _S_C + 1], b2 - P[so + _S_C + 2]
        lb = -np.inf
        for k in range(3):
            la = P[r + k] * da0 + P[r + 3 + k] * da1 + P[r + 6 + k] * da2
            lbk = P[r + k] * db0 + P[r + 3 + k] * db1 + P[r + 6 + k] * db2
            h = P[so + _S_D + k]
            lb = max(lb, min(la, lbk) - h, min(-la, -lbk) - h)
        lb = lb - 1e-9 * (1.0 + abs(lb)) - radius  # slack for rounding
        if lb > cut:
            P[_W_STATS + _ST_BALL] += 1.0
            return lb, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
    P[_W_STATS + _ST_SDF] += 1.0
    dmid, nm0, nm1, nm2 = _sdf(P, so, m0, m1, m2, mode)
    if dmid - half - radius > cut:
        # the distance is 1-Lipschitz: every point of the capsule is clear
        return dmid - half - radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
    if dmid - half - radius > 5.0:
        # the reference's own skip (reached only with cut >= 5)
        g = dmid - half - radius
        return g, m0 - dmid * nm0, m1 - dmid * nm1, m2 - dmid * nm2, -nm0, -nm1, -nm2, False
    P[_W_STATS + _ST_SEARCH] += 1.0
    length = 2.0 * half
    invphi = 0.6180339887498949
    lo = 0.0
    hi = 1.0
    c = hi - invphi * (hi - lo)
    d = lo + invphi * (hi - lo)
    fc = _sdf(P, so, a0 + c * e0, a1 + c * e1, a2 + c * e2, mode)[0]
    fd = _sdf(P, so, a0 + d * e0, a1 + d * e1, a2 + d * e2, mode)[0]
    n_sdf = 2
    for _ in range(22):
        # A lower bound on the distance over the capsule. f is convex, so its minimiser stays
        # in [lo, hi] and outside [c, d] f lies above the chord through c and d, of slope s;
        # f is also length-Lipschitz in t. So on [lo, c] f >= fc - min(s, L) (c - lo) (>= fc
        # when s < 0), on [d, hi] f >= fd - min(-s, L) (hi - d) (>= fd when s > 0), and on
        # [c, d] f >= (fc + fd - L (d - c)) / 2.
        s = (fd - fc) / (d - c)
        left = fc - min(max(s, 0.0), length) * (c - lo)
        right = fd - min(max(-s, 0.0), length) * (hi - d)
        lb = min(left, right, 0.5 * (fc + fd - length * (d - c)))
        if lb - radius > cut:
            P[_W_STATS + _ST_CUT] += 1.0
            P[_W_STATS + _ST_SDF] += n_sdf
            return lb - radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
        if fc < fd:
            hi = d
            d = c
            fd = fc
            c = hi - invphi * (hi - lo)
            fc = _sdf(P, so, a0 + c * e0, a1 + c * e1, a2 + c * e2, mode)[0]
        else:
            lo = c
            c = d
            fc = fd
            d = lo + invphi * (hi - lo)
            fd = _sdf(P, so, a0 + d * e0, a1 + d * e1, a2 + d * e2, mode)[0]
        n_sdf += 1
    t = 0.5 * (lo + hi)
    best_t = t
    best, nb0, nb1, nb2 = _sdf(P, so, a0 + t * e0, a1 + t * e1, a2 + t * e2, mode)
    fe, ne0, ne1, ne2 = _sdf(P, so, a0 + 0.0 * e0, a1 + 0.0 * e1, a2 + 0.0 * e2, mode)
    if fe < best:
        best, nb0, nb1, nb2 = fe, ne0, ne1, ne2
        best_t = 0.0
    fe, ne0, ne1, ne2 = _sdf(P, so, a0 + 1.0 * e0, a1 + 1.0 * e1, a2 + 1.0 * e2, mode)
    if fe < best:
        best, nb0, nb1, nb2 = fe, ne0, ne1, ne2
        best_t = 1.0
    P[_W_STATS + _ST_SDF] += n_sdf + 3
    x0 = a0 + best_t * e0
    x1 = a1 + best_t * e1
    x2 = a2 + best_t * e2
    return (
        best - radius,
        x0 - best * nb0,
        x1 - best * nb1,
        x2 - best * nb2,
        -nb0,
        -nb1,
        -nb2,
        False,
    )


# ---------------------------------------------------------------------------------------------
# Posture checks. A check reads the joint angles from its row (base offset b = row * _ROW) and
# fills in the rest.


@nb.njit(cache=True, inline="always")
def _frame(P, b, j, mode):
    """Joint j's world frame from its parent's (`kinematics._fk`)."""
    x = _AXIS[j, 0]
    y = _AXIS[j, 1]
    z = _AXIS[j, 2]
    qj = P[b + _OQ + j]
    oc = b + _OCS + 3 * j
    if P[oc] == qj:
        c = P[oc + 1]
        sn = P[oc + 2]
    else:
        c = np.cos(qj)
        sn = np.sin(qj)
        P[oc], P[oc + 1], P[oc + 2] = qj, c, sn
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
    oj = b + _OR + 9 * j
    p = _PARENT[j]
    if p < 0:
        for a in range(3):
            P[b + _OP + 3 * j + a] = _BASE[a] + _OFFSET[j, a]
        P[oj], P[oj + 1], P[oj + 2] = m00, m01, m02
        P[oj + 3], P[oj + 4], P[oj + 5] = m10, m11, m12
        P[oj + 6], P[oj + 7], P[oj + 8] = m20, m21, m22
        return
    op = b + _OR + 9 * p
    for a in range(3):
        P[b + _OP + 3 * j + a] = (
            P[b + _OP + 3 * p + a]
            + P[op + 3 * a] * _OFFSET[j, 0]
            + P[op + 3 * a + 1] * _OFFSET[j, 1]
            + P[op + 3 * a + 2] * _OFFSET[j, 2]
        )
    if mode == BLAS_EMULATED:
        for a in range(3):
            r0 = P[op + 3 * a]
            r1 = P[op + 3 * a + 1]
            r2 = P[op + 3 * a + 2]
            P[oj + 3 * a] = _fused3(r0, r1, r2, m00, m10, m20)
            P[oj + 3 * a + 1] = _fused3(r0, r1, r2, m01, m11, m21)
            P[oj + 3 * a + 2] = _fused3(r0, r1, r2, m02, m12, m22)
    else:
        _frame_blas(P, oj, op, m00, m01, m02, m10, m11, m12, m20, m21, m22)


@nb.njit(cache=True)
def _frame_blas(P, oj, op, m00, m01, m02, m10, m11, m12, m20, m21, m22):
    m = np.empty((3, 3))
    m[0, 0], m[0, 1], m[0, 2] = m00, m01, m02
    m[1, 0], m[1, 1], m[1, 2] = m10, m11, m12
    m[2, 0], m[2, 1], m[2, 2] = m20, m21, m22
    rp = np.empty((3, 3))
    for a in range(3):
        for c in range(3):
            rp[a, c] = P[op + 3 * a + c]
    rj = rp @ m
    for a in range(3):
        for c in range(3):
            P[oj + 3 * a + c] = rj[a, c]


@nb.njit(cache=True, inline="always")
def _segment_ends(P, b, i):
    """`kinematics._segments` for segment i."""
    j = _SEG_JOINT[i]
    oj = b + _OR + 9 * j
    o = b + _OSG + 6 * i
    for a in range(3):
        r0 = P[oj + 3 * a]
        r1 = P[oj + 3 * a + 1]
        r2 = P[oj + 3 * a + 2]
        pj = P[b + _OP + 3 * j + a]
        P[o + a] = pj + r0 * _SEG_START[i, 0] + r1 * _SEG_START[i, 1] + r2 * _SEG_START[i, 2]
        P[o + 3 + a] = pj + r0 * _SEG_END[i, 0] + r1 * _SEG_END[i, 1] + r2 * _SEG_END[i, 2]


@nb.njit(cache=True, inline="always")
def _object_gap(P, b, i, so, cut, mode):
    o = b + _OSG + 6 * i
    g, p0, p1, p2, n0, n1, n2, _ = _segment_gap(
        P, so, P[o], P[o + 1], P[o + 2], P[o + 3], P[o + 4], P[o + 5], _SEG_RADIUS[i], cut, mode
    )
    P[b + _OOG + i] = g
    P[b + _OOP + 3 * i], P[b + _OOP + 3 * i + 1], P[b + _OOP + 3 * i + 2] = p0, p1, p2
    P[b + _OON + 3 * i], P[b + _OON + 3 * i + 1], P[b + _OON + 3 * i + 2] = n0, n1, n2


@nb.njit(cache=True, inline="always")
def _table_gap(P, b, i, to, cut, mode):
    o = b + _OSG + 6 * i
    P[b + _OTG + i] = _segment_gap(
        P, to, P[o], P[o + 1], P[o + 2], P[o + 3], P[o + 4], P[o + 5], _SEG_RADIUS[i], cut, mode
    )[0]


@nb.njit(cache=True, inline="always")
def _hand_ball(P, b):
    """A ball around all hand segments: (centre, radius plus the thickest capsule's). Any
    solid's distance from its centre, less that, bounds every hand capsule's gap below (the
    distance is 1-Lipschitz)."""
    c0 = 0.0
    c1 = 0.0
    c2 = 0.0
    nh = _HAND_SEGS.shape[0]
    for k in range(nh):
        o = b + _OSG + 6 * _HAND_SEGS[k]
        c0 += P[o] + P[o + 3]
        c1 += P[o + 1] + P[o + 4]
        c2 += P[o + 2] + P[o + 5]
    c0 /= 2 * nh
    c1 /= 2 * nh
    c2 /= 2 * nh
    r2 = 0.0
    for k in range(nh):
        o = b + _OSG + 6 * _HAND_SEGS[k]
        for e in range(2):
            d = (
                (P[o + 3 * e] - c0) ** 2
                + (P[o + 3 * e + 1] - c1) ** 2
                + (P[o + 3 * e + 2] - c2) ** 2
            )
            r2 = max(r2, d)
    # relative slack for rounding
    return c0, c1, c2, np.sqrt(r2) * (1.0 + 1e-12) + 1e-9 + _HAND_RMAX


@nb.njit(cache=True)
def _check_full(P, b, so, has_table, to, cut, mode):
    """The whole posture in the row at b (`movement._World.check` without `moved`)."""
    P[_W_STATS + _ST_FULL] += 1.0
    for j in range(_NJ):
        _frame(P, b, j, mode)
    for i in range(_NS):
        _segment_ends(P, b, i)
        P[b + _OOG + i] = np.inf
        P[b + _OTG + i] = np.inf
        for a in range(3):
            P[b + _OOP + 3 * i + a] = 0.0
            P[b + _OON + 3 * i + a] = 0.0
    c0, c1, c2, rad = _hand_ball(P, b)
    P[_W_STATS + _ST_SDF] += 1.0
    bound = _sdf(P, so, c0, c1, c2, mode)[0] - rad
    for k in range(_HAND_SEGS.shape[0]):
        i = _HAND_SEGS[k]
        if bound > cut:
            P[_W_STATS + _ST_BALL] += 1.0
            P[b + _OOG + i] = bound
        else:
            _object_gap(P, b, i, so, cut, mode)
    if has_table:
        P[_W_STATS + _ST_SDF] += 1.0
        bound = _sdf(P, to, c0, c1, c2, mode)[0] - rad
        for i in range(_NS):
            if bound > cut and _IS_HAND[i]:
                P[_W_STATS + _ST_BALL] += 1.0
                P[b + _OTG + i] = bound
            else:
                _table_gap(P, b, i, to, cut, mode)


@nb.njit(cache=True)
def _check_sub(P, b, j, so, has_table, to, cut, mode):
    """The row at b, a posture that differs from an already checked one (copied there) in
    digit joint j alone: only j's subtree is recomputed (`_World.check(q, moved, base)`); the
    other frames are bit for bit those a full check would compute."""
    P[_W_STATS + _ST_SUB] += 1.0
    for k in range(_SUB_NJ[j]):
        _frame(P, b, _SUB_JOINTS[j, k], mode)
    for k in range(_SUB_NSEG[j]):
        i = _SUB_SEGS[j, k]
        _segment_ends(P, b, i)
        _object_gap(P, b, i, so, cut, mode)
        if has_table:
            _table_gap(P, b, i, to, cut, mode)


_FREE = 0
_TOUCH = 1
_TABLE = 2
_INSIDE = 3

# The kernel's results: F's fields and the columns of the contact rows C.
_F_Q = 0
_F_CENTER = _F_Q + _NJ
_F_NORMAL = _F_CENTER + 3
_F_VP = _F_NORMAL + 3  # the virtual palm's point, inward normal, gap
_F_VIA_RES = _F_VP + 7
_F_DIST = _F_VIA_RES + 1
_F_NHIT = _F_DIST + 1  # the number of segments touching the table
_F_HIT = _F_NHIT + 1  # the table-hit mask
_F_SIZE = _F_HIT + _NS
_C_POINT = 0
_C_NORMAL = 3
_C_DIR = 6
_C_GAP = 9
_C_BEARS = 10
_C_SIZE = 11


@nb.njit(cache=True)
def _try(P, dst, src, qo, j, so, has_table, to, cut, mode):
    """Check the posture P[qo:qo + 19] in row dst: the whole body (j < 0), or, when it differs
    from row src's posture in digit joint j alone, j's subtree on a copy of row src."""
    bd = dst * _ROW
    if j >= 0 and dst != src:
        _sync(P, dst, src)
    for k in range(_NJ):
        P[bd + _OQ + k] = P[qo + k]
    if j < 0:
        _check_full(P, bd, so, has_table, to, cut, mode)
        P[_W_DIRTY] = _ALL
    else:
        _check_sub(P, bd, j, so, has_table, to, cut, mode)
        P[_W_DIRTY] = j


@nb.njit(cache=True)
def _sync(P, dst, src):
    """Make row dst equal to row src, copying only what may differ (_W_DIRTY)."""
    bd = dst * _ROW
    bs = src * _ROW
    dirty = int(P[_W_DIRTY])
    if dirty == _ALL:
        for k in range(_ROW):
            P[bd + k] = P[bs + k]
    elif dirty >= 0:
        P[bd + _OQ + dirty] = P[bs + _OQ + dirty]
        for n in range(_SUB_NJ[dirty]):
            j = _SUB_JOINTS[dirty, n]
            for k in range(9):
                P[bd + _OR + 9 * j + k] = P[bs + _OR + 9 * j + k]
            for k in range(3):
                P[bd + _OP + 3 * j + k] = P[bs + _OP + 3 * j + k]
        for n in range(_SUB_NSEG[dirty]):
            i = _SUB_SEGS[dirty, n]
            for k in range(6):
                P[bd + _OSG + 6 * i + k] = P[bs + _OSG + 6 * i + k]
            for k in range(3):
                P[bd + _OOP + 3 * i + k] = P[bs + _OOP + 3 * i + k]
                P[bd + _OON + 3 * i + k] = P[bs + _OON + 3 * i + k]
            P[bd + _OOG + i] = P[bs + _OOG + i]
            P[bd + _OTG + i] = P[bs + _OTG + i]
    P[_W_DIRTY] = _SAME


@nb.njit(cache=True, inline="always")
def _worst(P, s, j):
    """(smallest object gap, smallest table gap) over all segments (j < 0) or j's subtree."""
    b = s * _ROW
    og = np.inf
    tg = np.inf
    if j < 0:
        for i in range(_NS):
            og = min(og, P[b + _OOG + i])
            tg = min(tg, P[b + _OTG + i])
    else:
        for k in range(_SUB_NSEG[j]):
            i = _SUB_SEGS[j, k]
            og = min(og, P[b + _OOG + i])
            tg = min(tg, P[b + _OTG + i])
    return og, tg


@nb.njit(cache=True, inline="always")
def _classify(P, s, j, tt, pt):
    """`movement._classify`."""
    og, tg = _worst(P, s, j)
    if og < -pt or tg < -pt:
        return _INSIDE
    if tg <= tt:
        return _TABLE
    if og <= tt:
        return _TOUCH
    return _FREE


@nb.njit(cache=True)
def _bisect(P, free, hit, j, nbis, tt, pt, so, has_table, to, cut, mode):
    """`movement._bisect`: back the step from row `free` to row `hit` off to the first touch;
    the result lands in row `hit`."""
    qa = _QA + 0 * j  # (int64 values, not literals: see _execute)
    qm = _QM + 0 * j
    for k in range(_NJ):
        P[_QA + k] = P[free * _ROW + _OQ + k]
        P[_QB + k] = P[hit * _ROW + _OQ + k]
    for _ in range(nbis):
        for k in range(_NJ):
            P[_QM + k] = 0.5 * (P[_QA + k] + P[_QB + k])
        _try(P, hit, free, qm, j, so, has_table, to, cut, mode)
        c = _classify(P, hit, j, tt, pt)
        if c == _INSIDE:
            for k in range(_NJ):
                P[_QB + k] = P[_QM + k]
        elif c == _FREE:
            for k in range(_NJ):
                P[_QA + k] = P[_QM + k]
        else:
            return
    # the band was not hit (the gap jumps): the last free posture
    _try(P, hit, free, qa, j, so, has_table, to, cut, mode)


@nb.njit(cache=True)
def _step(P, cur, new, j, nbis, tt, pt, so, has_table, to, cut, mode):
    """The posture to try (P[_QN:]) into row new, backed off by bisection if it ends inside a
    solid; returns its class. j < 0: a whole-body move (`execute`'s move()); else a reflex step
    of digit joint j (the posture differs from row cur's in j alone)."""
    _try(P, new, cur, _QN + 0 * j, j, so, has_table, to, cut, mode)
    c = _classify(P, new, j, tt, pt)
    if c == _INSIDE:
        _bisect(P, cur, new, j, nbis, tt, pt, so, has_table, to, cut, mode)
        c = _classify(P, new, j, tt, pt)
        if j < 0 and c == _FREE:  # could not reach the band: stop at the last free posture
            c = _TOUCH if _worst(P, new, j)[0] <= tt else _TABLE
    return c


@nb.njit(cache=True, inline="always")
def _effector(P, s, ej, l0, l1, l2, mode):
    """The Reach2Target point: pos[joint] + rot[joint] @ local."""
    b = s * _ROW
    r0, r1, r2 = _mv3(P, b + _OR + 9 * ej, l0, l1, l2, mode)
    return P[b + _OP + 3 * ej] + r0, P[b + _OP + 3 * ej + 1] + r1, P[b + _OP + 3 * ej + 2] + r2


@nb.njit(cache=True)
def _jt_step(P, s, t0, t1, t2, ej, l0, l1, l2, max_step, mode):
    """`ik.jt_step` from row s's posture (its frames computed) toward target t, into the
    posture to try (P[_QN:]); returns the error before the step."""
    b = s * _ROW
    p0, p1, p2 = _effector(P, s, ej, l0, l1, l2, mode)
    e0 = t0 - p0
    e1 = t1 - p1
    e2 = t2 - p2
    P[_W_E], P[_W_E + 1], P[_W_E + 2] = e0, e1, e2
    err = np.sqrt(e0**2 + e1**2 + e2**2)
    for c in range(4):
        j = _ARM[c]
        w0, w1, w2 = _mv3(P, b + _OR + 9 * j, _AXIS[j, 0], _AXIS[j, 1], _AXIS[j, 2], mode)
        d0 = p0 - P[b + _OP + 3 * j]
        d1 = p1 - P[b + _OP + 3 * j + 1]
        d2 = p2 - P[b + _OP + 3 * j + 2]
        P[_W_JAC + c] = w1 * d2 - w2 * d1
        P[_W_JAC + 4 + c] = w2 * d0 - w0 * d2
        P[_W_JAC + 8 + c] = w0 * d1 - w1 * d0
    _jt_products(P, mode)
    jg0, jg1, jg2 = P[_W_JG], P[_W_JG + 1], P[_W_JG + 2]
    den = jg0**2 + jg1**2 + jg2**2
    for k in range(_NJ):
        P[_QN + k] = P[b + _OQ + k]
    if den <= 1e-300:
        return err
    eta = (e0 * jg0 + e1 * jg1 + e2 * jg2) / den
    biggest = 0.0
    for c in range(4):
        P[_W_G + c] = eta * P[_W_G + c]
        biggest = max(biggest, abs(P[_W_G + c]))
    if biggest > max_step:
        for c in range(4):
            P[_W_G + c] = P[_W_G + c] * (max_step / biggest)
    for c in range(4):
        j = _ARM[c]
        val = P[_QN + j] + P[_W_G + c]
        if val < _LO[j]:
            val = _LO[j]
        elif val > _HI[j]:
            val = _HI[j]
        P[_QN + j] = val
    return err


@nb.njit(cache=True)
def _numpy_arccos(x):
    # numpy's arccos (SIMD builds) can differ in the last bit from the C library's
    with nb.objmode(y="float64"):
        y = float(np.arccos(x))
    return y


@nb.njit(cache=True)
def _auto_palm_pitch(P, s, o0, o1, o2, mode, acos_numpy):
    """`movement._auto_palm_pitch` with `palm_orientation_angle`: eqs. 21-23 through the
    extension/flexion joint; the new pitch angle."""
    b = s * _ROW
    pk = b + _OP + 3 * _LITTLE_MCP
    ix = b + _OP + 3 * _INDEX_MCP
    wr = b + _OP + 3 * _WRIST_J
    el = b + _OP + 3 * _ELBOW
    u0, u1, u2 = P[pk] - P[ix], P[pk + 1] - P[ix + 1], P[pk + 2] - P[ix + 2]
    v0, v1, v2 = P[wr] - P[ix], P[wr + 1] - P[ix + 1], P[wr + 2] - P[ix + 2]
    # the paper's left-handed cross product: the coordinate formula negated (eq. 21)
    x0 = -(u1 * v2 - u2 * v1)
    x1 = -(u2 * v0 - u0 * v2)
    x2 = -(u0 * v1 - u1 * v0)
    nx = _norm(x0, x1, x2, mode)
    x0, x1, x2 = x0 / nx, x1 / nx, x2 / nx
    y0, y1, y2 = P[wr] - P[el], P[wr + 1] - P[el + 1], P[wr + 2] - P[el + 2]
    ny = _norm(y0, y1, y2, mode)
    y0, y1, y2 = y0 / ny, y1 / ny, y2 / ny
    d0, d1, d2 = o0 - P[ix], o1 - P[ix + 1], o2 - P[ix + 2]  # eq. 22
    xd = _dot3(x0, x1, x2, d0, d1, d2, mode)
    yd = _dot3(y0, y1, y2, d0, d1, d2, mode)
    p0 = xd * x0 + yd * y0
    p1 = xd * x1 + yd * y1
    p2 = xd * x2 + yd * y2
    nrm = _norm(p0, p1, p2, mode)
    pitch = P[b + _OQ + _PITCH]
    if nrm < 1e-12:
        return pitch  # d_prj = 0: the angle is undefined and the hand not rotated
    cosine = min(max(_dot3(p0, p1, p2, x0, x1, x2, mode) / nrm, -1.0), 1.0)
    phi = -(_numpy_arccos(cosine) if acos_numpy else np.arccos(cosine))  # eq. 23
    if phi == 0.0:
        return pitch
    a0, a1, a2 = _mv3(
        P, b + _OR + 9 * _PITCH, _AXIS[_PITCH, 0], _AXIS[_PITCH, 1], _AXIS[_PITCH, 2], mode
    )
    # turn in the sense that brings X toward d_prj: dX/dpitch = axis x X
    c0 = a1 * x2 - a2 * x1
    c1 = a2 * x0 - a0 * x2
    c2 = a0 * x1 - a1 * x0
    sign = 1.0 if _dot3(c0, c1, c2, p0, p1, p2, mode) >= 0 else -1.0
    return min(max(pitch - sign * phi, _LO[_PITCH]), _HI[_PITCH])


@nb.njit(cache=True)
def _push_direction(P, s, seg, mode):
    """`movement.push_direction` (PUSH_MODEL "digit")."""
    b = s * _ROW
    if _IS_PALM[seg]:
        return _mv3(P, b + _OR + 9 * _HAND, 0.0, -1.0, 0.0, mode)  # the palm normal
    d0 = 0.0
    d1 = 0.0
    d2 = 0.0
    op = b + _OOP + 3 * seg
    for k in range(_CHAIN_N[seg]):
        j = _CHAIN[seg, k]
        w0, w1, w2 = _mv3(P, b + _OR + 9 * j, _AXIS[j, 0], _AXIS[j, 1], _AXIS[j, 2], mode)
        r0 = P[op] - P[b + _OP + 3 * j]
        r1 = P[op + 1] - P[b + _OP + 3 * j + 1]
        r2 = P[op + 2] - P[b + _OP + 3 * j + 2]
        d0 += w1 * r2 - w2 * r1
        d1 += w2 * r0 - w0 * r2
        d2 += w0 * r1 - w1 * r0
    n = _norm(d0, d1, d2, mode)
    if n < 1e-12:
        on = b + _OON + 3 * seg
        return P[on], P[on + 1], P[on + 2]
    return d0 / n, d1 / n, d2 / n


@nb.njit(cache=True)
def _execute(
    P,
    q0,
    via,
    o,
    v,
    wr,
    w0,
    auto_palm,
    ej,
    el,
    fl,
    it,
    so,
    has_table,
    to,
    path_q,
    path_phase,
    path_rot,
):
    """MG steps 1-7 (`movement.execute`); see `execute_kernel`. Returns (current row,
    outcome, reason, via reached, via residual, effector distance, path length)."""
    via_tol, app_step, max_step, enc_step, tt, pt = fl[0], fl[1], fl[2], fl[3], fl[4], fl[5]
    max_transport, wrist_steps, enc_iter, nbis, mode = it[0], it[1], it[2], it[3], it[4]
    acos_numpy = it[5] != 0
    l0, l1, l2 = el[0], el[1], el[2]
    # Only comparisons of gaps with the tolerances steer the movement: a capsule provably
    # above touch_tolerance need not be measured to the end (the margin dwarfs rounding).
    cut = tt + 1e-6
    # Integers as int64 values, not literals: numba compiles a callee once for each literal
    # argument value it is given.
    zero = it[0] - it[0]
    full = zero - 1  # "all segments" for the checks
    cur = zero  # the row of the current posture
    new = zero + 1  # the row of the posture being tried
    for k in range(_NJ):
        P[_QN + k] = q0[k]
    _try(P, cur, cur, _QN + zero, full, so, has_table, to, cut, mode)
    n = 0

    def record(row, phase, n):
        if n >= path_q.shape[0]:  # (kernel_args sizes the path to its bound)
            raise RuntimeError("execute_kernel: the path outgrew its capacity")
        b = row * _ROW
        for k in range(_NJ):
            path_q[n, k] = P[b + _OQ + k]
        path_phase[n] = phase
        for a in range(3):
            for c in range(3):
                path_rot[n, a, c] = P[b + _OR + 9 * _HAND + 3 * a + c]
        return n + 1

    def set_wrist(row, step):
        if auto_palm:
            P[_QN + _PITCH] = _auto_palm_pitch(P, row, o[0], o[1], o[2], mode, acos_numpy)
        else:
            frac = min(1.0, step / wrist_steps)
            for k in range(3):
                P[_QN + _WRIST[k]] = w0[k] + (wr[k] - w0[k]) * frac

    n = record(cur, 0, n)  # PHASE_TRANSPORT

    # MG step 2: transport to the via point.
    step = 0
    via_reached = False
    err = np.inf
    event = _FREE
    for _ in range(max_transport):
        err = _jt_step(P, cur, via[0], via[1], via[2], ej, l0, l1, l2, max_step, mode)
        if err < via_tol:
            via_reached = True
            break
        step += 1
        set_wrist(cur, step)
        event = _step(P, cur, new, full, nbis, tt, pt, so, has_table, to, cut, mode)
        cur, new = new, cur
        n = record(cur, 0, n)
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
        p0, p1, p2 = _effector(P, cur, ej, l0, l1, l2, mode)
        n_app = max(1, int(np.ceil(_norm(o[0] - p0, o[1] - p1, o[2] - p2, mode) / app_step)))
        nf = _FINGERS.shape[0]
        q_f0 = np.empty(nf)
        for f in range(nf):
            q_f0[f] = P[cur * _ROW + _OQ + _FINGERS[f]]
        for k in range(1, n_app + 1):
            frac = k / n_app
            _jt_step(
                P,
                cur,
                p0 + (o[0] - p0) * frac,
                p1 + (o[1] - p1) * frac,
                p2 + (o[2] - p2) * frac,
                ej,
                l0,
                l1,
                l2,
                max_step,
                mode,
            )
            step += 1
            set_wrist(cur, step)
            for f in range(nf):
                jf = _FINGERS[f]
                P[_QN + jf] = q_f0[f] + (_HI[jf] * v - q_f0[f]) * frac
            event = _step(P, cur, new, full, nbis, tt, pt, so, has_table, to, cut, mode)
            cur, new = new, cur
            n = record(cur, 1, n)  # PHASE_APPROACH
            if event != _FREE:
                break
        if event == _TABLE:
            outcome = OUT_TABLE
            why = WHY_APPROACH_TABLE
        elif event == _FREE:
            p0, p1, p2 = _effector(P, cur, ej, l0, l1, l2, mode)
            dist = _norm(p0 - o[0], p1 - o[1], p2 - o[2], mode)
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
                og, tg = _worst(P, cur, j)
                if og <= tt or tg <= tt:
                    stopped[j] = True
                    continue
                for k in range(_NJ):
                    P[_QN + k] = P[cur * _ROW + _OQ + k]
                P[_QN + j] = min(P[_QN + j] + enc_step, _HI[j])
                c = _step(P, cur, new, j, nbis, tt, pt, so, has_table, to, cut, mode)
                cur, new = new, cur
                moved = True
                if c == _TABLE:
                    table_touched = True
                if c != _FREE or P[_QN + j] >= _HI[j]:
                    stopped[j] = True
            if moved:
                n = record(cur, 2, n)  # PHASE_ENCLOSURE
            done = True
            for f in range(nf):
                if not stopped[_FINGERS[f]]:
                    done = False
            if done:
                break
        if table_touched or _worst(P, cur, full)[1] <= tt:
            outcome = OUT_TABLE
            why = WHY_ENCLOSURE_TABLE
    return cur, outcome, why, via_reached, via_res, dist, n


@nb.njit(cache=True)
def _finish(P, cur, outcome, tt, mode):
    """The table-hit mask, the contact list (MG step 6, `movement._contact_list`) and the palm
    frame (`palm_frame`) of row cur."""
    b = cur * _ROW
    table_hit = np.zeros(_NS, dtype=np.bool_)
    for i in range(_NS):
        table_hit[i] = P[b + _OTG + i] <= tt
    c_seg = np.empty(_HAND_SEGS.shape[0] + 1, dtype=np.int64)
    m = 1  # row 0 is kept for the palm
    palm_best = -1
    if outcome != OUT_NO_CONTACT:
        for k in range(_HAND_SEGS.shape[0]):
            i = _HAND_SEGS[k]
            g = P[b + _OOG + i]
            if g > tt:
                continue
            if _IS_PALM[i]:
                if palm_best < 0 or g < P[b + _OOG + palm_best]:
                    palm_best = i
                continue
            c_seg[m] = i
            m += 1
    first = 1
    if palm_best >= 0:
        c_seg[0] = palm_best  # the palm's capsules as one contact, first
        first = 0
    seg = c_seg[first:m].copy()
    nc = seg.shape[0]
    pts = np.empty((nc, 3))
    nrm = np.empty((nc, 3))
    dirs = np.empty((nc, 3))
    gaps = np.empty(nc)
    for r in range(nc):
        i = seg[r]
        for a in range(3):
            pts[r, a] = P[b + _OOP + 3 * i + a]
            nrm[r, a] = P[b + _OON + 3 * i + a]
        gaps[r] = P[b + _OOG + i]
        dirs[r, 0], dirs[r, 1], dirs[r, 2] = _push_direction(P, cur, i, mode)
    center = np.empty(3)
    for a in range(3):
        center[a] = (
            P[b + _OP + 3 * _INDEX_MCP + a]
            + P[b + _OP + 3 * _LITTLE_MCP + a]
            + P[b + _OP + 3 * _WRIST_J + a]
        ) / 3.0
    normal = np.empty(3)
    normal[0], normal[1], normal[2] = _mv3(P, b + _OR + 9 * _HAND, 0.0, -1.0, 0.0, mode)
    q_final = np.empty(_NJ)
    for k in range(_NJ):
        q_final[k] = P[b + _OQ + k]
    return table_hit, seg, pts, nrm, dirs, gaps, center, normal, q_final


@nb.njit(cache=True)
def _ray_cast(P, so, o0, o1, o2, d0, d1, d2, max_dist, mode):
    """`ilgm.world.sdf.ray_cast`: (t, point, inward normal), t = -1 for a miss."""
    t = 0.0
    for _ in range(200):
        x0 = o0 + t * d0
        x1 = o1 + t * d1
        x2 = o2 + t * d2
        dist, n0, n1, n2 = _sdf(P, so, x0, x1, x2, mode)
        if dist < 1e-4:
            return t, x0, x1, x2, -n0, -n1, -n2
        t += dist
        if t > max_dist:
            break
    return -1.0, o0, o1, o2, 0.0, 0.0, 0.0


@nb.njit(cache=True)
def _bearing(nrm, dirs, mode):
    """`trial.bears_force` of each contact: its push goes into the object, d . N > 0 (D1)."""
    out = np.empty(nrm.shape[0], dtype=np.bool_)
    for r in range(nrm.shape[0]):
        out[r] = (
            _dot3(dirs[r, 0], dirs[r, 1], dirs[r, 2], nrm[r, 0], nrm[r, 1], nrm[r, 2], mode) > 0.0
        )
    return out


@nb.njit(cache=True)
def _virtual_palm(P, so, seg, nrm, dirs, bearing, center, normal, palm_threshold, out, mode):
    """The palm as a virtual finger (D10) for a trial whose outcome is "contact", as
    `trial.evaluate_trial` adds it: `virtual_palm.virtual_palm_contact` over the force-bearing
    contacts, and not when the palm touches without bearing force. Whether it joins; its
    point, inward normal and gap go to out[0:3], out[3:6], out[6] (it pushes along the palm
    normal)."""
    m = seg.shape[0]
    palm = m > 0 and _IS_PALM[seg[0]]  # the palm's contact, if any, comes first
    if palm and bearing[0]:
        return False  # the palm bears force already
    push = 0.0  # the pushing fingers' net push along the palm normal: < 0 toward the palm
    fingers = 0
    for r in range(m):
        if _IS_PALM[seg[r]] or not bearing[r]:
            continue
        fingers += 1
        dn = _dot3(dirs[r, 0], dirs[r, 1], dirs[r, 2], nrm[r, 0], nrm[r, 1], nrm[r, 2], mode)
        nn = _dot3(nrm[r, 0], nrm[r, 1], nrm[r, 2], normal[0], normal[1], normal[2], mode)
        push += dn * nn
    if fingers == 0 or push >= 0:
        return False
    k = _norm(normal[0], normal[1], normal[2], mode)
    t, x0, x1, x2, n0, n1, n2 = _ray_cast(
        P,
        so,
        center[0],
        center[1],
        center[2],
        normal[0] / k,
        normal[1] / k,
        normal[2] / k,
        palm_threshold,
        mode,
    )
    if t < 0 or t > palm_threshold or palm:
        return False
    out[0], out[1], out[2] = x0, x1, x2
    out[3], out[4], out[5] = n0, n1, n2
    out[6] = t
    return True


@nb.njit(cache=True)
def execute_kernel(
    q0,
    via,
    o,
    v,
    wr,
    w0,
    auto_palm,
    eff_joint,
    eff_local,
    fl,
    it,
    O,
    has_table,
    T,
    cap,
    palm_threshold,
    stats,
):
    """One trial's movement (MG steps 1-7) and, for palm_threshold >= 0, the palm's virtual
    contact (D10), over plain arrays.

    q0 (19,) the start posture; via (3,) the via point o + h; o (3,) the object's centre; v
    the enclosure rate; wr, w0 (3,) the wrist's target and start (radians); eff_joint,
    eff_local the Reach2Target point; fl = (via_tolerance, approach_step, max_joint_step,
    enclosure_step, touch_tolerance, penetration_tolerance) and it = (max_transport_steps,
    wrist_steps, enclosure_iterations, bisection_steps, BLAS mode, numpy arccos) from
    MotorSettings and `arithmetic()`; O, T the packed solids (`pack_solid`); cap the path's
    capacity; stats (N_STATS,) int64 counters, added to. `kernel_args` packs all of them.

    Returns (outcome, reason code, via reached, virtual palm?, contacts bearing no force,
    path_q, path_phase, path_hand_rotation, F, seg, C): F = q_final (19), palm centre (3), palm
    normal (3), the virtual palm's point, inward normal and gap (7), via residual, effector
    distance (no contact), table-hit mask (17) (offsets _F_*); seg the contact list's segments
    (the palm first, if it touches), C its rows: point, inward normal, push direction, gap,
    bears force (D1) (_C_*). Few arrays: each returned array costs a microsecond to box.
    """
    so = _W_SOLIDS + 0 * O.shape[0]  # an int64, not a literal (see _execute)
    to = so + O.shape[0]
    W = np.zeros(to + T.shape[0])
    W[so:to] = O
    W[to:] = T
    W[_W_DIRTY] = _ALL
    for r in range(2):
        for j in range(_NJ):
            W[r * _ROW + _OCS + 3 * j] = np.nan  # no cosine and sine yet
    P = _data(W)
    path_q = np.empty((cap, _NJ))
    path_phase = np.empty(cap, dtype=np.int8)
    path_rot = np.empty((cap, 3, 3))
    cur, outcome, why, via_reached, via_res, dist, n = _execute(
        P,
        q0,
        via,
        o,
        v,
        wr,
        w0,
        auto_palm,
        eff_joint,
        eff_local,
        fl,
        it,
        so,
        has_table,
        to,
        path_q,
        path_phase,
        path_rot,
    )
    mode = it[4]
    table_hit, seg, pts, nrm, dirs, gaps, center, normal, q_final = _finish(
        P, cur, outcome, fl[4], mode
    )
    bearing = _bearing(nrm, dirs, mode)
    F = np.zeros(_F_SIZE)
    has_vp = False
    if outcome == OUT_CONTACT and palm_threshold >= 0:
        has_vp = _virtual_palm(
            P,
            so,
            seg,
            nrm,
            dirs,
            bearing,
            center,
            normal,
            palm_threshold,
            F[_F_VP : _F_VP + 7],
            mode,
        )
    F[_F_Q : _F_Q + _NJ] = q_final
    F[_F_CENTER : _F_CENTER + 3] = center
    F[_F_NORMAL : _F_NORMAL + 3] = normal
    F[_F_VIA_RES] = via_res
    F[_F_DIST] = dist
    for i in range(_NS):
        if table_hit[i]:
            F[_F_HIT + i] = 1.0
            F[_F_NHIT] += 1.0
    nc = seg.shape[0]
    C = np.empty((nc, _C_SIZE))
    non_bearing = 0
    for r in range(nc):
        for a in range(3):
            C[r, _C_POINT + a] = pts[r, a]
            C[r, _C_NORMAL + a] = nrm[r, a]
            C[r, _C_DIR + a] = dirs[r, a]
        C[r, _C_GAP] = gaps[r]
        C[r, _C_BEARS] = 1.0 if bearing[r] else 0.0
        non_bearing += 0 if bearing[r] else 1
    # (W itself is read last: numba frees an array after its last use, and P points into it)
    W[_W_STATS + _ST_TRIALS] += 1.0
    W[_W_STATS + _ST_STEPS] += n
    for k in range(N_STATS):
        stats[k] += int(W[_W_STATS + k])
    return (
        outcome,
        why,
        via_reached,
        has_vp,
        non_bearing,
        path_q[:n].copy(),
        path_phase[:n].copy(),
        path_rot[:n].copy(),
        F,
        seg,
        C,
    )


@nb.njit(cache=True)
def solid_distance(S, x, mode):
    """(distance, outward normal) of point x to the packed solid S (`ilgm.world.sdf.sdf`)."""
    W = S.copy()
    d, n0, n1, n2 = _sdf(_data(W), 0, x[0], x[1], x[2], mode)
    n = np.empty(3)
    n[0], n[1], n[2] = n0, n1, n2
    return d + 0.0 * W[0], n


@nb.njit(cache=True)
def capsule_gap(S, a, b, radius, cut, mode):
    """(gap, surface point, inward normal, cut) of the capsule (a, b, radius) and the packed
    solid S: `ilgm.world.sdf.segment_gap` when the gap is not provably above `cut`."""
    W = np.zeros(_W_SOLIDS + S.shape[0])
    W[_W_SOLIDS:] = S
    g, p0, p1, p2, n0, n1, n2, was_cut = _segment_gap(
        _data(W), _W_SOLIDS, a[0], a[1], a[2], b[0], b[1], b[2], radius, cut, mode
    )
    p = np.empty(3)
    n = np.empty(3)
    p[0], p[1], p[2] = p0, p1, p2
    n[0], n[1], n[2] = n0, n1, n2
    return g + 0.0 * W[0], p, n, was_cut


# ---------------------------------------------------------------------------------------------
# Calibration: does the fused pattern reproduce this machine's BLAS, and numpy's arccos the C
# library's? Checked once per process on random products.


@nb.njit(cache=True)
def _emulation_mismatches(a, b, x, y):
    """Products where the fused pattern differs from numba's BLAS (3x3 @ 3x3, 3x3 @ 3, the
    Jacobian's two, the dot product) over the rows of the inputs."""
    bad = 0
    W = np.zeros(_W_SOLIDS)
    P = _data(W)
    for k in range(a.shape[0]):
        ref = a[k] @ b[k]
        for r in range(3):
            for c in range(3):
                if (
                    _fused3(a[k, r, 0], a[k, r, 1], a[k, r, 2], b[k, 0, c], b[k, 1, c], b[k, 2, c])
                    != ref[r, c]
                ):
                    bad += 1
        ref_v = a[k] @ x[k]
        for r in range(3):
            for c in range(3):
                P[3 * r + c] = a[k, r, c]
        v0, v1, v2 = _mv3(P, 0, x[k, 0], x[k, 1], x[k, 2], BLAS_EMULATED)
        if v0 != ref_v[0] or v1 != ref_v[1] or v2 != ref_v[2]:
            bad += 1
        if _dot3(x[k, 0], x[k, 1], x[k, 2], y[k, 0], y[k, 1], y[k, 2], BLAS_EMULATED) != np.dot(
            x[k], y[k]
        ):
            bad += 1
        for r in range(3):
            for c in range(3):
                P[_W_JAC + 4 * r + c] = a[k, r, c]
            P[_W_JAC + 4 * r + 3] = b[k, r, 0]
            P[_W_E + r] = y[k, r]
        _jt_products(P, BLAS_EMULATED)
        fused = W[_W_G : _W_JG + 3].copy()
        _jt_products(P, BLAS_CALLED)
        for c in range(7):
            if fused[c] != W[_W_G + c]:
                bad += 1
    return bad


@nb.njit(cache=True)
def _blas_mv(a, x):
    return a @ x


@nb.njit(cache=True)
def _blas_dot(x, y):
    return np.dot(x, y)


_CALIBRATION: dict[str, int] = {}
_RAD = math.pi / 180.0  # numpy's radians multiplies by this


def _calibrate() -> tuple[int, int]:
    """(BLAS mode, numpy arccos flag), decided once per process."""
    if not _CALIBRATION:
        rng = np.random.default_rng(20040704)
        n = 400
        scale = 10.0 ** rng.integers(-3, 4, size=(n, 1, 1))
        a = rng.normal(size=(n, 3, 3)) * scale
        b = rng.normal(size=(n, 3, 3))
        x = rng.normal(size=(n, 3)) * scale[:, 0]
        y = rng.normal(size=(n, 3))
        bad = int(_emulation_mismatches(a, b, x, y))
        # the reference's Python side multiplies with numpy: it must agree with numba's BLAS
        for k in range(64):
            if not (
                np.array_equal(a[k] @ x[k], _blas_mv(a[k], x[k]))
                and np.dot(x[k], y[k]) == _blas_dot(x[k], y[k])
            ):
                bad += 1
        c = np.concatenate([rng.uniform(-1.0, 1.0, 2000), 1.0 - rng.uniform(0.0, 1e-6, 2000)])
        acos_numpy = any(float(np.arccos(u)) != math.acos(float(u)) for u in c)
        # eq. 17's sines and cosines and degrees to radians (the via point, the wrist target)
        deg = [float(u) for u in rng.uniform(-180.0, 180.0, 4000)]
        trig_numpy = any(
            float(np.radians(u)) != u * _RAD
            or float(np.cos(np.radians(u))) != math.cos(u * _RAD)
            or float(np.sin(np.radians(u))) != math.sin(u * _RAD)
            for u in deg
        )
        _CALIBRATION["mode"] = BLAS_EMULATED if bad == 0 else BLAS_CALLED
        _CALIBRATION["acos_numpy"] = int(acos_numpy)
        _CALIBRATION["trig_numpy"] = int(trig_numpy)
        _CALIBRATION["mismatches"] = bad
    return _CALIBRATION["mode"], _CALIBRATION["acos_numpy"]


def arithmetic() -> dict[str, object]:
    """How the kernel reproduces the reference's rounding on this machine: "blas" is
    "emulated" (OpenBLAS's fused pattern, fast) or "called" (BLAS itself); "arccos" is
    "numpy" (numpy's SIMD arccos, called through the interpreter) or "libm" (the same
    numbers); "trig" likewise for eq. 17's sine and cosine, computed in Python."""
    mode, acos_numpy = _calibrate()
    return {
        "blas": "emulated" if mode == BLAS_EMULATED else "called",
        "arccos": "numpy" if acos_numpy else "libm",
        "trig": "numpy" if _CALIBRATION["trig_numpy"] else "libm",
        "mismatches": _CALIBRATION["mismatches"],
    }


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
_NO_TABLE = np.zeros(_S_HEAD)
_NO_TABLE[_S_KIND] = KIND_BOX
_CONTACT_NAMES = tuple("palm" if _IS_PALM[i] else SEGMENT_NAMES[i] for i in range(N_SEGMENTS))


def packed_scene(scene: Scene) -> tuple:
    """(object array, has_table, table array, centre o, o's distance from the shoulder);
    cached per Scene object (scenes are immutable)."""
    hit = _SCENES.get(id(scene))
    if hit is not None and hit[0] is scene:
        return hit[1]
    if not isinstance(scene, Scene):
        raise TypeError(f"execute: scene must be a Scene, got {type(scene).__name__}")
    t = scene.table_solid()
    packed = (
        pack_solid(scene.object_solid()),
        t is not None,
        pack_solid(t) if t is not None else _NO_TABLE,
        scene.center,
        float(np.linalg.norm(scene.center - SHOULDER)),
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
    mode, acos_numpy = _calibrate()
    it = np.array(
        [
            s.max_transport_steps,
            s.wrist_steps,
            s.enclosure_iterations,
            s.bisection_steps,
            mode,
            acos_numpy,
        ],
        dtype=np.int64,
    )
    w0 = np.radians(np.asarray(s.start_wrist_deg, dtype=np.float64))
    packed = (fl, it, w0)
    if len(_SETTINGS) >= _CACHE_MAX:
        _SETTINGS.clear()
    _SETTINGS[id(s)] = (s, packed)
    return packed


def _start_posture(start_arm_deg, w0: np.ndarray) -> np.ndarray:
    key = (None if start_arm_deg is None else tuple(float(x) for x in start_arm_deg), w0.tobytes())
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


def kernel_args(
    plan: MotorPlan,
    scene: Scene,
    reach_target: str,
    auto_palm: bool,
    settings: MotorSettings,
    start_arm_deg,
    palm_threshold: float,
    stats: np.ndarray,
) -> tuple[tuple, np.ndarray, float]:
    """Validate as `execute` does and pack `execute_kernel`'s arguments; returns (arguments,
    via point, the arm's reach)."""
    if not isinstance(plan, MotorPlan):
        raise TypeError(f"execute: plan must be a MotorPlan, got {type(plan).__name__}")
    if auto_palm and plan.r is not None:
        raise ValueError("execute: auto_palm drives the wrist, so plan.r must be None")
    eff_joint, eff_local, reach = _target(reach_target)
    obj, has_table, tab, o, span = packed_scene(scene)
    fl, it, w0 = _packed_settings(settings)
    q0 = _start_posture(start_arm_deg, w0)
    if _CALIBRATION["trig_numpy"]:
        via = o + plan.offset()
        wr = w0 if plan.r is None else np.radians(np.asarray(plan.r, dtype=np.float64))
    else:  # the same numbers as plan.offset() and np.radians, without numpy's scalar costs
        az, el, rad = plan.h
        a = az * _RAD
        b = el * _RAD
        via = np.array(
            (
                o[0] + rad * math.cos(b) * math.sin(a),
                o[1] + rad * math.sin(b),
                o[2] + -rad * math.cos(b) * math.cos(a),
            )
        )
        r = plan.r
        wr = w0 if r is None else np.array((r[0] * _RAD, r[1] * _RAD, r[2] * _RAD))
    # The path's capacity: the start, every transport step, the approach (at most the
    # effector's distance to o in approach steps: the effector stays within reach of the
    # shoulder) and every reflex iteration.
    cap = 3 + int(it[0]) + int(math.ceil((span + reach) / fl[1])) + int(it[2])
    args = (
        q0,
        via,
        o,
        float(plan.v),
        wr,
        w0,
        bool(auto_palm),
        eff_joint,
        eff_local,
        fl,
        it,
        obj,
        has_table,
        tab,
        cap,
        float(palm_threshold),
        stats,
    )
    return args, via, reach


def _reason(via_reached: bool, via_res: float, far: float, reach: float, dist: float) -> str:
    """`execute`'s sentence for a trial that ended without touching the object."""
    if not via_reached:
        why = (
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
        why = "the via point was reached"
    return (
        f"the approach ended without touching the object "
        f"({why}; the effector stopped {dist:.0f} units from the object's "
        "centre)"
    )


def trial_from_kernel(plan: MotorPlan, res: tuple, via: np.ndarray, reach: float) -> Trial:
    """The Trial record of an `execute_kernel` result."""
    outcome, why, via_reached, _vp, _nb, path_q, path_phase, path_rot, F, seg, C = res
    names = _CONTACT_NAMES
    contacts = tuple(
        Contact(
            names[seg[k]],
            C[k, _C_POINT : _C_POINT + 3],
            C[k, _C_NORMAL : _C_NORMAL + 3],
            C[k, _C_DIR : _C_DIR + 3],
            float(C[k, _C_GAP]),
        )
        for k in range(len(seg))
    )
    collided = ()
    if F[_F_NHIT]:
        collided = tuple(SEGMENT_NAMES[i] for i in np.flatnonzero(F[_F_HIT : _F_HIT + _NS]))
    via_res = float(F[_F_VIA_RES])
    if why == WHY_NO_TOUCH:
        far = float(np.linalg.norm(via - SHOULDER))
        reason = _reason(bool(via_reached), via_res, far, reach, float(F[_F_DIST]))
    else:
        reason = _REASONS[why]
    return Trial(
        plan=plan,
        contacts=contacts,
        outcome=_OUTCOMES[outcome],
        reason=reason,
        via_reached=bool(via_reached),
        via_residual=via_res,
        table_collision=bool(collided),
        collided_segments=collided,
        q_final=F[_F_Q : _F_Q + _NJ],
        path_q=path_q,
        path_phase=path_phase,
        path_hand_rotation=path_rot,
        palm_center=F[_F_CENTER : _F_CENTER + 3],
        palm_normal=F[_F_NORMAL : _F_NORMAL + 3],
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
    """`ilgm.motor.execute` compiled: the same arguments, the same `Trial`."""
    args, via, reach = kernel_args(
        plan, scene, reach_target, auto_palm, settings, start_arm_deg, -1.0, _STATS
    )
    return trial_from_kernel(plan, execute_kernel(*args), via, reach)


def trial_stats(reset: bool = False) -> dict[str, int]:
    """The work counters (STAT_NAMES) summed over the fast trials of this process."""
    out = {k: int(v) for k, v in zip(STAT_NAMES, _STATS, strict=True)}
    if reset:
        _STATS[:] = 0
    return out
