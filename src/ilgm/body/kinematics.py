"""Forward kinematics and the arm's geometric Jacobian (Appendix 2, eqs. 18-19).

Pure functions over arrays, compiled with numba (cached on disk) because a trial calls them at
every step of the reach and of the enclosure reflex.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    JOINT_AXIS,
    JOINT_OFFSET,
    JOINT_PARENT,
    N_JOINTS,
    SEGMENT_END,
    SEGMENT_JOINT,
    SEGMENT_START,
    SHOULDER,
    check_posture,
    reach_target_point,
)


@nb.njit(cache=True)
def axis_angle_matrix(axis: np.ndarray, angle: float) -> np.ndarray:
    """Rotation by `angle` (radians) about the unit `axis` (Rodrigues' formula)."""
    x, y, z = axis[0], axis[1], axis[2]
    c = np.cos(angle)
    s = np.sin(angle)
    t = 1.0 - c
    m = np.empty((3, 3))
    m[0, 0] = t * x * x + c
    m[0, 1] = t * x * y - s * z
    m[0, 2] = t * x * z + s * y
    m[1, 0] = t * x * y + s * z
    m[1, 1] = t * y * y + c
    m[1, 2] = t * y * z - s * x
    m[2, 0] = t * x * z - s * y
    m[2, 1] = t * y * z + s * x
    m[2, 2] = t * z * z + c
    return m


@nb.njit(cache=True)
def _fk(q, parent, offset, axis, base):
    n = q.shape[0]
    rot = np.empty((n, 3, 3))
    pos = np.empty((n, 3))
    for j in range(n):
        r_local = axis_angle_matrix(axis[j], q[j])
        pj = parent[j]
        if pj < 0:
            for a in range(3):
                pos[j, a] = base[a] + offset[j, a]
            rot[j] = r_local
        else:
            rp = rot[pj]
            for a in range(3):
                pos[j, a] = (
                    pos[pj, a]
                    + rp[a, 0] * offset[j, 0]
                    + rp[a, 1] * offset[j, 1]
                    + rp[a, 2] * offset[j, 2]
                )
            rot[j] = rp @ r_local
    return rot, pos


@nb.njit(cache=True)
def _segments(rot, pos, seg_joint, seg_start, seg_end):
    s = seg_joint.shape[0]
    out = np.empty((s, 2, 3))
    for i in range(s):
        j = seg_joint[i]
        r = rot[j]
        for a in range(3):
            out[i, 0, a] = (
                pos[j, a]
                + r[a, 0] * seg_start[i, 0]
                + r[a, 1] * seg_start[i, 1]
                + r[a, 2] * seg_start[i, 2]
            )
            out[i, 1, a] = (
                pos[j, a]
                + r[a, 0] * seg_end[i, 0]
                + r[a, 1] * seg_end[i, 1]
                + r[a, 2] * seg_end[i, 2]
            )
    return out


@nb.njit(cache=True)
def _jacobian(rot, pos, arm_joints, axis, point):
    # Geometric Jacobian of a point for revolute joints: column i = w_i x (p - o_i) (eq. 18).
    jac = np.empty((3, arm_joints.shape[0]))
    for c in range(arm_joints.shape[0]):
        j = arm_joints[c]
        w = rot[j] @ axis[j]
        d = point - pos[j]
        jac[0, c] = w[1] * d[2] - w[2] * d[1]
        jac[1, c] = w[2] * d[0] - w[0] * d[2]
        jac[2, c] = w[0] * d[1] - w[1] * d[0]
    return jac


def forward_kinematics(q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World frames of all 19 joints: rotations (19, 3, 3) and origins (19, 3)."""
    q = check_posture(q, "forward_kinematics")
    return _fk(q, JOINT_PARENT, JOINT_OFFSET, JOINT_AXIS, SHOULDER)


def segment_endpoints(q: np.ndarray) -> np.ndarray:
    """World endpoints of every segment, shape (17, 2, 3), in the order of SEGMENT_NAMES."""
    rot, pos = forward_kinematics(q)
    return _segments(rot, pos, SEGMENT_JOINT, SEGMENT_START, SEGMENT_END)


def effector_position(q: np.ndarray, reach_target: str) -> np.ndarray:
    """World position of the Reach2Target point (e.g. INDEX1)."""
    joint, local = reach_target_point(reach_target)
    rot, pos = forward_kinematics(q)
    return pos[joint] + rot[joint] @ local


def arm_jacobian(q: np.ndarray, reach_target: str) -> np.ndarray:
    """The 3x4 geometric Jacobian of the effector w.r.t. the four arm joints (eqs. 18-19).

    The effector may be any Reach2Target point; the paper's eq. 19 is the special case of a
    point on the (extended) forearm axis. Here the hand's current posture fixes the point's
    position relative to the arm, as the paper prescribes ("fixed with respect to the arm").
    """
    joint, local = reach_target_point(reach_target)
    rot, pos = forward_kinematics(q)
    point = pos[joint] + rot[joint] @ local
    return _jacobian(rot, pos, ARM_JOINTS, JOINT_AXIS, point)


# Compiled entry points for the movement kernels (no validation, plain arrays).
fk_raw = _fk
segments_raw = _segments
jacobian_raw = _jacobian

__all__ = [
    "N_JOINTS",
    "arm_jacobian",
    "axis_angle_matrix",
    "effector_position",
    "forward_kinematics",
    "segment_endpoints",
]
