"""MG step 6: the contact list, the push directions (D1), which contacts bear force, and the
palm as a virtual finger (D10).

One contact per touching hand segment; the palm's capsules count as one "palm" contact, listed
first. A contact's push direction is where its point moves when its digit flexes: the sum over
the digit's joints up to the segment of axis x (point - joint); for the palm, the palm normal.
A contact bears force only if it pushes into the object, d . N > 0 (the back of a finger
could only pull; docs/decisions.md, D1). A contact's point and normal are the object's surface
point nearest the segment, or (contactFace = crossed, on a polytope) where the segment's centre
line crosses the first crossed face, as the simulator's `segmentIntersection` finds them.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    DIGIT_CHAIN,
    DIGIT_CHAIN_LENGTH,
    HAND_JOINT,
    HAND_SEGMENTS,
    INDEX_KNUCKLE,
    IS_PALM,
    LITTLE_KNUCKLE,
    PALM_NORMAL_LOCAL,
    WRIST_JOINT,
)
from ilgm.body.kinematics import direction_of
from ilgm.world.contact import ray_to_surface
from ilgm.world.solids import KIND_POLYTOPE, signed_distance

# One entry of the contact list (a record; the list is an array of them).
CONTACT = np.dtype(
    [
        ("segment", np.int64),  # segment index (a palm capsule for the palm contact, first)
        ("point", np.float64, (3,)),  # on the object's surface
        ("normal", np.float64, (3,)),  # inward surface normal
        ("direction", np.float64, (3,)),  # unit push direction (D1)
        ("gap", np.float64),  # skin to surface at the end (negative: penetration)
        ("bears_force", np.bool_),  # d . N > 0
    ],
    align=True,
)


@nb.njit(cache=True)
def palm_frame(p):
    """Palm centre (mean of the index and little knuckles and the wrist, as the original) and
    the palm normal (out of the palm), as two 3-vectors."""
    center = (p.pos[INDEX_KNUCKLE] + p.pos[LITTLE_KNUCKLE] + p.pos[WRIST_JOINT]) / 3.0
    n = PALM_NORMAL_LOCAL
    normal = np.empty(3)
    normal[0], normal[1], normal[2] = direction_of(p.rot, HAND_JOINT, n[0], n[1], n[2])
    return center, normal


@nb.njit(cache=True)
def closest_on_segment(p, i, x0, x1, x2):
    """The point of segment i's centre line nearest the point x."""
    a, b = p.seg_a[i], p.seg_b[i]
    e0, e1, e2 = b[0] - a[0], b[1] - a[1], b[2] - a[2]
    ee = e0 * e0 + e1 * e1 + e2 * e2
    t = ((x0 - a[0]) * e0 + (x1 - a[1]) * e1 + (x2 - a[2]) * e2) / ee if ee > 0.0 else 0.0
    t = min(1.0, max(0.0, t))
    return a[0] + t * e0, a[1] + t * e1, a[2] + t * e2


@nb.njit(cache=True)
def push_direction(p, i, own_joint):
    """D1: the unit direction in which segment i's contact point moves as its digit flexes
    (the sum over the digit's joints up to the segment), or as its own joint alone flexes
    (`own_joint`: the simulator's ContactNode); the palm normal for the palm."""
    if IS_PALM[i]:
        n = PALM_NORMAL_LOCAL
        return direction_of(p.rot, HAND_JOINT, n[0], n[1], n[2])
    d0 = d1 = d2 = 0.0
    x0, x1, x2 = p.object_point[i, 0], p.object_point[i, 1], p.object_point[i, 2]
    if own_joint:
        # The simulator's contact point lies on the segment's line (`segmentIntersection`),
        # so its Fdir is the segment's own flexion direction. The surface point would not do:
        # nearest the segment's start (its joint), x - joint lies along N and axis x (x -
        # joint) is then perpendicular to N (slip tan 90 degrees).
        x0, x1, x2 = closest_on_segment(p, i, x0, x1, x2)
    n_chain = DIGIT_CHAIN_LENGTH[i]
    for k in range(n_chain - 1 if own_joint else 0, n_chain):
        j = DIGIT_CHAIN[i, k]
        w0, w1, w2 = direction_of(
            p.rot, j, p.joint_axis[j, 0], p.joint_axis[j, 1], p.joint_axis[j, 2]
        )
        r0, r1, r2 = x0 - p.pos[j, 0], x1 - p.pos[j, 1], x2 - p.pos[j, 2]
        d0 += w1 * r2 - w2 * r1
        d1 += w2 * r0 - w0 * r2
        d2 += w0 * r1 - w1 * r0
    norm = np.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    if norm < 1e-12:
        nrm = p.object_normal[i]
        return nrm[0], nrm[1], nrm[2]
    return d0 / norm, d1 / norm, d2 / norm


@nb.njit(cache=True)
def wholly_inside(p, i, solid):
    """Both ends of segment i's centre line inside the object (the solid is convex: the whole
    line is)."""
    a, b = p.seg_a[i], p.seg_b[i]
    return (
        signed_distance(solid, a[0], a[1], a[2])[0] < 0.0
        and signed_distance(solid, b[0], b[1], b[2])[0] < 0.0
    )


@nb.njit(cache=True)
def crossed_face(p, i, g):
    """Where segment i's centre line crosses a face of polytope g between its ends (the
    simulator's `segmentIntersection`: a face plane crossed inside the face), the first such
    face in g's face order (`Hand.addseg_and_child` takes the first of its list): (found,
    point, inward normal), world frame."""
    a, b = p.seg_a[i], p.seg_b[i]
    c, R = g.center, g.rot
    la = np.empty(3)
    lb = np.empty(3)
    for r in range(3):  # the ends in the solid's frame
        la[r] = R[0, r] * (a[0] - c[0]) + R[1, r] * (a[1] - c[1]) + R[2, r] * (a[2] - c[2])
        lb[r] = R[0, r] * (b[0] - c[0]) + R[1, r] * (b[1] - c[1]) + R[2, r] * (b[2] - c[2])
    point = np.empty(3)
    inward = np.empty(3)
    for f in range(g.n_faces):
        pl = g.planes[f]
        va = pl[0] * la[0] + pl[1] * la[1] + pl[2] * la[2] - pl[3]
        vb = pl[0] * lb[0] + pl[1] * lb[1] + pl[2] * lb[2] - pl[3]
        if va == vb:
            continue
        t = va / (va - vb)
        if t < 0.0 or t > 1.0:
            continue
        x = la + t * (lb - la)
        inside = True
        for h in range(g.n_faces):
            ph = g.planes[h]
            if h != f and ph[0] * x[0] + ph[1] * x[1] + ph[2] * x[2] - ph[3] > 1e-6:
                inside = False
                break
        if inside:
            for r in range(3):
                point[r] = c[r] + R[r, 0] * x[0] + R[r, 1] * x[1] + R[r, 2] * x[2]
                inward[r] = -(R[r, 0] * pl[0] + R[r, 1] * pl[1] + R[r, 2] * pl[2])
            return True, point, inward
    return False, point, inward


@nb.njit(cache=True)
def contact_list(
    p, touch_tolerance, own_joint_push, palm_contacts, solid, crossing_only, face
):  # fmt: skip
    """The hand segments within touch_tolerance of the object, the palm's best first (none of
    the palm's without `palm_contacts`: the simulator's metacarpals are never contacts). With
    `crossing_only` (collisionModel = inside) a segment wholly inside the object is none: the
    simulator's contact is where a segment's line crosses a face between its ends."""
    touching = np.empty(HAND_SEGMENTS.shape[0] + 1, dtype=np.int64)
    m = 1  # slot 0 is kept for the palm
    palm = -1
    for k in range(HAND_SEGMENTS.shape[0]):
        i = HAND_SEGMENTS[k]
        g = p.object_gap[i]
        if g > touch_tolerance:
            continue
        if crossing_only and wholly_inside(p, i, solid):
            continue
        if face and solid.kind == KIND_POLYTOPE and not IS_PALM[i]:
            # contactFace = crossed: the crossed face's point and normal where there is one
            crossed, x, nw = crossed_face(p, i, solid)
            if crossed:
                for r in range(3):
                    p.object_point[i, r], p.object_normal[i, r] = x[r], nw[r]
        if IS_PALM[i]:
            if palm_contacts and (palm < 0 or g < p.object_gap[palm]):
                palm = i
            continue
        touching[m] = i
        m += 1
    first = 1
    if palm >= 0:
        touching[0] = palm
        first = 0
    out = np.zeros(m - first, CONTACT)
    for r in range(m - first):
        i = touching[first + r]
        c = out[r]
        c["segment"] = i
        c["gap"] = p.object_gap[i]
        d0, d1, d2 = push_direction(p, i, own_joint_push)
        dn = 0.0
        for a, d in enumerate((d0, d1, d2)):
            c["point"][a] = p.object_point[i, a]
            c["normal"][a] = p.object_normal[i, a]
            c["direction"][a] = d
            dn += d * p.object_normal[i, a]
        c["bears_force"] = dn > 0.0
    return out


@nb.njit(cache=True)
def virtual_palm(solid, contacts, center, normal, palm_threshold, fingers_push, through_centre):
    """D10: "If the distance of the touched object to the palm is less than palmThreshold and
    the movement of the object due to finger contact is towards the palm, then the palm is
    used as a virtual finger". Over the force-bearing finger contacts: their net push along the
    palm normal must point toward the palm, and the object's surface must lie within
    palm_threshold of the palm centre along the palm normal. Not when the palm itself touches.
    contacts: the CONTACT list. Without `fingers_push` (palmModel virtual: the simulator's
    palm) only the distance counts; with `through_centre` it is the simulator's (Hand.java):
    from the palm centre to the nearer crossing of the line through the object's centre along
    the palm normal. Returns (joins, surface point (3), inward normal (3),
    distance)."""
    point = np.zeros(3)
    inward = np.zeros(3)
    m = contacts.shape[0]
    if m > 0 and IS_PALM[contacts[0]["segment"]]:
        return False, point, inward, 0.0  # the palm is a contact of its own
    push = 0.0  # < 0: toward the palm
    fingers = 0
    for r in range(m):
        if not contacts[r]["bears_force"]:
            continue
        fingers += 1
        d, nrm = contacts[r]["direction"], contacts[r]["normal"]
        dn = d[0] * nrm[0] + d[1] * nrm[1] + d[2] * nrm[2]
        push += dn * (nrm[0] * normal[0] + nrm[1] * normal[1] + nrm[2] * normal[2])
    if fingers_push and (fingers == 0 or push >= 0):
        return False, point, inward, 0.0
    k = np.sqrt(normal[0] ** 2 + normal[1] ** 2 + normal[2] ** 2)
    u0, u1, u2 = normal[0] / k, normal[1] / k, normal[2] / k
    if not through_centre:  # the surface straight ahead of the palm centre (D10, switch b)
        t, x0, x1, x2, n0, n1, n2 = ray_to_surface(
            solid, center[0], center[1], center[2], u0, u1, u2, palm_threshold
        )
        if t < 0 or t > palm_threshold:
            return False, point, inward, 0.0
    else:
        # The simulator (Hand.java, the grasp's palm test): the line through the object's
        # centre along the palm normal, its crossing nearer the palm centre, and that
        # crossing's distance from the palm centre; both crossings traced in from outside a
        # ball about the solid.
        c, far = solid.center, solid.radius + 1.0
        t = 1e300
        x0 = x1 = x2 = n0 = n1 = n2 = 0.0
        for s in (1.0, -1.0):
            o0, o1, o2 = c[0] + s * far * u0, c[1] + s * far * u1, c[2] + s * far * u2
            h, y0, y1, y2, m0, m1, m2 = ray_to_surface(
                solid, o0, o1, o2, -s * u0, -s * u1, -s * u2, 2.0 * far
            )
            if h < 0:
                continue
            dist = np.sqrt((y0 - center[0]) ** 2 + (y1 - center[1]) ** 2 + (y2 - center[2]) ** 2)
            if dist < t:
                t, x0, x1, x2, n0, n1, n2 = dist, y0, y1, y2, m0, m1, m2
        if t >= palm_threshold:
            return False, point, inward, 0.0
    point[0], point[1], point[2] = x0, x1, x2
    inward[0], inward[1], inward[2] = n0, n1, n2
    return True, point, inward, t
