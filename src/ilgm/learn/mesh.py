"""A layer as a mesh of units with preferred values (paper: "Movement parameter representation").

Each unit of a layer (V, H, R, and the population-coded affordances) sits at an integer index
in a D-dimensional mesh and has a preferred value per dimension. Units are numbered in C order
over the mesh. The mesh index coordinates, not the preferred values, define the distance delta
of eqs. 9 and 14 (DESIGN D5): the Euclidean distance between unit indices, not squared, with
wrap-around on a circular dimension.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

__all__ = ["Dimension", "Mesh"]


@dataclass(frozen=True)
class Dimension:
    """One dimension of a mesh: ``n`` units with preferred values over ``lo..hi``.

    ``circular``: ``lo`` and ``hi`` are the same point (Hand Position azimuth over
    [-180, 180), DESIGN D12), so the units are spaced by ``(hi - lo) / n`` without
    duplicating the endpoint, and index distances wrap around.
    Otherwise both ends are preferred values (``numpy.linspace(lo, hi, n)``).
    ``n == 1`` gives the single preferred value ``single_value`` (a neutral value supplied by
    the caller, e.g. wrist deviation 0 or a fixed radius), whatever ``lo`` and ``hi`` are.
    ``lo == hi`` with ``n > 1`` (not circular) gives ``n`` units that all prefer ``lo``: the
    original simulator's Hand Position radius, fixed at 400 whatever its unit (switch hpRanges).
    """

    name: str
    lo: float
    hi: float
    n: int
    circular: bool = False
    single_value: float = 0.0

    def __post_init__(self) -> None:
        if isinstance(self.n, bool) or int(self.n) != self.n or self.n < 1:
            raise ValueError(f"dimension {self.name!r}: n must be a positive integer, got {self.n}")
        if self.n > 1 and not (self.hi > self.lo or (self.hi == self.lo and not self.circular)):
            raise ValueError(f"dimension {self.name!r}: need hi > lo, got [{self.lo}, {self.hi}]")

    @property
    def period(self) -> float:
        """Length of the circle of a circular dimension (``hi - lo``)."""
        return float(self.hi - self.lo)

    @property
    def wraps(self) -> bool:
        """True when this dimension is circular and has more than one unit."""
        return self.circular and self.n > 1

    def preferred_values(self) -> np.ndarray:
        """The ``n`` preferred values of this dimension, in index order."""
        if self.n == 1:
            return np.array([float(self.single_value)])
        if self.circular:
            # D12: -180 and 180 coincide, so n units split the circle into n equal steps.
            return self.lo + (self.hi - self.lo) * np.arange(self.n) / self.n
        return np.linspace(float(self.lo), float(self.hi), self.n)


def _readonly(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


class Mesh:
    """A mesh of units over several :class:`Dimension` objects, numbered in C order."""

    def __init__(self, dimensions: Sequence[Dimension]) -> None:
        self.dimensions: tuple[Dimension, ...] = tuple(dimensions)
        if not self.dimensions:
            raise ValueError("a mesh needs at least one dimension")
        self.names: tuple[str, ...] = tuple(d.name for d in self.dimensions)
        self.shape: tuple[int, ...] = tuple(int(d.n) for d in self.dimensions)
        self.ndim: int = len(self.shape)
        self.size: int = int(np.prod(self.shape))
        self.axes: tuple[np.ndarray, ...] = tuple(
            _readonly(d.preferred_values()) for d in self.dimensions
        )
        grids = np.meshgrid(*[np.arange(n) for n in self.shape], indexing="ij")
        # (size, ndim) integer index of each unit, C order (last dimension fastest).
        self.index_coords: np.ndarray = _readonly(np.stack([g.ravel() for g in grids], axis=1))
        # (size, ndim) preferred value of each unit, P_X^k of eq. 15.
        self.preferred: np.ndarray = _readonly(
            np.stack([ax[ix] for ax, ix in zip(self.axes, self.index_coords.T, strict=True)], 1)
        )
        self._wraps = np.array([d.wraps for d in self.dimensions])
        self._sizes = np.array(self.shape, dtype=float)

    def __repr__(self) -> str:
        dims = ", ".join(f"{d.name}:{d.n}" for d in self.dimensions)
        return f"Mesh({dims})"

    # -- indices ---------------------------------------------------------------------------
    def unravel(self, unit: int) -> tuple[int, ...]:
        """Mesh index (one integer per dimension) of flat unit number ``unit``."""
        return tuple(int(i) for i in np.unravel_index(int(unit), self.shape))

    def ravel(self, index: Sequence[int]) -> int:
        """Flat unit number of the mesh index ``index`` (C order)."""
        return int(np.ravel_multi_index(tuple(int(i) for i in index), self.shape))

    # -- distances and population codes (eqs. 9, 14) ---------------------------------------
    def _index_offsets(self, coords: np.ndarray, point: np.ndarray) -> np.ndarray:
        """|index - point| per dimension, wrapped on circular dimensions."""
        diff = np.abs(coords - point)
        if self._wraps.any():
            w = self._wraps
            d = np.mod(diff[..., w], self._sizes[w])
            diff[..., w] = np.minimum(d, self._sizes[w] - d)
        return diff

    def index_distance_table(self) -> np.ndarray:
        """(size, size) Euclidean distances between unit indices (delta of eq. 9, D5)."""
        c = self.index_coords.astype(float)
        diff = self._index_offsets(c[:, None, :], c[None, :, :])
        return np.sqrt(np.sum(diff * diff, axis=-1))

    def distance_to(self, point: Sequence[float] | np.ndarray) -> np.ndarray:
        """Distance from every unit's index to a (possibly fractional) index point."""
        p = np.asarray(point, dtype=float).reshape(self.ndim)
        diff = self._index_offsets(self.index_coords.astype(float), p)
        return np.sqrt(np.sum(diff * diff, axis=-1))

    def code_table(self, sigma2: float) -> np.ndarray:
        """(size, size) table: row k is the population code of unit k, exp(-delta/(2 sigma^2)).

        Precomputed once per layer so Step 3 / Step 7 is a row lookup.
        """
        _check_sigma2(sigma2)
        return np.exp(-self.index_distance_table() / (2.0 * sigma2))

    def population_code(self, unit: int, sigma2: float) -> np.ndarray:
        """Population code of one unit (eq. 9): exp(-delta(k, unit) / (2 sigma^2))."""
        return self.code_at(self.index_coords[int(unit)], sigma2)

    def code_at(self, point: Sequence[float] | np.ndarray, sigma2: float) -> np.ndarray:
        """Population code centred on a fractional index ``point`` (eq. 9's form)."""
        _check_sigma2(sigma2)
        return np.exp(-self.distance_to(point) / (2.0 * sigma2))

    # -- population vector (eq. 15, D16) ---------------------------------------------------
    def population_vectors(self, activities: np.ndarray) -> np.ndarray:
        """Population vectors of several activity patterns, shape (m, size) -> (m, ndim).

        Eq. 15 read as the activity-weighted MEAN of the preferred values (D16): the literal
        sum would leave the range. A circular dimension is averaged on the circle (atan2 of
        the weighted sin and cos), so -170 and 170 average to 180, not 0; circular values are
        returned in atan2's convention, (c - period/2, c + period/2] around the centre c of the
        dimension's range (azimuth: (-180, 180]). When the weighted sin and cos both vanish
        (e.g. uniform activity around the whole circle) the centre c is returned.
        """
        w = np.asarray(activities, dtype=float)
        if w.ndim != 2 or w.shape[1] != self.size:
            raise ValueError(f"activities must have shape (m, {self.size}), got {w.shape}")
        total = w.sum(axis=1)
        if np.any(total <= 0.0):
            raise ValueError("population vector of a pattern with no positive activity")
        out = (w @ self.preferred) / total[:, None]
        for d, dim in enumerate(self.dimensions):
            if not dim.wraps:
                continue
            centre = 0.5 * (dim.lo + dim.hi)
            theta = (2.0 * np.pi / dim.period) * (self.preferred[:, d] - centre)
            s = w @ np.sin(theta)
            c = w @ np.cos(theta)
            val = centre + np.arctan2(s, c) * (dim.period / (2.0 * np.pi))
            # atan2 may give -pi for a rounding-negative sin sum; keep the half-open range.
            out[:, d] = np.where(val <= centre - 0.5 * dim.period, val + dim.period, val)
        return out

    def population_vector(self, activity: np.ndarray) -> np.ndarray:
        """Population vector (eq. 15, D16) of one activity pattern: shape (ndim,)."""
        return self.population_vectors(np.asarray(activity, dtype=float).reshape(1, -1))[0]


def _check_sigma2(sigma2: float) -> None:
    if not sigma2 > 0.0:
        raise ValueError(f"sigma2 must be positive, got {sigma2}")
