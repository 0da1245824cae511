"""Grasp error E_min of a contact list: the movement-evaluation (ME) module, paper eqs. 1-4.

For M contacts with points P_i, inward unit normals N_i and unit force directions d_i (fixed by
the hand, DESIGN D1), and object centre P_c, eq. 4 minimised over the force magnitudes is

    E_min = min_{f_i >= f_min}  alpha |F_net| + (1 - alpha) |T_net| / length_scale
                                + beta sum_i acos(d_i . N_i)

    F_net = sum_i f_i (d_i . N_i) N_i                 (eq. 1)
    T_net = sum_i f_i (d_i . N_i) (P_i - P_c) x N_i    (eq. 2)

The slip term (the eq. 3 surrogate) does not depend on f; the other two are norms of linear
maps of f, so the minimum is a small second-order-cone program, solved exactly by the
dedicated interior-point method in `_kernel` (duality-gap certificate, see there).
Torque is divided by `length_scale` so that E is dimensionless (DESIGN D2): pass the object's
radius, or the original simulator's fixed 100 units; this function only takes the number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ilgm.config.profiles import switch_choices
from ilgm.stability._kernel import (
    STATUS_NAMES,
    STATUS_NOT_EVALUABLE,
    UNIT_TOL,
    check_arrays,
    grasp_error_kernel,
    simulator_cost_kernel,
)

__all__ = [
    "DEFAULT_ALPHA",
    "DEFAULT_BETA",
    "DEFAULT_F_MIN",
    "DEFAULT_LENGTH_SCALE",
    "GraspError",
    "grasp_error",
    "grasp_error_kernel",
]

DEFAULT_ALPHA = 0.5
# beta = 0.1 per radian (costBeta's default): the slip term sums over all contacts, and a grasp
# of five to nine contacts tilted 10-50 degrees must be able to stay under costThreshold
# 0.75-0.85; one 45-degree tilt alone (0.08) never decides. See docs/decisions.md, "Stability
# and reward", for the measurement behind it.
DEFAULT_BETA = 0.1
DEFAULT_F_MIN = 1.0
DEFAULT_LENGTH_SCALE = 1.0


@dataclass(frozen=True, slots=True)
class GraspError:
    """The minimised grasp error (eq. 4) of one contact list, with its terms by name.

    value = force + torque + slip (E_min); forces are the minimising magnitudes f_i >= f_min.
    Not evaluable (fewer than two contacts): value = inf, the terms nan, forces all nan.
    gap: the solver's duality-gap certificate, in units of E: value is feasible (it is E at
    the returned forces) and exceeds the true minimum by about gap at most (to the solver's
    1e-8 relative feasibility tolerance). status: "optimal" (certificate met), "trivial"
    (nothing to minimise: no force-carrying contact or zero weights), "inaccurate" (iteration
    limit or round-off floor before the certificate; the best iterate is returned) or
    "not evaluable". iterations: interior-point iterations used.
    """

    value: float
    force: float
    torque: float
    slip: float
    forces: np.ndarray
    n_contacts: int
    evaluable: bool
    reason: str = ""
    gap: float = 0.0
    iterations: int = 0
    status: str = "optimal"

    @classmethod
    def not_evaluable(cls, forces: np.ndarray) -> GraspError:
        """The record of a contact list with fewer than two contacts (eq. 5's special cases):
        no minimum, value inf, terms nan."""
        m = int(forces.shape[0])
        return cls(
            value=math.inf,
            force=math.nan,
            torque=math.nan,
            slip=math.nan,
            forces=forces,
            n_contacts=m,
            evaluable=False,
            reason=f"fewer than two contacts (M = {m})",
            gap=math.nan,
            iterations=0,
            status=STATUS_NAMES[STATUS_NOT_EVALUABLE],
        )

    def terms(self) -> dict[str, float]:
        """The three terms of eq. 4 by name."""
        return {"force": self.force, "torque": self.torque, "slip": self.slip}


_ARRAY_NAMES = {1: "points", 2: "normals", 3: "directions", 4: "center"}


def _as_contacts(name: str, a: object) -> np.ndarray:
    try:
        arr = np.asarray(a, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real (M, 3) array, got {a!r}") from None
    if arr.ndim != 2 or arr.shape[1] != 3:
        if arr.size == 0 and arr.ndim in (1, 2):
            return np.zeros((0, 3))  # [] or an empty (0, k) array: no contacts
        raise ValueError(f"{name} must have shape (M, 3), got shape {arr.shape}")
    return np.ascontiguousarray(arr)


def _check_scalar(name: str, value: object, *, lo: float, lo_open: bool, hi: float) -> float:
    try:
        v = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a real number, got {value!r}") from None
    ok = math.isfinite(v) and (v > lo if lo_open else v >= lo) and v <= hi
    if not ok:
        lo_s = f"{name} > {lo:g}" if lo_open else f"{name} >= {lo:g}"
        hi_s = "" if hi == math.inf else f" and {name} <= {hi:g}"
        raise ValueError(f"{name} must be finite with {lo_s}{hi_s}, got {value!r}")
    return v


def grasp_error(
    points: np.ndarray,
    normals: np.ndarray,
    directions: np.ndarray,
    center: np.ndarray,
    *,
    alpha: float = DEFAULT_ALPHA,
    beta: float = DEFAULT_BETA,
    f_min: float = DEFAULT_F_MIN,
    length_scale: float = DEFAULT_LENGTH_SCALE,
) -> GraspError:
    """Minimum over the force magnitudes of the grasp cost E (paper eq. 4), exactly.

    points, normals, directions: (M, 3) contact points P_i, unit surface normals N_i pointing
    into the object, unit force directions d_i; center: (3,) the object's centre P_c.
    alpha in [0, 1] weighs force against torque, beta >= 0 the slip term, f_min > 0 is the
    least force magnitude, length_scale > 0 divides the torque (DESIGN D2).
    Raises ValueError, naming the argument, on bad shapes, non-finite values, non-unit
    normals/directions or parameters out of range.
    """
    p = _as_contacts("points", points)
    n = _as_contacts("normals", normals)
    d = _as_contacts("directions", directions)
    try:
        c = np.asarray(center, dtype=np.float64)
    except (TypeError, ValueError):
        raise ValueError(f"center must be a real (3,) array, got {center!r}") from None
    if c.shape != (3,):
        raise ValueError(f"center must have shape (3,), got shape {c.shape}")
    M = p.shape[0]
    if n.shape[0] != M or d.shape[0] != M:
        raise ValueError(
            "points, normals and directions must have the same number of rows M, got "
            f"{M}, {n.shape[0]} and {d.shape[0]}"
        )
    a = _check_scalar("alpha", alpha, lo=0.0, lo_open=False, hi=1.0)
    b = _check_scalar("beta", beta, lo=0.0, lo_open=False, hi=math.inf)
    fm = _check_scalar("f_min", f_min, lo=0.0, lo_open=True, hi=math.inf)
    ls = _check_scalar("length_scale", length_scale, lo=0.0, lo_open=True, hi=math.inf)
    if not c.flags.c_contiguous:
        c = np.ascontiguousarray(c)
    code, row, bad = check_arrays(p, n, d, c, UNIT_TOL)
    if code:
        if code <= 3:
            name = _ARRAY_NAMES[code]
            raise ValueError(f"{name} must be finite, got {bad!r} in row {row}")
        if code == 4:
            raise ValueError(f"center must be finite, got {bad!r} at index {row}")
        name = "normals" if code == 5 else "directions"
        raise ValueError(
            f"{name} must be unit vectors (to {UNIT_TOL:g}), got length {bad!r} in row {row}"
        )

    return solved_grasp_error(p, n, d, c, a, b, fm, ls)


COST_MODELS = switch_choices("costModel")


def solved_grasp_error(points, normals, directions, center, alpha, beta, f_min, length_scale):
    """`grasp_error` without validation (the arrays C-contiguous float64, the parameters in
    range): the compiled solve and its record."""
    return _record(
        grasp_error_kernel(points, normals, directions, center, alpha, beta, f_min, length_scale),
        points.shape[0],
    )


def solved_simulator_cost(points, normals, directions, virtual, center, slip_cost, f_min):
    """The original simulator's grasp cost (switch costModel = simulator;
    `_kernel.simulator_cost_kernel`) minimised exactly over the forces, as a GraspError record:
    value, its force, torque and slip terms, the forces. No validation."""
    return _record(
        simulator_cost_kernel(points, normals, directions, virtual, center, slip_cost, f_min),
        points.shape[0],
    )


def _record(result: tuple, m: int) -> GraspError:
    value, force, torque, slip, forces, status, iterations, gap = result
    forces.flags.writeable = False
    if m < 2:
        return GraspError.not_evaluable(forces)
    return GraspError(
        value=value,
        force=force,
        torque=torque,
        slip=slip,
        forces=forces,
        n_contacts=m,
        evaluable=True,
        reason="",
        gap=gap,
        iterations=iterations,
        status=STATUS_NAMES[status],
    )
