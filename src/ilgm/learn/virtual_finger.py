"""Virtual Finger layer V: the enclosure rate (paper: "Virtual finger (V) layer").

A linear array of units with preferred enclosure rates over [0, 1] (0: no enclosure, 1: the
hand is a fist when the reach completes); ten units (Appendix 3).
"""

from __future__ import annotations

from .mesh import Dimension, Mesh

__all__ = ["ENCLOSURE_RANGE", "N_VIRTUAL_FINGER", "virtual_finger_mesh"]

ENCLOSURE_RANGE: tuple[float, float] = (0.0, 1.0)
N_VIRTUAL_FINGER: int = 10


def virtual_finger_mesh(
    n: int = N_VIRTUAL_FINGER,
    enclosure_range: tuple[float, float] = ENCLOSURE_RANGE,
    single_value: float = 0.5,
) -> Mesh:
    """Mesh of the V layer: ``n`` enclosure rates evenly spaced over ``enclosure_range``."""
    lo, hi = enclosure_range
    return Mesh([Dimension("enclosure", lo, hi, n, circular=False, single_value=single_value)])
