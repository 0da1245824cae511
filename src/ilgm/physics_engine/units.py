"""The one conversion from body units to SI (docs/body.md, "Unit").

ILGM's lengths are the original simulator's units (D2); MuJoCo computes in metres, kilograms
and seconds. The scale is anchored on the hand: wrist to middle fingertip is 159 + 108.1 +
89.7 = 356.8 units (ilgm.body), and an infant's hand is about 9 cm long, so one unit is
0.25 mm (the hand 8.9 cm, the cube's side 16.5 mm, the sphere's circumradius 33 mm, the
dowel's radius 25 mm). Every length that enters the physics passes through `to_m` here, once.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

METRES_PER_UNIT = 2.5e-4  # 0.25 mm: an infant hand of about 9 cm (docs/body.md)


def to_m(x: float | ArrayLike) -> float | np.ndarray:
    """Body units to metres (a number or an array)."""
    if np.ndim(x):
        return np.asarray(x, dtype=np.float64) * METRES_PER_UNIT
    return float(x) * METRES_PER_UNIT


def to_units(x: float | ArrayLike) -> float | np.ndarray:
    """Metres to body units (a number or an array)."""
    if np.ndim(x):
        return np.asarray(x, dtype=np.float64) / METRES_PER_UNIT
    return float(x) / METRES_PER_UNIT


__all__ = ["METRES_PER_UNIT", "to_m", "to_units"]
