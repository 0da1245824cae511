"""Segment-solid contact: how far a capsule (a body segment) is from a solid, where it touches
and along which normal; and the first surface point along a ray (the palm's virtual finger).

Only comparisons of gaps with the touch tolerance steer the movement, so `capsule_gap` takes a
`cut`: a capsule provably farther than `cut` (a lower bound from a ball about the solid, a
box's face planes, or the golden-section search's bracket) is reported with that bound and no
point; a capsule that may be closer gets the full search.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.world.solids import KIND_BOX, KIND_POLYTOPE, signed_distance

INV_PHI = 0.6180339887498949
GOLDEN_STEPS = 22


@nb.njit(cache=True, inline="always")
def _lower_bound_from_shape(g, a0, a1, a2, e0, e1, e2, radius):
    """A cheap lower bound on the capsule's gap: the segment against a ball containing the
    polytope, or, for a box, each face plane's distance (linear along the segment)."""
    if g.kind == KIND_POLYTOPE:
        c0, c1, c2 = g.center[0] - a0, g.center[1] - a1, g.center[2] - a2
        ee = e0 * e0 + e1 * e1 + e2 * e2
        t = (c0 * e0 + c1 * e1 + c2 * e2) / ee if ee > 0.0 else 0.0
        t = min(1.0, max(0.0, t))
        far = np.sqrt((c0 - t * e0) ** 2 + (c1 - t * e1) ** 2 + (c2 - t * e2) ** 2)
        return far * (1.0 - 1e-12) - g.radius - radius
    if g.kind == KIND_BOX:
        r = g.rot
        da0, da1, da2 = a0 - g.center[0], a1 - g.center[1], a2 - g.center[2]
        db0, db1, db2 = da0 + e0, da1 + e1, da2 + e2
        lb = -np.inf
        for k in range(3):
            la = r[0, k] * da0 + r[1, k] * da1 + r[2, k] * da2
            lbk = r[0, k] * db0 + r[1, k] * db1 + r[2, k] * db2
            h = g.dims[k]
            lb = max(lb, min(la, lbk) - h, min(-la, -lbk) - h)
        return lb - 1e-9 * (1.0 + abs(lb)) - radius  # slack for rounding
    return -np.inf


@nb.njit(cache=True)
def capsule_gap(g, a0, a1, a2, b0, b1, b2, radius, cut):
    """The capsule (segment a-b, radius) against the solid g: (gap, surface point (3), inward
    normal (3), cut). gap is skin to surface (negative: penetration depth). With cut = True
    the gap is only a lower bound above `cut` and the point and normal are zeros.

    The distance along a line to a convex solid is convex, so a golden-section search finds
    its minimum; the ends are compared too."""
    e0, e1, e2 = b0 - a0, b1 - a1, b2 - a2
    lb = _lower_bound_from_shape(g, a0, a1, a2, e0, e1, e2, radius)
    if lb > cut:
        return lb, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
    half = 0.5 * np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    m0, m1, m2 = a0 + 0.5 * e0, a1 + 0.5 * e1, a2 + 0.5 * e2
    dmid, nm0, nm1, nm2 = signed_distance(g, m0, m1, m2)
    clear = dmid - half - radius  # the distance is 1-Lipschitz: no point of the capsule nearer
    if clear > cut:
        return clear, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
    if clear > 5.0:  # far enough that the midpoint's foot serves as the contact point
        return clear, m0 - dmid * nm0, m1 - dmid * nm1, m2 - dmid * nm2, -nm0, -nm1, -nm2, False
    length = 2.0 * half
    lo, hi = 0.0, 1.0
    c = hi - INV_PHI * (hi - lo)
    d = lo + INV_PHI * (hi - lo)
    fc = signed_distance(g, a0 + c * e0, a1 + c * e1, a2 + c * e2)[0]
    fd = signed_distance(g, a0 + d * e0, a1 + d * e1, a2 + d * e2)[0]
    for _ in range(GOLDEN_STEPS):
        # A lower bound over the capsule: f is convex, so outside [c, d] it lies above the
        # chord through c and d (slope s), and it is length-Lipschitz in t.
        s = (fd - fc) / (d - c)
        left = fc - min(max(s, 0.0), length) * (c - lo)
        right = fd - min(max(-s, 0.0), length) * (hi - d)
        bound = min(left, right, 0.5 * (fc + fd - length * (d - c)))
        if bound - radius > cut:
            return bound - radius, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, True
        if fc < fd:
            hi, d, fd = d, c, fc
            c = hi - INV_PHI * (hi - lo)
            fc = signed_distance(g, a0 + c * e0, a1 + c * e1, a2 + c * e2)[0]
        else:
            lo, c, fc = c, d, fd
            d = lo + INV_PHI * (hi - lo)
            fd = signed_distance(g, a0 + d * e0, a1 + d * e1, a2 + d * e2)[0]
    best_t = 0.5 * (lo + hi)
    best, n0, n1, n2 = signed_distance(g, a0 + best_t * e0, a1 + best_t * e1, a2 + best_t * e2)
    for t in (0.0, 1.0):
        f, f0, f1, f2 = signed_distance(g, a0 + t * e0, a1 + t * e1, a2 + t * e2)
        if f < best:
            best, n0, n1, n2, best_t = f, f0, f1, f2, t
    x0, x1, x2 = a0 + best_t * e0, a1 + best_t * e1, a2 + best_t * e2
    return best - radius, x0 - best * n0, x1 - best * n1, x2 - best * n2, -n0, -n1, -n2, False


@nb.njit(cache=True)
def ray_to_surface(g, o0, o1, o2, d0, d1, d2, max_dist):
    """Sphere tracing along the unit ray o + t d: (t, surface point (3), inward normal (3)),
    t = -1 for a miss within max_dist."""
    t = 0.0
    for _ in range(200):
        x0, x1, x2 = o0 + t * d0, o1 + t * d1, o2 + t * d2
        dist, n0, n1, n2 = signed_distance(g, x0, x1, x2)
        if dist < 1e-4:
            return t, x0, x1, x2, -n0, -n1, -n2
        t += dist
        if t > max_dist:
            break
    return -1.0, o0, o1, o2, 0.0, 0.0, 0.0


@nb.njit(cache=True)
def capsule_depths(solids, seg_a, seg_b, radius, which):
    """How deep each capsule `which[k]` (from seg_a to seg_b, of its radius) is inside the
    solid `solids[0]`: max(0, -gap), 0 for the capsules not asked (one call for a posture's
    segments, the physics' check of a start in penetration)."""
    g = solids[0]
    out = np.zeros(seg_a.shape[0])
    for k in range(which.shape[0]):
        i = which[k]
        a, b = seg_a[i], seg_b[i]
        gap = capsule_gap(g, a[0], a[1], a[2], b[0], b[1], b[2], radius[i], np.inf)[0]
        out[i] = max(0.0, -gap)
    return out
