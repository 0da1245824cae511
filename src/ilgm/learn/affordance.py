"""Affordance layer A encodings (Step 0; SE3, SE4; Appendix 1 and 3).

The learner sees only the vector A. These functions build it from plain numbers:

- :func:`existence`: one unit, value 1, encoding that an object is there (SE1, SE2).
- :func:`tilt_code`: the cylinder's tilt as a population code over 10 units spanning
  minTILT..maxTILT (SE3b, Appendix 3 eq. 24).
- :func:`affordance_off`: SE3a, "each unit in A was set to 1": all ones, the tilt code's length.
- :func:`location_code`: the object's location on a shoulder-centred sphere patch as a 10 x 10
  population code over two angles (SE4).
- :func:`location_code_nearest`: the same location coded as the original simulator did
  (``PopulationCode.encode``, switch se4Coding = nearest): the value clipped to the patch, the
  nearest grid node the winner, exp(-d^2 / variance) around it.

The population codes use eq. 9's form exp(-delta / (2 sigma^2)), delta the distance in
unit-index space between a unit and the value's fractional index. Values outside the range
are not clipped: their code is that of the point beyond the edge (activity falls off with the
distance), so distinct out-of-range inputs stay distinct.
"""

from __future__ import annotations

import numpy as np

from .mesh import Dimension, Mesh

__all__ = [
    "AFFORDANCE_SIGMA2",
    "N_LOCATION",
    "N_TILT",
    "affordance_off",
    "existence",
    "fractional_index",
    "location_code",
    "location_code_nearest",
    "location_mesh",
    "tilt_code",
    "tilt_mesh",
]

N_TILT: int = 10
N_LOCATION: tuple[int, int] = (10, 10)
# Input codes: nearest neighbour at exp(-1) like the original simulator's input code
# (exp(-d^2 / 1)); see docs/decisions.md, Learner.
AFFORDANCE_SIGMA2: float = 0.5
# The original simulator's location code: exp(-d^2 / obj_encode_var), obj_encode_var 1
# (KolParameters.res), d the index distance to the winning node; activities below 1e-5 are 0
# (PopulationCode.encode).
NEAREST_VARIANCE: float = 1.0
NEAREST_FLOOR: float = 1e-5


def fractional_index(value: float, lo: float, hi: float, n: int) -> float:
    """Index position of ``value`` on ``n`` units spanning ``lo..hi`` (both ends included)."""
    if n == 1:
        return 0.0
    return (float(value) - lo) / (hi - lo) * (n - 1)


def existence() -> np.ndarray:
    """A for SE1 and SE2: a single unit encoding the existence of the object."""
    return np.ones(1)


def tilt_mesh(min_tilt: float = 0.0, max_tilt: float = 90.0, n: int = N_TILT) -> Mesh:
    """The 1-D mesh of the tilt code (preferred tilts minTILT..maxTILT, degrees)."""
    return Mesh([Dimension("tilt", min_tilt, max_tilt, n, circular=False)])


def tilt_code(
    tilt_deg: float,
    min_tilt: float = 0.0,
    max_tilt: float = 90.0,
    n: int = N_TILT,
    sigma2: float = AFFORDANCE_SIGMA2,
) -> np.ndarray:
    """A for SE3b: the cylinder tilt (degrees) as a population code over ``n`` units."""
    mesh = tilt_mesh(min_tilt, max_tilt, n)
    f = fractional_index(tilt_deg, min_tilt, max_tilt, n)
    return mesh.code_at([f], sigma2)


def affordance_off(n: int = N_TILT) -> np.ndarray:
    """A for SE3a (affordance off): every unit of the tilt code set to 1."""
    return np.ones(n)


def location_mesh(
    azimuth_range: tuple[float, float],
    elevation_range: tuple[float, float],
    shape: tuple[int, int] = N_LOCATION,
) -> Mesh:
    """The 2-D mesh (azimuth, elevation) of the location code over a sphere patch."""
    return Mesh(
        [
            Dimension("azimuth", *azimuth_range, shape[0], circular=False),
            Dimension("elevation", *elevation_range, shape[1], circular=False),
        ]
    )


def location_code(
    azimuth_deg: float,
    elevation_deg: float,
    azimuth_range: tuple[float, float],
    elevation_range: tuple[float, float],
    shape: tuple[int, int] = N_LOCATION,
    sigma2: float = AFFORDANCE_SIGMA2,
) -> np.ndarray:
    """A for SE4: the object's direction from the shoulder on a sphere patch.

    ``azimuth_range`` and ``elevation_range`` are the patch's ranges (degrees, both ends
    are preferred values). Returns a flat array of ``shape[0] * shape[1]`` units in C order
    over (azimuth, elevation): unit ``i * shape[1] + j`` prefers the i-th azimuth and the
    j-th elevation.
    """
    mesh = location_mesh(azimuth_range, elevation_range, shape)
    fa = fractional_index(azimuth_deg, *azimuth_range, shape[0])
    fe = fractional_index(elevation_deg, *elevation_range, shape[1])
    return mesh.code_at([fa, fe], sigma2)


def nearest_index(value: float, lo: float, hi: float, n: int) -> int:
    """The index of the grid node nearest to ``value`` on ``n`` nodes spanning ``lo..hi``, the
    value clipped to the range first. A value midway between two nodes goes to the lower one,
    as the simulator's first-found strictly nearest unit does for an exact tie (its own choice
    at a midpoint also depends on rounding in its radian arithmetic)."""
    f = min(max(fractional_index(value, lo, hi, n), 0.0), float(n - 1))
    return min(int(np.floor(f + 0.5 - 1e-9)), n - 1) if n > 1 else 0


def location_code_nearest(
    azimuth_deg: float,
    elevation_deg: float,
    azimuth_range: tuple[float, float],
    elevation_range: tuple[float, float],
    shape: tuple[int, int] = N_LOCATION,
    variance: float = NEAREST_VARIANCE,
) -> np.ndarray:
    """A for SE4 as the original simulator coded it (switch se4Coding = nearest): the node
    nearest to the location (clipped to the patch) is the winner, unit k's activity is
    exp(-d_k^2 / variance) with d_k its index distance to the winner, and activities below
    1e-5 are 0. Same layout as :func:`location_code` (C order over azimuth, elevation)."""
    mesh = location_mesh(azimuth_range, elevation_range, shape)
    winner = np.array(
        [
            nearest_index(azimuth_deg, *azimuth_range, shape[0]),
            nearest_index(elevation_deg, *elevation_range, shape[1]),
        ],
        dtype=float,
    )
    d2 = np.sum((mesh.index_coords - winner) ** 2, axis=1)
    code = np.exp(-d2 / float(variance))
    code[code < NEAREST_FLOOR] = 0.0
    return code
