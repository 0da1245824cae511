"""The table of SE2 (ours to model: the original had none): a horizontal slab, an obstacle that
the arm and hand must not penetrate. It sits either just below the object (SE2a, the cube on
the table) or just above it (SE2b, the cube under the table)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.world.contact import capsule_gap
from ilgm.world.objects import _NO_FACES, _NO_PLANES, _NO_VERTS, Solid
from ilgm.world.solids import KIND_BOX


@dataclass(frozen=True)
class Table:
    """A slab: its top surface at height `top`, `thickness` thick, spanning x and z ranges."""

    top: float
    thickness: float = 40.0
    x_range: tuple[float, float] = (-1500.0, 1500.0)
    z_range: tuple[float, float] = (-300.0, 1800.0)

    def __post_init__(self):
        if not np.isfinite(self.top):
            raise ValueError(f"Table: top must be finite, got {self.top!r}")
        if not (np.isfinite(self.thickness) and self.thickness > 0):
            raise ValueError(f"Table: thickness must be positive, got {self.thickness!r}")
        for name, (lo, hi) in (("x_range", self.x_range), ("z_range", self.z_range)):
            if not (np.isfinite(lo) and np.isfinite(hi) and lo < hi):
                raise ValueError(f"Table: {name} must be an increasing pair, got {(lo, hi)!r}")

    @property
    def bottom(self) -> float:
        return self.top - self.thickness

    def solid(self) -> Solid:
        c = np.array([sum(self.x_range) / 2, self.top - self.thickness / 2, sum(self.z_range) / 2])
        h = np.array(
            [
                (self.x_range[1] - self.x_range[0]) / 2,
                self.thickness / 2,
                (self.z_range[1] - self.z_range[0]) / 2,
            ]
        )
        return Solid(KIND_BOX, c, np.eye(3), _NO_PLANES, _NO_VERTS, _NO_FACES, h)


def table_penetrations(
    segments: np.ndarray, radii: np.ndarray, table: Table, tolerance: float = 0.5
) -> np.ndarray:
    """Indices of the capsules (segments (S, 2, 3), radii (S,)) that penetrate the table by
    more than `tolerance` units."""
    g = table.solid().geometry()[0]
    hits = []
    for i in range(segments.shape[0]):
        gap = capsule_gap(g, *segments[i, 0], *segments[i, 1], float(radii[i]), np.inf)[0]
        if gap < -tolerance:
            hits.append(i)
    return np.array(hits, dtype=np.int64)
