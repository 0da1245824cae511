"""Wrist Rotation layer R: r = (bank, pitch, heading) of the wrist.

A 3-D mesh (paper: "Wrist rotation (R) layer"; Appendix 3 tags rotBANK, rotPITCH,
rotHEADING = supination/pronation, extension/flexion, radial/ulnar deviation) of
hand_rotBANK_code_len x hand_rotPITCH_code_len x hand_rotHEADING_code_len units over the
wrist's joint limits (DESIGN D12). A dimension with one unit sits at the neutral angle 0.
The layer is absent (None) when the sizes are N/A (SE1a, automatic palm orientation).
"""

from __future__ import annotations

from .mesh import Dimension, Mesh

__all__ = [
    "BANK_RANGE",
    "HEADING_RANGE",
    "PITCH_RANGE",
    "SIMULATOR_BANK_RANGE",
    "wrist_rotation_mesh",
]

# Wrist joint limits of the original simulator, degrees (DESIGN "Facts").
BANK_RANGE: tuple[float, float] = (-180.0, 80.0)
PITCH_RANGE: tuple[float, float] = (-90.0, 90.0)
HEADING_RANGE: tuple[float, float] = (-20.0, 80.0)
# The bank range of the simulator's Wrist Rotation layer (switch hpRanges = simulator):
# Motor.java's hand_rotBANK_scale/offset, -(180 + 10) deg from +10, i.e. +10 .. -180.
SIMULATOR_BANK_RANGE: tuple[float, float] = (-180.0, 10.0)


def wrist_rotation_mesh(
    n_bank: int | None,
    n_pitch: int | None,
    n_heading: int | None,
    *,
    bank_range: tuple[float, float] = BANK_RANGE,
    pitch_range: tuple[float, float] = PITCH_RANGE,
    heading_range: tuple[float, float] = HEADING_RANGE,
    neutral: float = 0.0,
) -> Mesh | None:
    """Mesh of the R layer, dimensions (bank, pitch, heading); None when all sizes are None."""
    sizes = (n_bank, n_pitch, n_heading)
    if all(n is None for n in sizes):
        return None
    if any(n is None for n in sizes):
        raise ValueError(f"wrist rotation sizes must be all given or all None (N/A): {sizes}")
    return Mesh(
        [
            Dimension("bank", *bank_range, n_bank, circular=False, single_value=neutral),
            Dimension("pitch", *pitch_range, n_pitch, circular=False, single_value=neutral),
            Dimension("heading", *heading_range, n_heading, circular=False, single_value=neutral),
        ]
    )
