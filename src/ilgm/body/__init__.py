"""The arm/hand: 19 named joints with limits, capsule segments, kinematics and IK."""

from ilgm.body.arm_hand import (
    JOINT_NAMES,
    JOINTS,
    REACH_TARGETS,
    SEGMENT_NAMES,
    SEGMENTS,
    Joint,
    Segment,
    reach_target_point,
    zero_posture,
)
from ilgm.body.ik import IKResult, solve_ik
from ilgm.body.kinematics import (
    arm_jacobian,
    effector_position,
    forward_kinematics,
    segment_endpoints,
)

__all__ = [
    "IKResult",
    "JOINTS",
    "JOINT_NAMES",
    "Joint",
    "REACH_TARGETS",
    "SEGMENTS",
    "SEGMENT_NAMES",
    "Segment",
    "arm_jacobian",
    "effector_position",
    "forward_kinematics",
    "reach_target_point",
    "segment_endpoints",
    "solve_ik",
    "zero_posture",
]
