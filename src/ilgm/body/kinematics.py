"""Forward kinematics and the arm's geometric Jacobian (Appendix 2, eqs. 18-19).

Pure functions over arrays, compiled with numba: a trial calls them at every step of the reach
and of the enclosure reflex. The chain's constant tables (`ilgm.body.arm_hand`) are frozen into
the compiled code; a hand model's geometry (joint offsets and axes, segment ends:
`hand_geometry`) is passed in, as the posture record carries it. A posture's frames are `rot`
(19, 3, 3) and `pos` (19, 3); `trig` (19, 3) keeps each joint's angle with its cosine and sine,
so a joint that did not move costs no trigonometry.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    JOINT_AXIS,
    JOINT_PARENT,
    N_JOINTS,
    N_SEGMENTS,
    SEGMENT_JOINT,
    SHOULDER,
    check_posture,
    hand_geometry,
    reach_target_point,
)


@nb.njit(cache=True, inline="always")
def joint_frame(q, rot, pos, trig, j, offset, axis):
    """Joint j's world frame from its parent's: rot_j = rot_parent R(axis_j, q_j) (Rodrigues),
    pos_j = pos_parent + rot_parent offset_j. The parent's frame must be current."""
    qj = q[j]
    if trig[j, 0] == qj:
        c, s = trig[j, 1], trig[j, 2]
    else:
        c, s = np.cos(qj), np.sin(qj)
        trig[j, 0], trig[j, 1], trig[j, 2] = qj, c, s
    x, y, z = axis[j, 0], axis[j, 1], axis[j, 2]
    t = 1.0 - c
    m00, m01, m02 = t * x * x + c, t * x * y - s * z, t * x * z + s * y
    m10, m11, m12 = t * x * y + s * z, t * y * y + c, t * y * z - s * x
    m20, m21, m22 = t * x * z - s * y, t * y * z + s * x, t * z * z + c
    p = JOINT_PARENT[j]
    if p < 0:
        for a in range(3):
            pos[j, a] = SHOULDER[a] + offset[j, a]
        rot[j, 0, 0], rot[j, 0, 1], rot[j, 0, 2] = m00, m01, m02
        rot[j, 1, 0], rot[j, 1, 1], rot[j, 1, 2] = m10, m11, m12
        rot[j, 2, 0], rot[j, 2, 1], rot[j, 2, 2] = m20, m21, m22
        return
    for a in range(3):
        r0, r1, r2 = rot[p, a, 0], rot[p, a, 1], rot[p, a, 2]
        pos[j, a] = pos[p, a] + r0 * offset[j, 0] + r1 * offset[j, 1] + r2 * offset[j, 2]
        rot[j, a, 0] = r0 * m00 + r1 * m10 + r2 * m20
        rot[j, a, 1] = r0 * m01 + r1 * m11 + r2 * m21
        rot[j, a, 2] = r0 * m02 + r1 * m12 + r2 * m22


@nb.njit(cache=True)
def all_frames(q, rot, pos, trig, offset, axis):
    """Every joint's frame (joints are numbered parents first)."""
    for j in range(q.shape[0]):
        joint_frame(q, rot, pos, trig, j, offset, axis)


@nb.njit(cache=True, inline="always")
def point_of(rot, pos, j, l0, l1, l2):
    """The world position of the point (l0, l1, l2) fixed in joint j's frame."""
    return (
        pos[j, 0] + rot[j, 0, 0] * l0 + rot[j, 0, 1] * l1 + rot[j, 0, 2] * l2,
        pos[j, 1] + rot[j, 1, 0] * l0 + rot[j, 1, 1] * l1 + rot[j, 1, 2] * l2,
        pos[j, 2] + rot[j, 2, 0] * l0 + rot[j, 2, 1] * l1 + rot[j, 2, 2] * l2,
    )


@nb.njit(cache=True, inline="always")
def direction_of(rot, j, l0, l1, l2):
    """The world direction of the vector (l0, l1, l2) fixed in joint j's frame."""
    return (
        rot[j, 0, 0] * l0 + rot[j, 0, 1] * l1 + rot[j, 0, 2] * l2,
        rot[j, 1, 0] * l0 + rot[j, 1, 1] * l1 + rot[j, 1, 2] * l2,
        rot[j, 2, 0] * l0 + rot[j, 2, 1] * l1 + rot[j, 2, 2] * l2,
    )


@nb.njit(cache=True, inline="always")
def segment_ends(rot, pos, i, seg_a, seg_b, start, end):
    """Segment i's capsule axis ends in the world (its ends start[i], end[i] in its joint's
    frame), into seg_a[i], seg_b[i]."""
    j = SEGMENT_JOINT[i]
    seg_a[i, 0], seg_a[i, 1], seg_a[i, 2] = point_of(
        rot, pos, j, start[i, 0], start[i, 1], start[i, 2]
    )
    seg_b[i, 0], seg_b[i, 1], seg_b[i, 2] = point_of(rot, pos, j, end[i, 0], end[i, 1], end[i, 2])


@nb.njit(cache=True, inline="always")
def arm_jacobian_column(rot, pos, c, p0, p1, p2):
    """Eq. 18, column c (arm joint c) of the geometric Jacobian of the world point p:
    w_c x (p - o_c), w_c the joint's world axis (the arm's axes are every hand model's)."""
    j = ARM_JOINTS[c]
    w0, w1, w2 = direction_of(rot, j, JOINT_AXIS[j, 0], JOINT_AXIS[j, 1], JOINT_AXIS[j, 2])
    d0, d1, d2 = p0 - pos[j, 0], p1 - pos[j, 1], p2 - pos[j, 2]
    return w1 * d2 - w2 * d1, w2 * d0 - w0 * d2, w0 * d1 - w1 * d0


@nb.njit(cache=True)
def arm_jacobian_at(rot, pos, p0, p1, p2, jac):
    """Eq. 18: the geometric Jacobian of the world point p w.r.t. the four arm joints, into
    jac (3, 4)."""
    for c in range(ARM_JOINTS.shape[0]):
        jac[0, c], jac[1, c], jac[2, c] = arm_jacobian_column(rot, pos, c, p0, p1, p2)


def _frames(q: np.ndarray, hand: str = "ours") -> tuple[np.ndarray, np.ndarray]:
    g = hand_geometry(hand)
    rot = np.empty((N_JOINTS, 3, 3))
    pos = np.empty((N_JOINTS, 3))
    trig = np.full((N_JOINTS, 3), np.nan)
    # writable copies: the compiled code sees the posture record's arrays the same way
    all_frames(q, rot, pos, trig, np.array(g.joint_offset), np.array(g.joint_axis))
    return rot, pos


def forward_kinematics(q: np.ndarray, hand: str = "ours") -> tuple[np.ndarray, np.ndarray]:
    """World frames of all 19 joints: rotations (19, 3, 3) and origins (19, 3), for a hand
    model (handModel: "ours" or "simulator")."""
    return _frames(check_posture(q, "forward_kinematics"), hand)


def segment_endpoints(q: np.ndarray, hand: str = "ours") -> np.ndarray:
    """World endpoints of every segment, shape (17, 2, 3), in the order of SEGMENT_NAMES."""
    rot, pos = forward_kinematics(q, hand)
    g = hand_geometry(hand)
    start, end = np.array(g.segment_start), np.array(g.segment_end)
    out = np.empty((2, N_SEGMENTS, 3))
    for i in range(N_SEGMENTS):
        segment_ends(rot, pos, i, out[0], out[1], start, end)
    return out.transpose(1, 0, 2).copy()


def effector_position(q: np.ndarray, reach_target: str, hand: str = "ours") -> np.ndarray:
    """World position of the Reach2Target point (e.g. INDEX1)."""
    joint, local = reach_target_point(reach_target, hand)
    rot, pos = forward_kinematics(q, hand)
    return np.array(point_of(rot, pos, joint, *local))


def arm_jacobian(q: np.ndarray, reach_target: str, hand: str = "ours") -> np.ndarray:
    """The 3x4 geometric Jacobian of the effector w.r.t. the four arm joints (eqs. 18-19).

    The effector may be any Reach2Target point; the paper's eq. 19 is the special case of a
    point on the (extended) forearm axis. Here the hand's current posture fixes the point's
    position relative to the arm, as the paper prescribes ("fixed with respect to the arm").
    """
    joint, local = reach_target_point(reach_target, hand)
    rot, pos = forward_kinematics(q, hand)
    jac = np.empty((3, 4))
    arm_jacobian_at(rot, pos, *point_of(rot, pos, joint, *local), jac)
    return jac


__all__ = [
    "N_JOINTS",
    "all_frames",
    "arm_jacobian",
    "arm_jacobian_at",
    "arm_jacobian_column",
    "direction_of",
    "effector_position",
    "forward_kinematics",
    "joint_frame",
    "point_of",
    "segment_endpoints",
    "segment_ends",
]
