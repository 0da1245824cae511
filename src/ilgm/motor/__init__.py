"""Movement generation (MG): the plan, the reach, the enclosure reflex, the contact list."""

from ilgm.motor.execute import execute
from ilgm.motor.palm_orientation import palm_orientation_angle
from ilgm.motor.plan import MotorPlan, hand_offset
from ilgm.motor.settings import DEFAULT_SETTINGS, MotorSettings
from ilgm.motor.trial import Contact, Trial

__all__ = [
    "DEFAULT_SETTINGS",
    "Contact",
    "MotorPlan",
    "MotorSettings",
    "Trial",
    "execute",
    "hand_offset",
    "palm_orientation_angle",
]
