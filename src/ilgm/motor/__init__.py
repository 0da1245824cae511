"""Movement generation (MG): the plan, the reach, the enclosure reflex, the contact list."""

from ilgm.motor.movement import DEFAULT_SETTINGS, MotorSettings, execute, palm_frame
from ilgm.motor.palm_orientation import palm_orientation_angle
from ilgm.motor.plan import MotorPlan, hand_offset
from ilgm.motor.trial import Contact, Trial

__all__ = [
    "DEFAULT_SETTINGS",
    "Contact",
    "MotorPlan",
    "MotorSettings",
    "Trial",
    "execute",
    "hand_offset",
    "palm_frame",
    "palm_orientation_angle",
]
