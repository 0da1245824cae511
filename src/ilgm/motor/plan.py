"""The grasp plan the MG module executes: enclosure rate v, approach offset h, wrist target r.

h is given as the Hand Position layer gives it, (azimuth, elevation, radius), and turned into a
Cartesian offset by eq. 17 (Appendix 1, left-handed frame): x = r cos(b) sin(a), y = r sin(b),
z = -r cos(b) cos(a). So a = 0, b = 0 is the near side of the object (toward the body), a = 90
its right side, b < 0 below it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ilgm.body.arm_hand import JOINTS, WRIST_JOINTS


def hand_offset(azimuth_deg: float, elevation_deg: float, radius: float) -> np.ndarray:
    """Eq. 17: the offset h from the object's centre to the via point."""
    a = np.radians(azimuth_deg)
    b = np.radians(elevation_deg)
    return np.array(
        [radius * np.cos(b) * np.sin(a), radius * np.sin(b), -radius * np.cos(b) * np.cos(a)]
    )


# The approach radius's bound: about six times the arm's reach (upper arm 800 + forearm 700 +
# hand, docs/body.md); a via point farther away is no plan, and keeps the compiled trial's
# arithmetic far from overflow.
MAX_RADIUS = 10_000.0

WRIST_LIMITS_DEG = tuple((JOINTS[j].lower_deg, JOINTS[j].upper_deg) for j in WRIST_JOINTS)


@dataclass(frozen=True)
class MotorPlan:
    """v in [0, 1]; h = (azimuth deg, elevation deg, radius units in [0, MAX_RADIUS]); r =
    (bank, pitch, heading) degrees (supination/pronation, extension/flexion, radial/ulnar
    deviation) within the wrist's limits, or None when the wrist is driven otherwise (SE1a's
    automatic palm orientation, or kept at its start). Checked on construction (a
    ValueError names the value); h and r are stored as tuples of floats, copies of what
    was given, and the plan is frozen."""

    v: float
    h: tuple[float, float, float]
    r: tuple[float, float, float] | None = None

    def __post_init__(self):
        if self._plainly_valid():
            return  # the common case, checked without numpy (a plan per trial)
        v = self.v
        if isinstance(v, bool | np.bool_) or not isinstance(
            v, int | float | np.integer | np.floating
        ):
            raise ValueError(f"MotorPlan: enclosure rate v must be a number, got {v!r}")
        if not np.isfinite(v):
            raise ValueError(f"MotorPlan: enclosure rate v must be a finite number, got {v!r}")
        if not 0.0 <= v <= 1.0:
            raise ValueError(f"MotorPlan: enclosure rate v = {v!r} is outside [0, 1]")
        h = np.asarray(self.h, dtype=np.float64)
        if h.shape != (3,) or not np.all(np.isfinite(h)):
            raise ValueError(
                f"MotorPlan: h must be 3 finite numbers (az, el, radius), got {self.h!r}"
            )
        if not 0 <= h[2] <= MAX_RADIUS:
            raise ValueError(
                f"MotorPlan: h radius = {float(h[2])!r} is outside [0, {MAX_RADIUS:g}]"
            )
        if not -90.0 <= h[1] <= 90.0:
            raise ValueError(f"MotorPlan: h elevation = {h[1]!r} deg is outside [-90, 90]")
        if self.r is not None:
            r = np.asarray(self.r, dtype=np.float64)
            if r.shape != (3,) or not np.all(np.isfinite(r)):
                raise ValueError(f"MotorPlan: r must be 3 finite angles in degrees, got {self.r!r}")
            names = ("bank", "pitch", "heading")
            for name, val, (lo, hi) in zip(names, r, WRIST_LIMITS_DEG, strict=True):
                if not lo - 1e-9 <= val <= hi + 1e-9:
                    raise ValueError(
                        f"MotorPlan: wrist {name} = {val!r} deg is outside its joint limits "
                        f"[{lo:g}, {hi:g}]"
                    )
            object.__setattr__(self, "r", tuple(float(x) for x in r))
        # Copies as plain floats, frozen: a caller's list or array changed afterwards cannot
        # change the plan (or send a NaN past the checks above).
        object.__setattr__(self, "v", float(v))
        object.__setattr__(self, "h", tuple(float(x) for x in h))

    def _plainly_valid(self) -> bool:
        """True when v, h and r are plain numbers within range (else __post_init__ says
        what is wrong)."""
        v, h, r = self.v, self.h, self.r
        if not isinstance(v, float) or type(h) is not tuple or len(h) != 3:
            return False
        if not all(isinstance(x, float) and math.isfinite(x) for x in h):
            return False
        if not (0.0 <= v <= 1.0 and 0.0 <= h[2] <= MAX_RADIUS and -90.0 <= h[1] <= 90.0):
            return False
        if r is None:
            return True
        if type(r) is not tuple or len(r) != 3:
            return False
        for val, (lo, hi) in zip(r, WRIST_LIMITS_DEG, strict=True):
            if not isinstance(val, float) or not lo - 1e-9 <= val <= hi + 1e-9:
                return False
        return True

    def offset(self) -> np.ndarray:
        return hand_offset(*self.h)
