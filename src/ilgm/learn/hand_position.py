"""Hand Position layer H: the via-point offset h = (azimuth, elevation, radius).

A 3-D mesh (paper: "Hand position (H) layer"; Appendix 3 tags locMER, locPAR, locRAD) of
hand_locMER_code_len x hand_locPAR_code_len x hand_locRAD_code_len units. Azimuth spans
[-180, 180) and wraps (DESIGN D12; Fig. 14: 180 and -180 coincide), elevation [-90, 90],
radius a caller-given range tied to the object's size. Angles in degrees.
"""

from __future__ import annotations

from .mesh import Dimension, Mesh

__all__ = [
    "AZIMUTH_RANGE",
    "ELEVATION_RANGE",
    "SIMULATOR_AZIMUTH_RANGE",
    "SIMULATOR_ELEVATION_RANGE",
    "SIMULATOR_RADIUS",
    "hand_position_mesh",
]

AZIMUTH_RANGE: tuple[float, float] = (-180.0, 180.0)
ELEVATION_RANGE: tuple[float, float] = (-90.0, 90.0)
# The original simulator's ranges (switch hpRanges = simulator): Motor.java's
# hand_locMER_scale/offset (120 deg from -30), hand_locPAR_scale/offset (120 deg from -60), both
# ends preferred values (PopulationCode.pref_value), and the radius it set to 400 whatever the
# unit (nextMotorPlan / nextNoisyMotorPlan: q.z = 400), measured to the wrist
# (Graspable.reachoffset reaches the via point with the wrist).
SIMULATOR_AZIMUTH_RANGE: tuple[float, float] = (-30.0, 90.0)
SIMULATOR_ELEVATION_RANGE: tuple[float, float] = (-60.0, 60.0)
SIMULATOR_RADIUS: float = 400.0


def hand_position_mesh(
    n_azimuth: int,
    n_elevation: int,
    n_radius: int,
    radius_range: tuple[float, float],
    *,
    radius_single: float | None = None,
    azimuth_range: tuple[float, float] = AZIMUTH_RANGE,
    elevation_range: tuple[float, float] = ELEVATION_RANGE,
    azimuth_circular: bool | None = None,
    azimuth_single: float = 0.0,
    elevation_single: float = 0.0,
) -> Mesh:
    """Mesh of the H layer, dimensions (azimuth, elevation, radius).

    ``radius_single``: the fixed radius when ``n_radius == 1`` (default: the middle of
    ``radius_range``). ``azimuth_circular``: default True exactly when the azimuth range
    spans a full 360 degrees.
    """
    a_lo, a_hi = azimuth_range
    if azimuth_circular is None:
        azimuth_circular = abs((a_hi - a_lo) - 360.0) < 1e-9
    r_lo, r_hi = radius_range
    if radius_single is None:
        radius_single = 0.5 * (r_lo + r_hi)
    e_lo, e_hi = elevation_range
    return Mesh(
        [
            Dimension("azimuth", a_lo, a_hi, n_azimuth, azimuth_circular, azimuth_single),
            Dimension("elevation", e_lo, e_hi, n_elevation, False, elevation_single),
            Dimension("radius", r_lo, r_hi, n_radius, False, radius_single),
        ]
    )
