"""Signed distance per solid, compiled: the one geometric primitive the contact queries are
built on.

A solid reaches compiled code as a `SOLID` record: its kind, pose and dimensions, and for the
convex polytope (the dodecahedron) its face planes, face edges and edges. Distances are
exact for all three kinds: the box (the cube, the SE2 table), the capped cylinder (the dowel),
and the convex polytope, whose distance inside is the largest signed face-plane distance and
outside the distance to the nearest face, edge or vertex. (The original simulator's bar, a
hexagonal prism, is a polytope too: `ilgm.world.objects.Cylinder` with sides.)
"""

from __future__ import annotations

import numba as nb
import numpy as np

KIND_POLYTOPE = 0
KIND_BOX = 1
KIND_CYLINDER = 2

# A point within this of a face plane counts as outside it for the edge search (rounding).
FACE_SLACK = 1e-5


# The largest polytope a record holds: the dodecahedron (12 pentagons, 30 edges) and the
# hexagonal prism (8 faces, hexagonal caps; its quadrilateral sides repeat a vertex to six, a
# zero edge that neither the in-face test nor the edge search sees).
MAX_FACES = 12
MAX_FACE_VERTICES = 6
MAX_EDGES = 30

# A convex solid as compiled code takes it: a record (numpy structured type), so that compiled
# functions pass it without reference counting. Local frame: world = center + rot @ local.
SOLID = np.dtype(
    [
        ("kind", np.int64),
        ("center", np.float64, (3,)),
        ("rot", np.float64, (3, 3)),
        ("dims", np.float64, (3,)),  # box half extents, or cylinder (radius, half length, 0)
        ("radius", np.float64),  # a ball about the centre containing the solid
        ("n_faces", np.int64),  # polytope: face planes n.x = d (local)
        ("planes", np.float64, (MAX_FACES, 4)),
        ("n_face_vertices", np.int64),  # each face's edges: start vertex, edge vector
        ("face_edges", np.float64, (MAX_FACES, MAX_FACE_VERTICES, 6)),
        ("n_edges", np.int64),  # each edge once: mask of its two faces, start, vector, |v|^2
        ("edges", np.float64, (MAX_EDGES, 8)),
        ("edge_skip", np.bool_),  # the edge search may skip faces the point lies inside of
    ],
    align=True,
)


def records(dtype: np.dtype, n: int) -> np.ndarray:
    """n zeroed records of a structured dtype: a plain structured array for compiled code
    (numba reads its type fast), a recarray when numba runs as plain Python
    (NUMBA_DISABLE_JIT=1), whose elements take attribute access as compiled records do."""
    out = np.zeros(n, dtype)
    return out.view(np.recarray) if nb.config.DISABLE_JIT else out


def solid_geometry(kind, center, rot, planes, vertices, faces, dims) -> np.ndarray:
    """The record (an array of one) of a solid given as `ilgm.world.objects.Solid` fields;
    compiled functions take its element, `solid_geometry(...)[0]`."""
    g = records(SOLID, 1)
    r = g.view(np.recarray)[0]
    kind = int(kind)
    r.kind = kind
    r.center[:] = np.asarray(center, dtype=np.float64)
    r.rot[:] = np.asarray(rot, dtype=np.float64)
    dims = np.asarray(dims, dtype=np.float64)
    r.dims[:] = dims
    if kind != KIND_POLYTOPE:
        r.radius = float(np.linalg.norm(dims)) if kind == KIND_BOX else float(np.hypot(*dims[:2]))
        return g
    planes = np.asarray(planes, dtype=np.float64)
    verts = np.asarray(vertices, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    k, nv = faces.shape
    edges = []
    for f in range(k):
        for e in range(nv):
            ia, ib = int(faces[f, e]), int(faces[f, (e + 1) % nv])
            if ia >= ib:  # each edge once; a repeated vertex (padding) is no edge
                continue
            other = [
                g2
                for g2 in range(k)
                for e2 in range(nv)
                if faces[g2, e2] == ib and faces[g2, (e2 + 1) % nv] == ia
            ]
            edges.append((ia, ib, f, other[0] if other else f))
    if k > MAX_FACES or nv > MAX_FACE_VERTICES or len(edges) > MAX_EDGES:
        raise ValueError(
            f"solid_geometry: a polytope of {k} faces of {nv} vertices and {len(edges)} edges "
            f"exceeds the record's {MAX_FACES}, {MAX_FACE_VERTICES} and {MAX_EDGES}"
        )
    # Skipping edges is exact when the nearest point's edges all belong to faces the point
    # lies outside of: true where every two faces meeting at a vertex are less than 90 degrees
    # apart (the dodecahedron: 63.4).
    r.edge_skip = all(
        planes[f, :3] @ planes[f2, :3] > 0.0
        for v in range(verts.shape[0])
        for f in range(k)
        if v in faces[f]
        for f2 in range(k)
        if v in faces[f2]
    )
    r.n_faces, r.n_face_vertices, r.n_edges = k, nv, len(edges)
    r.planes[:k] = planes
    for f in range(k):
        for e in range(nv):
            a = verts[faces[f, e]]
            r.face_edges[f, e, :3] = a
            r.face_edges[f, e, 3:] = verts[faces[f, (e + 1) % nv]] - a
    for q, (ia, ib, fa, fb) in enumerate(edges):
        ev = verts[ib] - verts[ia]
        r.edges[q] = (float((1 << fa) | (1 << fb)), *verts[ia], *ev, float(ev @ ev))
    r.radius = float(np.max(np.linalg.norm(verts, axis=1)))
    return g


@nb.njit(cache=True, inline="always")
def polytope_distance(g, lx, ly, lz):
    """Convex polytope, local point: (signed distance, local outward normal)."""
    k = g.n_faces
    best = -1e300
    kb = 0
    mask = 0
    for f in range(k):
        v = g.planes[f, 0] * lx + g.planes[f, 1] * ly + g.planes[f, 2] * lz - g.planes[f, 3]
        if v > best:
            best = v
            kb = f
        if v > -FACE_SLACK:
            mask |= 1 << f
    n0, n1, n2 = g.planes[kb, 0], g.planes[kb, 1], g.planes[kb, 2]
    if best <= 0.0:
        return best, n0, n1, n2  # inside: the least deep face
    # Outside: the projection onto the most violated face plane, if it lies inside that face.
    px, py, pz = lx - best * n0, ly - best * n1, lz - best * n2
    fe = g.face_edges
    in_face = True
    for e in range(g.n_face_vertices):
        wx, wy, wz = px - fe[kb, e, 0], py - fe[kb, e, 1], pz - fe[kb, e, 2]
        ex, ey, ez = fe[kb, e, 3], fe[kb, e, 4], fe[kb, e, 5]
        cx = ey * wz - ez * wy
        cy = ez * wx - ex * wz
        cz = ex * wy - ey * wx
        if cx * n0 + cy * n1 + cz * n2 < 0.0:
            in_face = False
            break
    if in_face:
        return best, n0, n1, n2
    # Else the nearest edge or vertex, among the edges of the faces the point lies outside of.
    if not g.edge_skip:
        mask = -1
    best_d2 = 1e300
    bx = by = bz = 0.0
    ed = g.edges
    for q in range(g.n_edges):
        if (mask & int(ed[q, 0])) == 0:
            continue
        ax, ay, az = ed[q, 1], ed[q, 2], ed[q, 3]
        ex, ey, ez = ed[q, 4], ed[q, 5], ed[q, 6]
        t = ((lx - ax) * ex + (ly - ay) * ey + (lz - az) * ez) / ed[q, 7]
        t = min(1.0, max(0.0, t))
        cx, cy, cz = ax + t * ex, ay + t * ey, az + t * ez
        dd = (lx - cx) ** 2 + (ly - cy) ** 2 + (lz - cz) ** 2
        if dd < best_d2:
            best_d2 = dd
            bx, by, bz = cx, cy, cz
    dist = np.sqrt(best_d2)
    return dist, (lx - bx) / dist, (ly - by) / dist, (lz - bz) / dist


@nb.njit(cache=True, inline="always")
def box_distance(g, lx, ly, lz):
    """Box of half extents dims, local point: (signed distance, local outward normal)."""
    q0 = abs(lx) - g.dims[0]
    q1 = abs(ly) - g.dims[1]
    q2 = abs(lz) - g.dims[2]
    m0, m1, m2 = max(q0, 0.0), max(q1, 0.0), max(q2, 0.0)
    outside = np.sqrt(m0 * m0 + m1 * m1 + m2 * m2)
    if outside > 0.0:
        return (
            outside,
            np.sign(lx) * m0 / outside,
            np.sign(ly) * m1 / outside,
            np.sign(lz) * m2 / outside,
        )
    if q0 >= q1 and q0 >= q2:
        return q0, 1.0 if lx >= 0 else -1.0, 0.0, 0.0
    if q1 >= q2:
        return q1, 0.0, 1.0 if ly >= 0 else -1.0, 0.0
    return q2, 0.0, 0.0, 1.0 if lz >= 0 else -1.0


@nb.njit(cache=True, inline="always")
def cylinder_distance(g, lx, ly, lz):
    """Capped cylinder along local x (radius dims[0], half length dims[1]), local point:
    (signed distance, local outward normal)."""
    rad = np.sqrt(ly * ly + lz * lz)
    ry, rz = (ly / rad, lz / rad) if rad > 1e-12 else (1.0, 0.0)
    dr = rad - g.dims[0]
    dx = abs(lx) - g.dims[1]
    sx = 1.0 if lx >= 0 else -1.0
    if dr > 0.0 and dx > 0.0:
        dist = np.sqrt(dr * dr + dx * dx)
        return dist, sx * dx / dist, ry * dr / dist, rz * dr / dist
    if dr > dx:
        return dr, 0.0, ry, rz
    return dx, sx, 0.0, 0.0


@nb.njit(cache=True)
def signed_distance(g, x0, x1, x2):
    """(signed distance, world outward unit normal) of world point x to the solid g."""
    c, r = g.center, g.rot
    d0, d1, d2 = x0 - c[0], x1 - c[1], x2 - c[2]
    # local = rot^T (x - c)
    lx = r[0, 0] * d0 + r[1, 0] * d1 + r[2, 0] * d2
    ly = r[0, 1] * d0 + r[1, 1] * d1 + r[2, 1] * d2
    lz = r[0, 2] * d0 + r[1, 2] * d1 + r[2, 2] * d2
    if g.kind == KIND_POLYTOPE:
        dist, n0, n1, n2 = polytope_distance(g, lx, ly, lz)
    elif g.kind == KIND_BOX:
        dist, n0, n1, n2 = box_distance(g, lx, ly, lz)
    else:
        dist, n0, n1, n2 = cylinder_distance(g, lx, ly, lz)
    return (
        dist,
        r[0, 0] * n0 + r[0, 1] * n1 + r[0, 2] * n2,
        r[1, 0] * n0 + r[1, 1] * n1 + r[1, 2] * n2,
        r[2, 0] * n0 + r[2, 1] * n1 + r[2, 2] * n2,
    )
