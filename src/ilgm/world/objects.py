"""The objects of the paper's experiments (D13): a sphere modelled as a regular dodecahedron,
a cube, and a cylinder (the dowel) tilted in the frontal plane. Each has a size and a pose and
packs itself into the arrays the compiled contact queries take.

Sizes default to the original simulator's (DESIGN): dodecahedron circumradius 132, cube side 66,
dowel radius 100 and length 700, in its length units (docs/body.md).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import lru_cache

import numpy as np

from ilgm import bounds
from ilgm.world.solids import (
    KIND_BOX,
    KIND_CYLINDER,
    KIND_POLYTOPE,
    signed_distance,
    solid_geometry,
)

_PHI = (1.0 + 5.0**0.5) / 2.0
# A regular dodecahedron's inradius / circumradius.
DODECAHEDRON_IN_OVER_CIRCUM = float(np.sqrt((5.0 + 2.0 * 5.0**0.5) / 15.0))


def _dodecahedron_face_normals() -> np.ndarray:
    # The face normals of a regular dodecahedron point at the 12 vertices of an icosahedron.
    n = []
    for s1 in (-1.0, 1.0):
        for s2 in (-1.0, 1.0):
            n.append((0.0, s1, s2 * _PHI))
            n.append((s1, s2 * _PHI, 0.0))
            n.append((s2 * _PHI, 0.0, s1))
    arr = np.array(n)
    return arr / np.linalg.norm(arr, axis=1, keepdims=True)


@lru_cache(maxsize=64)
def _dodecahedron_geometry(inradius: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face planes (12, 4), vertices (20, 3) and faces as vertex loops (12, 5), counter-clockwise
    seen from outside, of a regular dodecahedron with the given inradius."""
    n = _dodecahedron_face_normals()
    verts = []
    for i in range(12):
        for j in range(i + 1, 12):
            for k in range(j + 1, 12):
                a = n[[i, j, k]]
                if abs(np.linalg.det(a)) < 1e-9:
                    continue
                v = np.linalg.solve(a, np.full(3, inradius))
                if np.all(n @ v <= inradius * (1 + 1e-9)) and not any(
                    np.linalg.norm(v - w) < 1e-6 * inradius for w in verts
                ):
                    verts.append(v)
    verts = np.array(verts)
    assert verts.shape == (20, 3), verts.shape
    faces = np.empty((12, 5), dtype=np.int64)
    for f in range(12):
        idx = np.flatnonzero(np.abs(verts @ n[f] - inradius) < 1e-6 * inradius)
        assert idx.size == 5
        c = verts[idx].mean(axis=0)
        u = verts[idx[0]] - c
        u /= np.linalg.norm(u)
        w = np.cross(n[f], u)
        ang = np.arctan2((verts[idx] - c) @ w, (verts[idx] - c) @ u)
        faces[f] = idx[np.argsort(ang)]  # counter-clockwise about the outward normal
    planes = np.hstack([n, np.full((12, 1), inradius)])
    return planes, verts, faces


@lru_cache(maxsize=64)
def _prism_geometry(
    sides: int, circumradius: float, half_length: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Face planes, vertices and faces (counter-clockwise from outside) of a right regular
    prism along local x: `sides` side faces and two caps. The first vertex of each ring lies
    toward local +z, as the original simulator's `Segment.setupSolid` puts it (the joint
    axis's perpendicular, +z for its bar `ibar.seg`), so a hexagon's flat faces face +-y.
    Faces are padded to one vertex count by repeating their last vertex (a zero edge)."""
    ang = 2.0 * np.pi * np.arange(sides) / sides
    ring = np.stack([np.zeros(sides), circumradius * np.sin(ang), circumradius * np.cos(ang)], 1)
    verts = np.vstack([ring + (-half_length, 0, 0), ring + (half_length, 0, 0)])
    # the faces in the simulator's order (`Segment.setupSolid`: the sides, then the caps;
    # its sides turn the other way round the axis from ours): the order contactFace =
    # crossed takes the first crossed face in
    loops = [[i, (i + 1) % sides, sides + (i + 1) % sides, sides + i] for i in range(sides)]
    loops = loops[::-1] + [list(range(sides)), list(range(sides, 2 * sides))]  # caps -x, +x
    width = max(4, sides)
    planes, faces = [], []
    for loop in loops:
        p = verts[loop]
        c = p.mean(axis=0)
        n = np.cross(p[1] - p[0], p[2] - p[1])
        n /= np.linalg.norm(n)
        if n @ c < 0.0:  # the centre is inside: the outward normal points away from it
            n, loop = -n, loop[::-1]
        planes.append((*n, float(n @ c)))
        faces.append(loop + [loop[-1]] * (width - len(loop)))
    return np.array(planes), verts, np.array(faces, dtype=np.int64)


def _check_center(center, where: str) -> np.ndarray:
    c = np.asarray(center, dtype=np.float64)
    if c.shape != (3,) or not np.all(np.isfinite(c)):
        raise ValueError(f"{where}: centre must be 3 finite numbers, got {center!r}")
    return c


def _check_placed(center, where: str) -> None:
    """Where a centre enters (the constructor, never a trial): within reach of the arm and a
    generous margin (ilgm.bounds), so that no trial's transport runs toward 1e308."""
    _check_center(center, where)
    bounds.object_center(center, f"{where}: centre")


def _check_positive(value, name: str, where: str) -> float:
    v = float(value)
    if not np.isfinite(v) or v <= 0:
        raise ValueError(f"{where}: {name} must be a positive number, got {value!r}")
    if v > bounds.MAX_LENGTH:
        raise bounds.BoundError(
            f"{where}: {name} = {v:g} is above its bound {bounds.MAX_LENGTH:g} (about five "
            f"times the arm's reach of {bounds.ARM_REACH:g})"
        )
    return v


def tilt_rotation(tilt_deg: float) -> np.ndarray:
    """Rotation about z (the frontal plane) by tilt degrees: tilt 0 keeps the local x axis
    horizontal (along +x), 90 turns it vertical (along +y)."""
    t = np.radians(tilt_deg)
    c, s = np.cos(t), np.sin(t)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Solid:
    """A convex solid in packed form: what the compiled queries need."""

    kind: int
    center: np.ndarray
    rotation: np.ndarray
    planes: np.ndarray  # (K, 4) face planes n.x = d in the local frame (polytope only)
    vertices: np.ndarray  # (V, 3) polytope vertices in the local frame
    faces: np.ndarray  # (K, n) vertex loops of the faces, counter-clockwise from outside
    dims: np.ndarray  # box half extents, or cylinder (radius, half length, 0)

    def signed_distance(self, x) -> tuple[float, np.ndarray]:
        """Signed distance of a world point and the outward surface normal there."""
        x = np.asarray(x, dtype=np.float64)
        d, n0, n1, n2 = signed_distance(self.geometry()[0], x[0], x[1], x[2])
        return float(d), np.array([n0, n1, n2])

    def geometry(self):
        """The `ilgm.world.solids.SOLID` record (an array of one) compiled code takes."""
        return solid_geometry(*self.packed())

    def packed(self):
        return (
            self.kind,
            self.center,
            self.rotation,
            self.planes,
            self.vertices,
            self.faces,
            self.dims,
        )


_NO_PLANES = np.zeros((1, 4))
_NO_VERTS = np.zeros((1, 3))
_NO_FACES = np.zeros((1, 1), dtype=np.int64)


@dataclass(frozen=True)
class Sphere:
    """The paper's "sphere": a regular dodecahedron of the given circumradius."""

    circumradius: float = 132.0
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    name: str = field(default="sphere", init=False)

    def __post_init__(self):
        _check_positive(self.circumradius, "circumradius", "Sphere")
        _check_placed(self.center, "Sphere")

    @property
    def inradius(self) -> float:
        return self.circumradius * DODECAHEDRON_IN_OVER_CIRCUM

    @property
    def grasp_radius(self) -> float:
        """The radius the fingers close around (D2's per-object length scale)."""
        return self.inradius

    def solid(self) -> Solid:
        planes, verts, faces = _dodecahedron_geometry(self.inradius)
        return Solid(
            KIND_POLYTOPE,
            _check_center(self.center, "Sphere"),
            np.eye(3),
            planes,
            verts,
            faces,
            np.zeros(3),
        )

    def moved(self, center) -> Sphere:
        return Sphere(self.circumradius, tuple(map(float, center)))


@dataclass(frozen=True)
class Cube:
    """A cube of the given side; `rotation_deg` turns it about the vertical axis."""

    side: float = 66.0
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    rotation_deg: float = 0.0
    name: str = field(default="cube", init=False)

    def __post_init__(self):
        _check_positive(self.side, "side", "Cube")
        _check_placed(self.center, "Cube")
        if not np.isfinite(self.rotation_deg):
            raise ValueError(f"Cube: rotation must be finite, got {self.rotation_deg!r}")

    @property
    def grasp_radius(self) -> float:
        return self.side / 2.0

    def solid(self) -> Solid:
        t = np.radians(self.rotation_deg)
        c, s = np.cos(t), np.sin(t)
        rot = np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
        h = self.side / 2.0
        return Solid(
            KIND_BOX,
            _check_center(self.center, "Cube"),
            rot,
            _NO_PLANES,
            _NO_VERTS,
            _NO_FACES,
            np.array([h, h, h]),
        )

    def moved(self, center) -> Cube:
        return Cube(self.side, tuple(map(float, center)), self.rotation_deg)


# Side counts a prism may have: its faces must fit the polytope record (ilgm.world.solids).
PRISM_SIDES = (3, 4, 5, 6)


@dataclass(frozen=True)
class Cylinder:
    """The dowel: a capped cylinder whose axis is tilted in the frontal plane (0 horizontal,
    90 vertical, D13). With `sides` (3-6) a regular prism of that many side faces and
    circumradius `radius` instead: the original simulator's bar is a hexagonal one
    (`Segment.setupSolid(6, 100)`); 0 is round."""

    radius: float = 100.0
    length: float = 700.0
    center: tuple[float, float, float] = (0.0, 0.0, 0.0)
    tilt_deg: float = 0.0
    sides: int = 0
    name: str = field(default="cylinder", init=False)

    def __post_init__(self):
        _check_positive(self.radius, "radius", "Cylinder")
        _check_positive(self.length, "length", "Cylinder")
        _check_placed(self.center, "Cylinder")
        if not np.isfinite(self.tilt_deg):
            raise ValueError(f"Cylinder: tilt must be finite, got {self.tilt_deg!r}")
        if self.sides != 0 and self.sides not in PRISM_SIDES:
            raise ValueError(
                f"Cylinder: sides must be 0 (round) or one of {PRISM_SIDES}, got {self.sides!r}"
            )

    @property
    def grasp_radius(self) -> float:
        """The round one's radius; a prism's inradius (as the dodecahedron's, D2)."""
        return self.radius * (np.cos(np.pi / self.sides) if self.sides else 1.0)

    @property
    def axis(self) -> np.ndarray:
        return tilt_rotation(self.tilt_deg)[:, 0]

    def solid(self) -> Solid:
        pose = _check_center(self.center, "Cylinder"), tilt_rotation(self.tilt_deg)
        if self.sides:
            prism = _prism_geometry(int(self.sides), float(self.radius), self.length / 2.0)
            return Solid(KIND_POLYTOPE, *pose, *prism, np.zeros(3))
        dims = np.array([self.radius, self.length / 2.0, 0.0])
        return Solid(KIND_CYLINDER, *pose, _NO_PLANES, _NO_VERTS, _NO_FACES, dims)

    def moved(self, center) -> Cylinder:
        return Cylinder(
            self.radius, self.length, tuple(map(float, center)), self.tilt_deg, self.sides
        )


WorldObject = Sphere | Cube | Cylinder


def make_object(
    kind: str,
    size: float | None = None,
    center=(0.0, 0.0, 0.0),
    tilt_deg: float = 0.0,
    length: float | None = None,
) -> WorldObject:
    """Build an object by name ("sphere", "cube", "cylinder") with an optional size."""
    if kind == "sphere":
        return Sphere(132.0 if size is None else size, tuple(center))
    if kind == "cube":
        return Cube(66.0 if size is None else size, tuple(center))
    if kind == "cylinder":
        return Cylinder(
            100.0 if size is None else size,
            700.0 if length is None else length,
            tuple(center),
            tilt_deg,
        )
    raise ValueError(f"unknown object kind {kind!r}: expected sphere, cube or cylinder")
