"""The record of one executed plan: the contact list and the path."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.body.arm_hand import ARM_JOINTS, HAND_JOINT, WRIST_JOINTS
from ilgm.motor.plan import MotorPlan

PHASE_TRANSPORT = 0  # MG step 2: toward the via point o + h
PHASE_APPROACH = 1  # MG step 3: from the via point toward o, fingers flexing at rate v
PHASE_ENCLOSURE = 2  # MG step 5: the enclosure (grasp) reflex


@dataclass(frozen=True)
class Contact:
    """One entry of the contact list (MG step 6)."""

    segment: str  # the touching segment's name, or "palm"
    point: np.ndarray  # on the object's surface
    normal: np.ndarray  # unit surface normal pointing into the object
    direction: np.ndarray  # unit direction in which the segment pushes (D1)
    gap: float  # skin-to-surface distance at the end (negative: penetration)
    virtual: bool = False  # the palm acting as a virtual finger (D10) without touching


@dataclass(frozen=True)
class Trial:
    plan: MotorPlan
    contacts: tuple[Contact, ...]
    outcome: str  # "contact", "no contact", "table collision"
    reason: str  # a sentence saying why the trial ended as it did
    via_reached: bool
    via_residual: float
    table_collision: bool
    collided_segments: tuple[str, ...]
    q_final: np.ndarray  # (19,) radians
    path_q: np.ndarray  # (T, 19) every posture of the movement, radians
    path_phase: np.ndarray  # (T,) PHASE_* of each posture
    path_hand_rotation: np.ndarray  # (T, 3, 3) hand frame (x across, y back of hand, z fingers)
    palm_center: np.ndarray
    palm_normal: np.ndarray  # unit, pointing out of the palm
    # palmModel virtual (switch b): the object's centre lies behind the palm plane, and the
    # simulator rejects the grasp
    behind_palm: bool = False
    hand: str = "ours"  # the hand model (handModel) whose geometry the postures are

    @property
    def path_arm(self) -> np.ndarray:
        """Arm angles (T, 4), radians."""
        return self.path_q[:, ARM_JOINTS]

    @property
    def path_wrist(self) -> np.ndarray:
        """Wrist angles (T, 3): bank, pitch, heading, radians."""
        return self.path_q[:, WRIST_JOINTS]

    @property
    def contact_segments(self) -> tuple[str, ...]:
        return tuple(c.segment for c in self.contacts)

    def contact_arrays(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(points, normals, directions), each (M, 3), for the stability evaluation."""
        if not self.contacts:
            z = np.zeros((0, 3))
            return z, z.copy(), z.copy()
        return (
            np.array([c.point for c in self.contacts]),
            np.array([c.normal for c in self.contacts]),
            np.array([c.direction for c in self.contacts]),
        )

    def with_contacts(self, contacts: tuple[Contact, ...]) -> Trial:
        from dataclasses import replace

        return replace(self, contacts=contacts)


__all__ = ["Contact", "HAND_JOINT", "PHASE_APPROACH", "PHASE_ENCLOSURE", "PHASE_TRANSPORT", "Trial"]
