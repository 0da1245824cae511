"""The automatic palm orientation of SE1a (Appendix 2, eqs. 21-23, Fig. 17).

The hand's extension/flexion joint turns the palm normal X toward the projection of d (object
minus index knuckle) onto the plane spanned by X and the forearm axis Y.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ELBOW_JOINT,
    INDEX_KNUCKLE,
    LITTLE_KNUCKLE,
    LOWER,
    PITCH_JOINT,
    UPPER,
    WRIST_JOINT,
)
from ilgm.body.kinematics import direction_of


@nb.njit(cache=True)
def palm_angle(pinky, index, wrist, elbow, obj):
    """Eqs. 21-23 on world points (3-vectors): (phi, X, d_prj), phi = -acos(d_prj . X / |d_prj|)
    in radians (<= 0), X the palm normal, d_prj the projection of d. When d_prj = 0 the angle is
    undefined and 0 is returned (the hand is not rotated), as the paper says."""
    u0, u1, u2 = pinky[0] - index[0], pinky[1] - index[1], pinky[2] - index[2]
    v0, v1, v2 = wrist[0] - index[0], wrist[1] - index[1], wrist[2] - index[2]
    # eq. 21 in the paper's left-handed frame: the coordinate cross product negated, so that
    # (pinky - index) x (wrist - index) is the palm normal of a palm-down right hand
    x0, x1, x2 = -(u1 * v2 - u2 * v1), -(u2 * v0 - u0 * v2), -(u0 * v1 - u1 * v0)
    nx = np.sqrt(x0 * x0 + x1 * x1 + x2 * x2)
    x0, x1, x2 = x0 / nx, x1 / nx, x2 / nx
    y0, y1, y2 = wrist[0] - elbow[0], wrist[1] - elbow[1], wrist[2] - elbow[2]
    ny = np.sqrt(y0 * y0 + y1 * y1 + y2 * y2)
    y0, y1, y2 = y0 / ny, y1 / ny, y2 / ny
    d0, d1, d2 = obj[0] - index[0], obj[1] - index[1], obj[2] - index[2]  # eq. 22
    xd = x0 * d0 + x1 * d1 + x2 * d2
    yd = y0 * d0 + y1 * d1 + y2 * d2
    p0, p1, p2 = xd * x0 + yd * y0, xd * x1 + yd * y1, xd * x2 + yd * y2
    norm = np.sqrt(p0 * p0 + p1 * p1 + p2 * p2)
    phi = 0.0
    if norm >= 1e-12:
        # eq. 23, phi = -acos(d_prj . X / |d_prj|), as the angle between X and d_prj from
        # atan2(|X x d_prj|, X . d_prj): the same angle, but acos of a cosine near 1 turns
        # the last bit of rounding into 1e-8 rad (docs/decisions.md, "One trial, written once")
        c0, c1, c2 = x1 * p2 - x2 * p1, x2 * p0 - x0 * p2, x0 * p1 - x1 * p0
        phi = -np.arctan2(np.sqrt(c0 * c0 + c1 * c1 + c2 * c2), p0 * x0 + p1 * x1 + p2 * x2)
    return phi, x0, x1, x2, p0, p1, p2


@nb.njit(cache=True)
def auto_palm_pitch(p, obj):
    """The wrist pitch that eqs. 21-23 ask for from posture p (frames current), turning in the
    sense that brings the palm normal X toward d_prj (dX/dpitch = axis x X)."""
    phi, x0, x1, x2, p0, p1, p2 = palm_angle(
        p.pos[LITTLE_KNUCKLE], p.pos[INDEX_KNUCKLE], p.pos[WRIST_JOINT], p.pos[ELBOW_JOINT], obj
    )
    pitch = p.q[PITCH_JOINT]
    if phi == 0.0:
        return pitch
    j = PITCH_JOINT
    a0, a1, a2 = direction_of(p.rot, j, p.joint_axis[j, 0], p.joint_axis[j, 1], p.joint_axis[j, 2])
    c0, c1, c2 = a1 * x2 - a2 * x1, a2 * x0 - a0 * x2, a0 * x1 - a1 * x0
    sign = 1.0 if c0 * p0 + c1 * p1 + c2 * p2 >= 0 else -1.0
    return min(max(pitch - sign * phi, LOWER[j]), UPPER[j])


def palm_orientation_angle(pinky, index, wrist, elbow, obj) -> tuple[float, np.ndarray, np.ndarray]:
    """Eqs. 21-23 (see `palm_angle`): (phi, X, d_prj) for world points given as 3-vectors."""
    pts = [np.asarray(v, dtype=np.float64) for v in (pinky, index, wrist, elbow, obj)]
    phi, x0, x1, x2, p0, p1, p2 = palm_angle(*pts)
    return float(phi), np.array([x0, x1, x2]), np.array([p0, p1, p2])
