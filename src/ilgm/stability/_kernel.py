"""Compiled kernels of the movement-evaluation module: the grasp error of paper eq. 4 and the
simulator's cost, each minimised over the contact forces: a contact set (points, normals,
push directions) is turned into the cone program of ``_socp`` and its minimiser evaluated
exactly; plus the arrays' checks. All arithmetic is float64 and deterministic.

The compiled code is split by concept over these files (the cone algebra ``_cones``, the
Newton step's linear systems ``_kkt``, the interior-point method ``_socp``, the grasp error's
kernels ``_kernel``) and the kernels call each other across them: numba's on-disk cache
(cache=True) is keyed on a function's own file only, so ``ilgm._numba_cache`` names the cache
folder by a digest of every compiled source, and any edit to any of them compiles afresh.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from ilgm.stability._socp import (  # noqa: F401  (the status codes: this module's old names)
    STATUS_INACCURATE,
    STATUS_OPTIMAL,
    STATUS_TRIVIAL,
    solve_grasp_socp,
)

# A contact with |d.N| at or below this pushes tangentially: it adds no normal force for any
# bounded magnitude, and keeping its (near-)zero column would only let the solver chase
# astronomically large forces. Its force is reported as f_min.
TANGENT_TOL = 1e-12
# A cone (force or torque) whose largest entry is this small relative to the other's is dropped;
# its contribution is still evaluated exactly at the returned forces.
CONE_DROP_TOL = 1e-14
# Normals and directions must be unit vectors to this tolerance (the map (d.N) N assumes it).
UNIT_TOL = 1e-6

# solver status of the extended kernel (beyond those of _socp)
STATUS_NOT_EVALUABLE = -1

STATUS_NAMES = {
    STATUS_OPTIMAL: "optimal",
    STATUS_INACCURATE: "inaccurate",
    STATUS_TRIVIAL: "trivial",
    STATUS_NOT_EVALUABLE: "not evaluable",
}


@njit(cache=True, error_model="numpy")
def grasp_error_kernel(points, normals, directions, center, alpha, beta, f_min, length_scale):
    """Compiled grasp error (eq. 4 minimised over f), for calls from other numba code too.

    points, normals, directions: float64 (M, 3), C-contiguous; center: float64 (3,); alpha,
    beta, f_min, length_scale: floats. No validation (the Python `grasp_error` does it).
    Returns (value, force, torque, slip, forces, status, iterations, gap): E_min, its three
    terms (value = force + torque + slip), the minimising magnitudes (M,), the solver status
    code (STATUS_*), its iteration count and duality-gap certificate in units of E.
    For M < 2: (inf, nan, nan, nan, all-nan forces, STATUS_NOT_EVALUABLE, 0, nan).
    """
    M = points.shape[0]
    forces = np.empty(M)
    if M < 2:
        for i in range(M):
            forces[i] = np.nan
        return np.inf, np.nan, np.nan, np.nan, forces, STATUS_NOT_EVALUABLE, 0, np.nan

    wt = (1.0 - alpha) / length_scale
    A = np.empty((3, M))
    B = np.empty((3, M))
    slip_sum = 0.0
    active = np.zeros(M, dtype=np.bool_)
    for i in range(M):
        dn = (
            directions[i, 0] * normals[i, 0]
            + directions[i, 1] * normals[i, 1]
            + directions[i, 2] * normals[i, 2]
        )
        # eq. 3/4 slip term: angle between force direction and normal
        slip_sum += math.acos(min(1.0, max(-1.0, dn)))
        rx = points[i, 0] - center[0]
        ry = points[i, 1] - center[1]
        rz = points[i, 2] - center[2]
        # eq. 1 column (d.N) N and eq. 2 column (d.N) (P - P_c) x N
        A[0, i] = dn * normals[i, 0]
        A[1, i] = dn * normals[i, 1]
        A[2, i] = dn * normals[i, 2]
        B[0, i] = dn * (ry * normals[i, 2] - rz * normals[i, 1])
        B[1, i] = dn * (rz * normals[i, 0] - rx * normals[i, 2])
        B[2, i] = dn * (rx * normals[i, 1] - ry * normals[i, 0])
        active[i] = abs(dn) > TANGENT_TOL
    force, torque, forces, status, iterations, gap = minimise_force_torque(
        A, B, active, alpha, wt, f_min
    )
    slip = beta * slip_sum
    value = force + torque + slip
    return value, force, torque, slip, forces, status, iterations, gap


@njit(cache=True, error_model="numpy")
def minimise_force_torque(A, B, active, wf, wt, f_min):
    """min over f_i >= f_min of wf |A f| + wt |B f| (A, B: (3, M) force and torque maps; a
    contact not `active` carries no force and keeps f_min): (wf |A f|, wt |B f|, f, status,
    iterations, duality-gap certificate in units of the cost), by the exact SOCP solve."""
    M = A.shape[1]
    forces = np.empty(M)
    amax = 0.0
    bmax = 0.0
    m = M - M  # an int64, not Literal[int](0), which would compile the solver twice
    for i in range(M):
        if active[i]:
            m += 1
            for r in range(3):
                va = abs(wf * A[r, i])
                vb = abs(wt * B[r, i])
                if va > amax:
                    amax = va
                if vb > bmax:
                    bmax = vb
    use_f = amax > 0.0 and amax > CONE_DROP_TOL * bmax
    use_t = bmax > 0.0 and bmax > CONE_DROP_TOL * amax
    nc = (1 if use_f else 0) + (1 if use_t else 0)
    C = np.empty((nc, 3, m))
    j = 0
    for i in range(M):
        if active[i]:
            k = 0
            if use_f:
                for r in range(3):
                    C[k, r, j] = wf * A[r, i]
                k += 1
            if use_t:
                for r in range(3):
                    C[k, r, j] = wt * B[r, i]
            j += 1
    u = np.empty(m)
    status, iterations, gap = solve_grasp_socp(C, m, nc, u)

    # forces: f = f_min * u (the cost is homogeneous of degree one in f). Clip to the bound so
    # the returned forces are feasible, and divide by the smallest active u: for a homogeneous
    # cost u / min(u) is feasible and never worse (a balanced grasp gets f_min on its weakest
    # contact instead of an arbitrary multiple). Every term is then evaluated at these forces.
    umin = np.inf
    for j in range(m):
        u[j] = max(u[j], 1.0)
        if u[j] < umin:
            umin = u[j]
    if not umin > 1.0:
        umin = 1.0
    j = 0
    for i in range(M):
        if active[i]:
            forces[i] = f_min * (u[j] / umin)
            j += 1
        else:
            forces[i] = f_min
    fx = 0.0
    fy = 0.0
    fz = 0.0
    tx = 0.0
    ty = 0.0
    tz = 0.0
    for i in range(M):
        f = forces[i]
        fx += f * A[0, i]
        fy += f * A[1, i]
        fz += f * A[2, i]
        tx += f * B[0, i]
        ty += f * B[1, i]
        tz += f * B[2, i]
    force = wf * math.sqrt(fx * fx + fy * fy + fz * fz)
    torque = wt * math.sqrt(tx * tx + ty * ty + tz * tz)
    return force, torque, forces, status, iterations, gap * f_min


@njit(cache=True, error_model="numpy")
def simulator_cost_kernel(points, normals, directions, virtual, center, slip_cost, f_min):
    """The original simulator's grasp cost (`ContactList.newton` / `costNewton`, switch
    costModel = simulator), minimised exactly over f_i >= f_min:

        E = ((2 - TORW) |F| + TORW |T|) / M + slipCost x slip,   TORW = 1
        F = sum_i f_i (d_i . N_i) N_i (touching contacts)  + sum_v f_v d_v (virtual ones)
        T = sum_i (f_i d_i) x (P_i - P_c) / 100            (touching contacts only)
        slip = max_i |F_par| / |F_normal| = tan(angle(d_i, N_i)) where above 1, else 0

    M counts the virtual contacts (the palm); slip does not depend on f. Same results as
    grasp_error_kernel: (value, force term, torque term, slip term, forces, status, iterations,
    gap)."""
    M = points.shape[0]
    if M < 2:
        forces = np.empty(M)
        for i in range(M):
            forces[i] = np.nan
        return np.inf, np.nan, np.nan, np.nan, forces, STATUS_NOT_EVALUABLE, 0, np.nan
    A = np.empty((3, M))
    B = np.empty((3, M))
    active = np.ones(M, dtype=np.bool_)
    max_slip = -1.0
    for i in range(M):
        d0, d1, d2 = directions[i, 0], directions[i, 1], directions[i, 2]
        if virtual[i]:
            A[0, i], A[1, i], A[2, i] = d0, d1, d2
            B[0, i] = B[1, i] = B[2, i] = 0.0
            continue
        n0, n1, n2 = normals[i, 0], normals[i, 1], normals[i, 2]
        dn = d0 * n0 + d1 * n1 + d2 * n2
        A[0, i], A[1, i], A[2, i] = dn * n0, dn * n1, dn * n2
        rx = points[i, 0] - center[0]
        ry = points[i, 1] - center[1]
        rz = points[i, 2] - center[2]
        B[0, i] = d1 * rz - d2 * ry
        B[1, i] = d2 * rx - d0 * rz
        B[2, i] = d0 * ry - d1 * rx
        if dn == 0.0:
            max_slip = 1000.0
        else:
            max_slip = max(max_slip, math.sqrt(max(0.0, 1.0 - dn * dn)) / abs(dn))
    slip = slip_cost * max_slip if max_slip > 1.0 else 0.0
    force, torque, forces, status, iterations, gap = minimise_force_torque(
        A, B, active, 1.0 / M, 1.0 / (100.0 * M), f_min
    )
    return force + torque + slip, force, torque, slip, forces, status, iterations, gap


@njit(cache=True)
def check_arrays(points, normals, directions, center, unit_tol):
    """(code, row, value): code 0 ok; 1-4 a non-finite entry in points/normals/directions/
    center (row = its row); 5-6 a normal/direction that is not a unit vector (value = its
    length)."""
    M = points.shape[0]
    for i in range(M):
        for r in range(3):
            if not math.isfinite(points[i, r]):
                return 1, i, points[i, r]
            if not math.isfinite(normals[i, r]):
                return 2, i, normals[i, r]
            if not math.isfinite(directions[i, r]):
                return 3, i, directions[i, r]
    for r in range(3):
        if not math.isfinite(center[r]):
            return 4, r, center[r]
    for i in range(M):
        ln = math.sqrt(normals[i, 0] ** 2 + normals[i, 1] ** 2 + normals[i, 2] ** 2)
        if abs(ln - 1.0) > unit_tol:
            return 5, i, ln
        ld = math.sqrt(directions[i, 0] ** 2 + directions[i, 1] ** 2 + directions[i, 2] ** 2)
        if abs(ld - 1.0) > unit_tol:
            return 6, i, ld
    return 0, 0, 0.0
