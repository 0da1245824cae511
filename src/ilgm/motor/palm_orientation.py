"""The automatic palm orientation of SE1a (Appendix 2, eqs. 21-23, Fig. 17).

The hand's extension/flexion joint turns the palm normal X toward the projection of d (object
minus index knuckle) onto the plane spanned by X and the forearm axis Y.
"""

from __future__ import annotations

import numpy as np


def cross3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The cross product of two 3-vectors (numpy's np.cross is slow on single vectors)."""
    return np.array(
        [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
    )


def left_cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The paper's cross product in its left-handed frame: the coordinate formula negated, so
    that (pinky - index) x (wrist - index) is the palm normal of a palm-down right hand."""
    return -cross3(a, b)


def palm_orientation_angle(pinky, index, wrist, elbow, obj) -> tuple[float, np.ndarray, np.ndarray]:
    """Eqs. 21-23. Returns (phi, X, d_prj): phi = -acos(<d_prj . X> / |d_prj|) in radians
    (<= 0), the palm normal X and the projection d_prj. When d_prj = 0 the angle is undefined
    and 0 is returned (the hand is not rotated), as the paper says."""
    pinky, index, wrist, elbow, obj = (
        np.asarray(v, dtype=np.float64) for v in (pinky, index, wrist, elbow, obj)
    )
    x = left_cross(pinky - index, wrist - index)
    x = x / np.linalg.norm(x)  # eq. 21
    y = (wrist - elbow) / np.linalg.norm(wrist - elbow)
    d = obj - index  # eq. 22
    d_prj = np.dot(x, d) * x + np.dot(y, d) * y
    norm = np.linalg.norm(d_prj)
    if norm < 1e-12:
        return 0.0, x, d_prj
    phi = -float(np.arccos(np.clip(np.dot(d_prj, x) / norm, -1.0, 1.0)))  # eq. 23
    return phi, x, d_prj
