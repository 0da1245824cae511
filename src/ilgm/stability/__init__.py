"""Movement evaluation (ME): grasp error E_min (paper eqs. 1-4) and reward rs (eq. 5)."""

from ilgm.stability.grasp_error import (
    DEFAULT_ALPHA,
    DEFAULT_BETA,
    DEFAULT_F_MIN,
    DEFAULT_LENGTH_SCALE,
    GraspError,
    grasp_error,
    grasp_error_kernel,
)
from ilgm.stability.reward import Evaluation, evaluate_contacts, reward

__all__ = [
    "DEFAULT_ALPHA",
    "DEFAULT_BETA",
    "DEFAULT_F_MIN",
    "DEFAULT_LENGTH_SCALE",
    "Evaluation",
    "GraspError",
    "evaluate_contacts",
    "grasp_error",
    "grasp_error_kernel",
    "reward",
]
