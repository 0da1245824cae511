"""ILGM's learning-to-grasp (LG) module: layers A, V, H, R and their learning (Steps 0-11).

Knows nothing of geometry: it sees an affordance vector A and a reward rs, and emits plan
values (v, h, r).
"""

from .affordance import (
    AFFORDANCE_SIGMA2,
    affordance_off,
    existence,
    location_code,
    location_mesh,
    tilt_code,
    tilt_mesh,
)
from .hand_position import AZIMUTH_RANGE, ELEVATION_RANGE, hand_position_mesh
from .layer import Layer
from .learner import DEFAULT_ETA, DEFAULT_SIGMA2, INITIAL_WEIGHT, Learner, normalise
from .mesh import Dimension, Mesh
from .plan import LayerDistribution, Plan
from .virtual_finger import ENCLOSURE_RANGE, N_VIRTUAL_FINGER, virtual_finger_mesh
from .wrist_rotation import BANK_RANGE, HEADING_RANGE, PITCH_RANGE, wrist_rotation_mesh

__all__ = [
    "AFFORDANCE_SIGMA2",
    "AZIMUTH_RANGE",
    "BANK_RANGE",
    "DEFAULT_ETA",
    "DEFAULT_SIGMA2",
    "ELEVATION_RANGE",
    "ENCLOSURE_RANGE",
    "HEADING_RANGE",
    "INITIAL_WEIGHT",
    "N_VIRTUAL_FINGER",
    "PITCH_RANGE",
    "Dimension",
    "Layer",
    "LayerDistribution",
    "Learner",
    "Mesh",
    "Plan",
    "affordance_off",
    "existence",
    "hand_position_mesh",
    "location_code",
    "location_mesh",
    "normalise",
    "tilt_code",
    "tilt_mesh",
    "virtual_finger_mesh",
    "wrist_rotation_mesh",
]
