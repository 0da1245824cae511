"""Signed distance to the world's solids, compiled: the one geometric primitive the contact
queries are built on.

A solid is packed as plain arrays (kind, centre, rotation, planes, vertices, faces, dims) so
that compiled code can take any object or the table. Distances are exact for all three kinds:
the box, the capped cylinder, and the convex polytope (the dodecahedron), whose distance inside
is the largest signed face-plane distance and outside the distance to the nearest face, edge or
vertex.
"""

from __future__ import annotations

import numba as nb
import numpy as np

KIND_POLYTOPE = 0
KIND_BOX = 1
KIND_CYLINDER = 2


@nb.njit(cache=True)
def sdf(kind, center, rot, planes, verts, faces, dims, x):
    """Signed distance from world point x to the solid (negative inside) and the outward
    unit normal of the nearest surface (the gradient of the distance)."""
    d0 = x[0] - center[0]
    d1 = x[1] - center[1]
    d2 = x[2] - center[2]
    # local = rot^T (x - c)
    lx = rot[0, 0] * d0 + rot[1, 0] * d1 + rot[2, 0] * d2
    ly = rot[0, 1] * d0 + rot[1, 1] * d1 + rot[2, 1] * d2
    lz = rot[0, 2] * d0 + rot[1, 2] * d1 + rot[2, 2] * d2
    nl = np.zeros(3)
    if kind == KIND_POLYTOPE:
        best = -1e300
        kb = 0
        for k in range(planes.shape[0]):
            v = planes[k, 0] * lx + planes[k, 1] * ly + planes[k, 2] * lz - planes[k, 3]
            if v > best:
                best = v
                kb = k
        dist = best
        nl[0] = planes[kb, 0]
        nl[1] = planes[kb, 1]
        nl[2] = planes[kb, 2]
        if best > 0.0:
            # Outside: exact when the projection onto the most-violated face plane falls inside
            # that face; otherwise the nearest point lies on an edge (or vertex).
            px = lx - best * nl[0]
            py = ly - best * nl[1]
            pz = lz - best * nl[2]
            inside = True
            nv = faces.shape[1]
            for e in range(nv):
                a = verts[faces[kb, e]]
                b = verts[faces[kb, (e + 1) % nv]]
                ex, ey, ez = b[0] - a[0], b[1] - a[1], b[2] - a[2]
                wx, wy, wz = px - a[0], py - a[1], pz - a[2]
                cx = ey * wz - ez * wy
                cy = ez * wx - ex * wz
                cz = ex * wy - ey * wx
                if cx * nl[0] + cy * nl[1] + cz * nl[2] < 0.0:
                    inside = False
                    break
            if not inside:
                best_d2 = 1e300
                bx = by = bz = 0.0
                for f in range(faces.shape[0]):
                    for e in range(nv):
                        ia = faces[f, e]
                        ib = faces[f, (e + 1) % nv]
                        if ia > ib:
                            continue  # each edge once (it appears in two faces)
                        a = verts[ia]
                        b = verts[ib]
                        ex, ey, ez = b[0] - a[0], b[1] - a[1], b[2] - a[2]
                        t = ((lx - a[0]) * ex + (ly - a[1]) * ey + (lz - a[2]) * ez) / (
                            ex * ex + ey * ey + ez * ez
                        )
                        t = min(1.0, max(0.0, t))
                        cx = a[0] + t * ex
                        cy = a[1] + t * ey
                        cz = a[2] + t * ez
                        d2 = (lx - cx) ** 2 + (ly - cy) ** 2 + (lz - cz) ** 2
                        if d2 < best_d2:
                            best_d2 = d2
                            bx, by, bz = cx, cy, cz
                dist = np.sqrt(best_d2)
                nl[0] = (lx - bx) / dist
                nl[1] = (ly - by) / dist
                nl[2] = (lz - bz) / dist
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
            nl[0] = np.sign(lx) * m0 / outside
            nl[1] = np.sign(ly) * m1 / outside
            nl[2] = np.sign(lz) * m2 / outside
        else:
            if q0 >= q1 and q0 >= q2:
                dist = q0
                nl[0] = 1.0 if lx >= 0 else -1.0
            elif q1 >= q2:
                dist = q1
                nl[1] = 1.0 if ly >= 0 else -1.0
            else:
                dist = q2
                nl[2] = 1.0 if lz >= 0 else -1.0
    else:
        # Capped cylinder, axis along local x: radius dims[0], half length dims[1].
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
            nl[0] = sx * dx / dist
            nl[1] = ry * dr / dist
            nl[2] = rz * dr / dist
        elif dr > dx:
            dist = dr
            nl[1] = ry
            nl[2] = rz
        else:
            dist = dx
            nl[0] = sx
    n = rot @ nl
    return dist, n


@nb.njit(cache=True)
def segment_gap(a, b, radius, kind, center, rot, planes, verts, faces, dims):
    """Closest approach of the capsule (a, b, radius) to the solid.

    Returns (gap, t, surface point, inward normal): gap is the distance from the capsule's skin
    to the solid (negative: penetration depth), t in [0, 1] the place along a->b. The distance
    along a line to a convex solid is convex, so a golden-section search finds its minimum.
    """
    mid = 0.5 * (a + b)
    half = 0.5 * np.sqrt(np.sum((b - a) ** 2))
    dmid, nmid = sdf(kind, center, rot, planes, verts, faces, dims, mid)
    if dmid - half - radius > 5.0:
        # 1-Lipschitz bound: the capsule cannot be within 5 units; skip the search.
        return dmid - half - radius, 0.5, mid - dmid * nmid, -nmid
    invphi = 0.6180339887498949
    lo = 0.0
    hi = 1.0
    c = hi - invphi * (hi - lo)
    d = lo + invphi * (hi - lo)
    fc, _ = sdf(kind, center, rot, planes, verts, faces, dims, a + c * (b - a))
    fd, _ = sdf(kind, center, rot, planes, verts, faces, dims, a + d * (b - a))
    for _ in range(22):
        if fc < fd:
            hi = d
            d = c
            fd = fc
            c = hi - invphi * (hi - lo)
            fc, _ = sdf(kind, center, rot, planes, verts, faces, dims, a + c * (b - a))
        else:
            lo = c
            c = d
            fc = fd
            d = lo + invphi * (hi - lo)
            fd, _ = sdf(kind, center, rot, planes, verts, faces, dims, a + d * (b - a))
    t = 0.5 * (lo + hi)
    best_t = t
    best, nb_ = sdf(kind, center, rot, planes, verts, faces, dims, a + t * (b - a))
    for te in (0.0, 1.0):
        fe, ne = sdf(kind, center, rot, planes, verts, faces, dims, a + te * (b - a))
        if fe < best:
            best = fe
            nb_ = ne
            best_t = te
    x = a + best_t * (b - a)
    return best - radius, best_t, x - best * nb_, -nb_


@nb.njit(cache=True)
def ray_cast(origin, direction, max_dist, kind, center, rot, planes, verts, faces, dims):
    """Distance along a unit ray to the solid's surface (sphere tracing), or -1 for a miss.

    Returns (t, surface point, inward normal)."""
    t = 0.0
    for _ in range(200):
        x = origin + t * direction
        dist, n = sdf(kind, center, rot, planes, verts, faces, dims, x)
        if dist < 1e-4:
            return t, x, -n
        t += dist
        if t > max_dist:
            break
    return -1.0, origin, np.zeros(3)
