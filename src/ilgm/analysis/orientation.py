"""Hand-dowel orientation difference over a reach (Figs. 8, 9, 11) and Lockman et al.'s (1984)
mismatch score (D14).

The hand's orientation is the axis across its knuckles (the hand frame's x: horizontal with the
palm down, vertical with the thumb up), projected onto the frontal plane, where the dowel is
tilted; the difference is the angle between the two lines, in [0, 90] degrees.
"""

from __future__ import annotations

import numpy as np

from ilgm.motor.trial import PHASE_ENCLOSURE


def frontal_angle(v: np.ndarray) -> np.ndarray:
    """Angle(s) in degrees of vectors' frontal-plane (x, y) projection, as a line: [0, 180)."""
    v = np.asarray(v, dtype=np.float64)
    return np.degrees(np.arctan2(v[..., 1], v[..., 0])) % 180.0


def line_difference(a_deg, b_deg) -> np.ndarray:
    """Angle between two undirected lines given by their angles, degrees in [0, 90]."""
    d = np.abs((np.asarray(a_deg) - np.asarray(b_deg)) % 180.0)
    return np.minimum(d, 180.0 - d)


def orientation_difference_curve(
    trial, tilt_deg: float, include_enclosure: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(normalised time in [0, 1], hand-dowel orientation difference in degrees) over the reach
    (transport and approach; the enclosure reflex too if asked)."""
    rot = trial.path_hand_rotation
    keep = (
        np.ones(len(rot), dtype=bool) if include_enclosure else trial.path_phase != PHASE_ENCLOSURE
    )
    across = rot[keep][:, :, 0]
    diff = line_difference(frontal_angle(across), tilt_deg)
    n = len(diff)
    t = np.linspace(0.0, 1.0, n) if n > 1 else np.zeros(1)
    return t, diff


def mismatch_score(diff_deg) -> np.ndarray:
    """Lockman's score round(8 x / pi) for an orientation difference x (0 match .. 4 maximal)."""
    x = np.radians(np.asarray(diff_deg, dtype=np.float64))
    return np.rint(8.0 * x / np.pi).astype(int)


def sample_curve(t: np.ndarray, y: np.ndarray, at) -> np.ndarray:
    """The curve's values at normalised times `at` (linear interpolation)."""
    return np.interp(np.asarray(at, dtype=np.float64), t, y)


def is_constant(y: np.ndarray, tolerance_deg: float = 15.0) -> bool:
    """Fig. 8's classes: a curve is "constant" when it stays within `tolerance_deg`."""
    y = np.asarray(y)
    return bool(y.size == 0 or (np.max(y) - np.min(y)) <= tolerance_deg)
