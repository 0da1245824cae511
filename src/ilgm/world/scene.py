"""A scene: the target object and the obstacles (the table), and the queries the movement
generator asks of it. The world knows nothing of learning."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.world.contact import capsule_gap, ray_to_surface
from ilgm.world.objects import Cube, Cylinder, Solid, Sphere, WorldObject
from ilgm.world.table import Table


@dataclass(frozen=True)
class Scene:
    object: WorldObject
    table: Table | None = None

    def __post_init__(self):
        if not isinstance(self.object, Sphere | Cube | Cylinder):
            raise TypeError(f"Scene.object must be a Sphere, Cube or Cylinder, got {self.object!r}")
        if self.table is not None and not isinstance(self.table, Table):
            raise TypeError(f"Scene.table must be a Table or None, got {self.table!r}")

    @property
    def center(self) -> np.ndarray:
        """o: the centre of the target object (its centre of mass, P_c)."""
        return np.asarray(self.object.center, dtype=np.float64)

    def object_solid(self) -> Solid:
        return self.object.solid()

    def table_solid(self) -> Solid | None:
        return None if self.table is None else self.table.solid()


@dataclass(frozen=True)
class CapsuleContact:
    gap: float  # skin-to-surface distance; negative = penetration depth
    point: np.ndarray  # the closest point on the solid's surface
    normal: np.ndarray  # unit surface normal pointing INTO the solid


def capsule_contact(start, end, radius: float, solid: Solid) -> CapsuleContact:
    """Contact query between a capsule and a solid: gap, surface point and inward normal."""
    a = np.asarray(start, dtype=np.float64)
    b = np.asarray(end, dtype=np.float64)
    if (
        a.shape != (3,)
        or b.shape != (3,)
        or not (np.all(np.isfinite(a)) and np.all(np.isfinite(b)))
    ):
        raise ValueError(
            f"capsule_contact: endpoints must be finite 3-vectors, got {start!r}, {end!r}"
        )
    if not (np.isfinite(radius) and radius >= 0):
        raise ValueError(f"capsule_contact: radius must be >= 0, got {radius!r}")
    gap, p0, p1, p2, n0, n1, n2, _ = capsule_gap(solid.geometry()[0], *a, *b, float(radius), np.inf)
    return CapsuleContact(float(gap), np.array([p0, p1, p2]), np.array([n0, n1, n2]))


def surface_along_ray(origin, direction, solid: Solid, max_dist: float = 5000.0):
    """First surface point of the solid along a ray: (distance, point, inward normal) or None."""
    o = np.asarray(origin, dtype=np.float64)
    d = np.asarray(direction, dtype=np.float64)
    d = d / np.linalg.norm(d)
    t, p0, p1, p2, n0, n1, n2 = ray_to_surface(solid.geometry()[0], *o, *d, float(max_dist))
    if t < 0:
        return None
    return float(t), np.array([p0, p1, p2]), np.array([n0, n1, n2])
