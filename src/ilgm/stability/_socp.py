"""The cone program of the grasp error (eq. 4), solved by a compiled interior-point method.

The cone program. With u = f / f_min (eq. 4 is positively homogeneous in f, so the minimum
for f >= f_min is f_min times the minimum for u >= 1):

    minimise   t_1 + ... + t_nc
    subject to ||C_k u|| <= t_k   (k < nc, each C_k a 3 x m matrix)
               u_i >= 1           (i < m)

C_0 = alpha * A and C_1 = ((1 - alpha) / length_scale) * B, with A's columns (d_i.N_i) N_i
(net force, eq. 1) and B's columns (d_i.N_i) (P_i - P_c) x N_i (net torque, eq. 2).

In the conic form  min c'x  s.t.  G x + s = h,  s in K  (x = (u, t); K = R_+^m x Q^4 x Q^4) it
is solved by a primal-dual interior-point method on the homogeneous self-dual embedding, with
Nesterov-Todd scaling and Mehrotra's predictor-corrector (the algorithm of ECOS, Domahidi et
al. 2013, and CVXOPT's conelp). The embedding matters here: every stable grasp (E_min = 0
without slip) has an unbounded set of optimal forces (any multiple of a balancing force set
balances too), the dual then has no interior point, and a plain feasible-start method drifts
to infinite forces; the embedding's tau absorbs that and its iterates stay bounded.

Exactness: the iteration stops on a duality-gap certificate (primal and dual residuals below
1e-8 relative, the gap s'z below 1e-8 absolute or 1e-9 relative to the objective), so the
primal value is within about the gap of the true minimum; the value is then evaluated
exactly at the returned (feasible) forces. The linear systems use the normal equations while
mu is large and an LU of the augmented system near the end, where the normal equations lose
the small directions of nearly planar grasps. All arithmetic is float64 and deterministic.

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

from ilgm.stability._cones import (
    _dot,
    _g_mul,
    _gt_mul,
    _jordan_div,
    _jordan_prod,
    _max_step,
    _norm,
    _nt_scaling,
    _w_mul,
    _winv_mul,
)
from ilgm.stability._kkt import (
    _cholesky,
    _form_kkt,
    _form_normal,
    _kkt_solve,
    _lu_factor,
    _scaled_g,
)

# Stopping tolerances (scaled problem, f_min = 1). The grasp error must be right to 1e-6
# absolute; these leave two orders of magnitude for E up to ~1000.
_FEAS_TOL = 1e-8
_GAP_ABS = 1e-8
_GAP_REL = 1e-9
_MAX_ITER = 60
# switch from the normal equations to the augmented LU when mu falls below this (x scale)
_LU_MU = 1e-7
# stop when the certificate has not halved for this many iterations (round-off floor reached)
_STALL_ITERS = 4
_STALL_CERT = 1e-8
_STEP_FRACTION = 0.99

# Status codes returned by the solver.
STATUS_OPTIMAL = 0
STATUS_INACCURATE = 1  # iteration limit or stall: best iterate returned, certificate looser
STATUS_TRIVIAL = 2  # nothing to minimise (no cone or no column): u = 1 is optimal


@njit(cache=True, error_model="numpy")
def solve_grasp_socp(C, m, nc, u_out):
    """Minimise sum_k ||C_k u|| over u >= 1 (C: (nc, 3, m)). Writes the minimiser to u_out.

    Returns (status, iterations, gap): gap bounds the primal minus the dual objective at the
    returned point (the duality-gap certificate), in the units of the objective.
    """
    if m == 0 or nc == 0:
        for i in range(m):
            u_out[i] = 1.0
        return STATUS_TRIVIAL, 0, 0.0
    n = m + nc
    mz = m + 4 * nc
    nu = m + nc  # degree of the cone (each second-order cone counts once)

    h = np.zeros(mz)
    for i in range(m):
        h[i] = -1.0
    c = np.zeros(n)
    for k in range(nc):
        c[m + k] = 1.0

    x = np.zeros(n)
    s = np.zeros(mz)
    z = np.zeros(mz)
    NK = n + 4 * nc
    K = np.empty((NK, NK))
    piv = np.empty(NK, dtype=np.int64)
    kb = np.empty(NK)
    ksol = np.empty(NK)
    H = np.empty((n, n))
    L = np.empty((n, n))
    # (not the literal False: numba would compile the callees once more for Literal[bool])
    use_lu = mz < 0
    Gc = np.zeros((4 * nc, n))
    wl = np.empty(m)
    W = np.empty((nc, 4, 4))
    Winv = np.empty((nc, 4, 4))
    lam = np.empty(mz)
    rx = np.empty(n)
    rz = np.empty(mz)
    hs = np.empty(mz)
    x1 = np.empty(n)
    z1 = np.empty(mz)
    x2 = np.empty(n)
    z2 = np.empty(mz)
    r1 = np.empty(n)
    r2 = np.empty(mz)
    dsa = np.empty(mz)
    dza = np.empty(mz)
    ds = np.empty(mz)
    dvec = np.empty(mz)
    ldiv = np.empty(mz)
    tz = np.empty(mz)
    e2 = np.empty(mz)
    best_x = np.empty(n)

    # ---- initial point (ECOS): least-squares primal and least-norm dual, shifted into K ----
    for i in range(m):
        wl[i] = 1.0
    for k in range(nc):
        for r in range(4):
            for q in range(4):
                Winv[k, r, q] = 1.0 if r == q else 0.0
    _scaled_g(C, m, nc, Winv, Gc)
    _form_normal(Gc, m, nc, wl, H)
    if not _cholesky(H, n, L):
        for i in range(m):
            u_out[i] = 1.0
        return STATUS_INACCURATE, 0, np.inf
    # primal: x = argmin |G x - h| (KKT with rhs (0, h)); s = h - G x = -residual
    for i in range(n):
        r1[i] = 0.0
    _kkt_solve(Gc, m, nc, wl, use_lu, K, piv, L, r1, h, x, s, kb, ksol)
    for i in range(mz):
        s[i] = -s[i]
    # dual: z = -G (G'G)^-1 c (KKT with rhs (-c, 0))
    for i in range(n):
        r1[i] = -c[i]
    for i in range(mz):
        r2[i] = 0.0
    _kkt_solve(Gc, m, nc, wl, use_lu, K, piv, L, r1, r2, x1, z, kb, ksol)
    for vec in (s, z):
        amin = np.inf
        for i in range(m):
            if vec[i] < amin:
                amin = vec[i]
        for k in range(nc):
            o = m + 4 * k
            e = vec[o] - math.sqrt(vec[o + 1] ** 2 + vec[o + 2] ** 2 + vec[o + 3] ** 2)
            if e < amin:
                amin = e
        shift = 0.0 if amin > 1e-8 else 1.0 - min(amin, 0.0)
        for i in range(m):
            vec[i] += shift
        for k in range(nc):
            vec[m + 4 * k] += shift
    tau = 1.0
    kap = 1.0

    hnorm = max(1.0, _norm(h, mz))
    cnorm = max(1.0, _norm(c, n))
    status = STATUS_INACCURATE
    it = 0
    best_gap = np.inf
    have_best = False
    last_gain = 0
    for it in range(_MAX_ITER):
        # ---- residuals of the embedding ----
        _gt_mul(C, m, nc, z, rx)
        for i in range(n):
            rx[i] += c[i] * tau
        _g_mul(C, m, nc, x, rz)
        for i in range(mz):
            rz[i] += s[i] - h[i] * tau
        cx = _dot(c, x, n)
        hz = _dot(h, z, mz)
        rt = kap + cx + hz
        sz = _dot(s, z, mz)
        mu = (sz + tau * kap) / (nu + 1)
        pcost = cx / tau
        dcost = -hz / tau
        pres = _norm(rz, mz) / tau / hnorm
        dres = _norm(rx, n) / tau / cnorm
        gap = sz / (tau * tau)
        scale = max(1.0, abs(pcost), abs(dcost))
        cert = max(gap, abs(pcost - dcost)) + (pres + dres) * scale
        if cert < best_gap:
            # keep the best certified iterate, in case the run stalls later
            if cert < 0.5 * best_gap:
                last_gain = it
            best_gap = cert
            have_best = True
            for i in range(n):
                best_x[i] = x[i] / tau
        if it - last_gain > _STALL_ITERS and best_gap < _STALL_CERT * scale:
            break
        if pres < _FEAS_TOL and dres < _FEAS_TOL and (gap < _GAP_ABS or gap < _GAP_REL * scale):
            status = STATUS_OPTIMAL
            break

        # ---- scaling and factorisation ----
        if not _nt_scaling(s, z, m, nc, wl, W, Winv, lam):
            break
        _scaled_g(C, m, nc, Winv, Gc)
        # normal equations while mu is large; the augmented LU once the scaling's condition
        # number (~ scale / mu) would make the squared system lose the small directions
        if not use_lu and mu < _LU_MU * scale:
            use_lu = True
        if not use_lu:
            _form_normal(Gc, m, nc, wl, H)
            if not _cholesky(H, n, L):
                use_lu = True
        if use_lu:
            _form_kkt(Gc, m, nc, wl, K)
            if not _lu_factor(K, NK, piv):
                break
        _winv_mul(m, nc, wl, Winv, h, hs)  # W^-1 h

        # ---- the tau-direction system: K [x1; z1] = [-c; h] (z1 scaled) ----
        for i in range(n):
            r1[i] = -c[i]
        _kkt_solve(Gc, m, nc, wl, use_lu, K, piv, L, r1, hs, x1, z1, kb, ksol)
        den = _dot(c, x1, n) + _dot(hs, z1, mz) - kap / tau

        # ---- affine (predictor) direction: sigma = 0, lam \ (lam o lam) = lam ----
        _winv_mul(m, nc, wl, Winv, rz, tz)
        for i in range(n):
            r1[i] = -rx[i]
        for i in range(mz):
            r2[i] = -tz[i] + lam[i]
        _kkt_solve(Gc, m, nc, wl, use_lu, K, piv, L, r1, r2, x2, z2, kb, ksol)
        dtau_a = (-rt - _dot(c, x2, n) - _dot(hs, z2, mz) + kap) / den
        for i in range(mz):
            dza[i] = z2[i] + dtau_a * z1[i]
            dsa[i] = -lam[i] - dza[i]  # scaled: W^-1 ds = -lam - W dz
        dkap_a = -kap - kap * dtau_a / tau
        a_aff = _max_step(lam, dsa, lam, dza, tau, dtau_a, kap, dkap_a, m, nc)
        if a_aff > 1.0:
            a_aff = 1.0
        sigma = (1.0 - a_aff) ** 3

        # ---- combined (corrector) direction ----
        _jordan_prod(lam, lam, m, nc, dvec)
        _jordan_prod(dsa, dza, m, nc, e2)
        for i in range(mz):
            dvec[i] += e2[i]
        for i in range(m):
            dvec[i] -= sigma * mu
        for k in range(nc):
            dvec[m + 4 * k] -= sigma * mu
        dkappa = tau * kap - sigma * mu + dtau_a * dkap_a
        _jordan_div(lam, dvec, m, nc, ldiv)  # lam \ d_s
        for i in range(n):
            r1[i] = -(1.0 - sigma) * rx[i]
        for i in range(mz):
            r2[i] = -(1.0 - sigma) * tz[i] + ldiv[i]
        _kkt_solve(Gc, m, nc, wl, use_lu, K, piv, L, r1, r2, x2, z2, kb, ksol)
        dtau = (-(1.0 - sigma) * rt - _dot(c, x2, n) - _dot(hs, z2, mz) + dkappa / tau) / den
        for i in range(n):
            x2[i] += dtau * x1[i]
        for i in range(mz):
            z2[i] += dtau * z1[i]
            ds[i] = -ldiv[i] - z2[i]  # scaled: W^-1 ds = -(lam \ d_s) - W dz
        dkap = (-dkappa - kap * dtau) / tau

        a = _max_step(lam, ds, lam, z2, tau, dtau, kap, dkap, m, nc)
        a = min(1.0, _STEP_FRACTION * a)
        if not a > 1e-14:
            break
        # back to unscaled variables: ds = W (scaled ds), dz = W^-1 (scaled dz)
        _w_mul(m, nc, wl, W, ds, e2)
        _winv_mul(m, nc, wl, Winv, z2, tz)
        for i in range(n):
            x[i] += a * x2[i]
        for i in range(mz):
            s[i] += a * e2[i]
            z[i] += a * tz[i]
        tau += a * dtau
        kap += a * dkap
        if not (tau > 0.0 and kap > 0.0):
            break

    if status == STATUS_OPTIMAL:
        for i in range(m):
            u_out[i] = x[i] / tau
        return status, it, max(gap, abs(pcost - dcost))
    if have_best:
        for i in range(m):
            u_out[i] = best_x[i]
    else:
        for i in range(m):
            u_out[i] = 1.0
    return status, it, best_gap
