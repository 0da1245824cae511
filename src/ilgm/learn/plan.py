"""Records the learner hands out: a grasp Plan (Steps 2-8) and a layer's distribution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["LayerDistribution", "Plan"]


@dataclass(frozen=True, slots=True)
class Plan:
    """A grasp plan: the chosen units (Steps 2, 6) and their population vectors (Step 8).

    ``v``: enclosure rate in [0, 1]. ``h``: (azimuth_deg, elevation_deg, radius).
    ``r``: (bank_deg, pitch_deg, heading_deg), or None without a Wrist Rotation layer or
    before the wrist is planned. Unit indices are flat (C order over the layer's mesh).
    ``*_explored``: True when the unit was picked uniformly (exploration, eqs. 8, 13), False
    when picked from the layer's distribution. ``*_probability``: the layer's distribution
    (eq. 7 / 12) at the chosen unit, whichever way it was picked.
    """

    v_index: int
    h_index: int
    r_index: int | None
    v: float
    h: tuple[float, float, float]
    r: tuple[float, float, float] | None
    v_explored: bool
    h_explored: bool
    r_explored: bool | None
    v_probability: float
    h_probability: float
    r_probability: float | None
    testing: bool = False


@dataclass(frozen=True)
class LayerDistribution:
    """A layer's probability distribution shaped like its mesh, with the preferred values.

    ``probability[i, j, k]`` is the probability of the unit whose preferred values are
    ``axes[0][i], axes[1][j], axes[2][k]`` (dimension names in ``names``); it sums to 1.
    """

    probability: np.ndarray
    axes: tuple[np.ndarray, ...]
    names: tuple[str, ...]

    @property
    def flat(self) -> np.ndarray:
        """The distribution over flat unit numbers (C order)."""
        return self.probability.reshape(-1)
