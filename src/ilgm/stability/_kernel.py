"""Compiled kernels of the movement-evaluation module: the grasp error of paper eq. 4.

Everything compiled lives in this one file on purpose: numba's on-disk cache (cache=True)
is invalidated only by edits to the file that defines a function, not by edits to the
functions it calls in other files.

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
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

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
def _g_mul(C, m, nc, x, out):
    """out = G x, with G x = -(u, (t_0, C_0 u), (t_1, C_1 u))."""
    for i in range(m):
        out[i] = -x[i]
    for k in range(nc):
        o = m + 4 * k
        out[o] = -x[m + k]
        for r in range(3):
            v = 0.0
            for j in range(m):
                v += C[k, r, j] * x[j]
            out[o + 1 + r] = -v


@njit(cache=True, error_model="numpy")
def _gt_mul(C, m, nc, z, out):
    """out = G' z."""
    for j in range(m):
        v = -z[j]
        for k in range(nc):
            o = m + 4 * k
            for r in range(3):
                v -= C[k, r, j] * z[o + 1 + r]
        out[j] = v
    for k in range(nc):
        out[m + k] = -z[m + 4 * k]


@njit(cache=True, error_model="numpy")
def _dot(a, b, n):
    v = 0.0
    for i in range(n):
        v += a[i] * b[i]
    return v


@njit(cache=True, error_model="numpy")
def _norm(a, n):
    return math.sqrt(_dot(a, a, n))


@njit(cache=True, error_model="numpy")
def _soc_det_sqrt(x, o):
    """sqrt(x0^2 - |x1|^2) for the 4-block at offset o, factored for accuracy near the edge."""
    n1 = math.sqrt(x[o + 1] * x[o + 1] + x[o + 2] * x[o + 2] + x[o + 3] * x[o + 3])
    d = (x[o] - n1) * (x[o] + n1)
    if d <= 0.0:
        return 0.0
    return math.sqrt(d)


@njit(cache=True, error_model="numpy")
def _nt_scaling(s, z, m, nc, wl, W, Winv, lam):
    """Nesterov-Todd scaling W (W z = W^-1 s = lam) for each cone block.

    Linear block: W = diag(sqrt(s/z)). Second-order cone (CVXOPT's formulas):
    W = eta * [[w0, w1'], [w1, I + w1 w1' / (1 + w0)]], with w the normalised mean of s/|s|_J
    and J z/|z|_J. Returns False when an iterate has left the cone's interior.
    """
    for i in range(m):
        if not (s[i] > 0.0 and z[i] > 0.0):
            return False
        wl[i] = math.sqrt(s[i] / z[i])
        lam[i] = math.sqrt(s[i] * z[i])
    for k in range(nc):
        o = m + 4 * k
        sr = _soc_det_sqrt(s, o)
        zr = _soc_det_sqrt(z, o)
        if not (sr > 0.0 and zr > 0.0 and s[o] > 0.0 and z[o] > 0.0):
            return False
        eta = math.sqrt(sr / zr)
        # normalised s and z, and gamma = sqrt((1 + sbar'zbar) / 2)
        sz = 0.0
        for r in range(4):
            sz += (s[o + r] / sr) * (z[o + r] / zr)
        gam = math.sqrt(0.5 * (1.0 + sz))
        w = np.empty(4)
        w[0] = (s[o] / sr + z[o] / zr) / (2.0 * gam)
        for r in range(1, 4):
            w[r] = (s[o + r] / sr - z[o + r] / zr) / (2.0 * gam)
        a = 1.0 / (1.0 + w[0])
        # W = eta * Wbar, Winv = (1/eta) * J Wbar J
        W[k, 0, 0] = eta * w[0]
        Winv[k, 0, 0] = w[0] / eta
        for r in range(1, 4):
            W[k, 0, r] = eta * w[r]
            W[k, r, 0] = eta * w[r]
            Winv[k, 0, r] = -w[r] / eta
            Winv[k, r, 0] = -w[r] / eta
            for q in range(1, 4):
                e = a * w[r] * w[q]
                if r == q:
                    e += 1.0
                W[k, r, q] = eta * e
                Winv[k, r, q] = e / eta
        for r in range(4):
            v = 0.0
            for q in range(4):
                v += W[k, r, q] * z[o + q]
            lam[o + r] = v
    return True


@njit(cache=True, error_model="numpy")
def _w_mul(m, nc, wl, W, v, out):
    """out = W v (W is symmetric, so also W' v)."""
    for i in range(m):
        out[i] = v[i] * wl[i]
    _w_cones(m, nc, W, v, out)


@njit(cache=True, error_model="numpy")
def _winv_mul(m, nc, wl, Winv, v, out):
    """out = W^-1 v."""
    for i in range(m):
        out[i] = v[i] / wl[i]
    _w_cones(m, nc, Winv, v, out)


@njit(cache=True, error_model="numpy")
def _w_cones(m, nc, W, v, out):
    for k in range(nc):
        o = m + 4 * k
        for r in range(4):
            acc = 0.0
            for q in range(4):
                acc += W[k, r, q] * v[o + q]
            out[o + r] = acc


@njit(cache=True, error_model="numpy")
def _jordan_prod(a, b, m, nc, out):
    for i in range(m):
        out[i] = a[i] * b[i]
    for k in range(nc):
        o = m + 4 * k
        out[o] = a[o] * b[o] + a[o + 1] * b[o + 1] + a[o + 2] * b[o + 2] + a[o + 3] * b[o + 3]
        for r in range(1, 4):
            out[o + r] = a[o] * b[o + r] + b[o] * a[o + r]


@njit(cache=True, error_model="numpy")
def _jordan_div(lam, d, m, nc, out):
    """out solves lam o out = d."""
    for i in range(m):
        out[i] = d[i] / lam[i]
    for k in range(nc):
        o = m + 4 * k
        l0 = lam[o]
        l1d1 = lam[o + 1] * d[o + 1] + lam[o + 2] * d[o + 2] + lam[o + 3] * d[o + 3]
        det = _soc_det_sqrt(lam, o)
        det = det * det
        w0 = (l0 * d[o] - l1d1) / det
        out[o] = w0
        for r in range(1, 4):
            out[o + r] = (d[o + r] - w0 * lam[o + r]) / l0


@njit(cache=True, error_model="numpy")
def _soc_max_step(x, d, o):
    """Largest a >= 0 with x + a d in the second-order cone block at o (inf if unbounded)."""
    aq = d[o] * d[o] - (d[o + 1] * d[o + 1] + d[o + 2] * d[o + 2] + d[o + 3] * d[o + 3])
    bq = x[o] * d[o] - (x[o + 1] * d[o + 1] + x[o + 2] * d[o + 2] + x[o + 3] * d[o + 3])
    n1 = math.sqrt(x[o + 1] * x[o + 1] + x[o + 2] * x[o + 2] + x[o + 3] * x[o + 3])
    cq = (x[o] - n1) * (x[o] + n1)
    if cq <= 0.0:
        return 0.0
    best = np.inf
    # g(a) = aq a^2 + 2 bq a + cq; smallest positive root is where the ray leaves the cone
    if aq == 0.0:
        if bq < 0.0:
            best = -cq / (2.0 * bq)
    else:
        disc = bq * bq - aq * cq
        if disc >= 0.0:
            sq = math.sqrt(disc)
            q = -(bq + sq) if bq >= 0.0 else -(bq - sq)
            if q != 0.0:
                r1 = q / aq
                r2 = cq / q
                if r1 > 0.0 and r1 < best:
                    best = r1
                if r2 > 0.0 and r2 < best:
                    best = r2
    # the linear condition x0 + a d0 >= 0 (only binding through the apex)
    if d[o] < 0.0:
        a0 = -x[o] / d[o]
        if a0 < best:
            best = a0
    return best


@njit(cache=True, error_model="numpy")
def _max_step(s, ds, z, dz, tau, dtau, kap, dkap, m, nc):
    a = np.inf
    for i in range(m):
        if ds[i] < 0.0:
            v = -s[i] / ds[i]
            if v < a:
                a = v
        if dz[i] < 0.0:
            v = -z[i] / dz[i]
            if v < a:
                a = v
    for k in range(nc):
        o = m + 4 * k
        v = _soc_max_step(s, ds, o)
        if v < a:
            a = v
        v = _soc_max_step(z, dz, o)
        if v < a:
            a = v
    if dtau < 0.0:
        v = -tau / dtau
        if v < a:
            a = v
    if dkap < 0.0:
        v = -kap / dkap
        if v < a:
            a = v
    return a


@njit(cache=True, error_model="numpy")
def _scaled_g(C, m, nc, Winv, Gc):
    """Cone rows of G-hat = W^-1 G (4 nc x n); the linear rows are -diag(1/wl), kept implicit.

    Working with W^-1 G rather than forming W^-2 keeps the ill-conditioning of the scaling
    (condition number ~ 1/mu near a non-apex boundary point of a cone) out of the products.
    """
    n = m + nc
    for k in range(nc):
        o = 4 * k
        for r in range(4):
            for j in range(n):
                Gc[o + r, j] = 0.0
            # G's block rows are -(e_tk) and -(C_k on u)
            Gc[o + r, m + k] = -Winv[k, r, 0]
            for j in range(m):
                Gc[o + r, j] = -(
                    Winv[k, r, 1] * C[k, 0, j]
                    + Winv[k, r, 2] * C[k, 1, j]
                    + Winv[k, r, 3] * C[k, 2, j]
                )


@njit(cache=True, error_model="numpy")
def _form_kkt(Gc, m, nc, wl, K):
    """Reduced KKT matrix [[D, Gc'], [Gc, -I]] (size n + 4 nc) with D = diag(1/wl^2, 0).

    The linear rows of G-hat are diagonal and eliminated exactly; the cone rows stay in the
    augmented (unsquared) form. Forming the normal equations G-hat' G-hat instead squares
    the scaling's condition number (~1/mu^2) and, on nearly rank-deficient force/torque
    maps (planar grasps), stalls the dual residual well above the certificate's tolerance.
    """
    n = m + nc
    N = n + 4 * nc
    for i in range(N):
        for j in range(N):
            K[i, j] = 0.0
    for j in range(m):
        K[j, j] = 1.0 / (wl[j] * wl[j])
    for r in range(4 * nc):
        K[n + r, n + r] = -1.0
        for j in range(n):
            g = Gc[r, j]
            K[n + r, j] = g
            K[j, n + r] = g


@njit(cache=True, error_model="numpy")
def _cholesky(H, n, L):
    """Lower Cholesky factor of the SPD n x n matrix H into L; False if a pivot fails."""
    for j in range(n):
        d = H[j, j]
        for k in range(j):
            d -= L[j, k] * L[j, k]
        if not d > 0.0:
            return False
        d = math.sqrt(d)
        L[j, j] = d
        inv = 1.0 / d
        for i in range(j + 1, n):
            v = H[i, j]
            for k in range(j):
                v -= L[i, k] * L[j, k]
            L[i, j] = v * inv
    return True


@njit(cache=True, error_model="numpy")
def _chol_solve(L, n, b):
    """Solve L L' x = b in place."""
    for i in range(n):
        v = b[i]
        for k in range(i):
            v -= L[i, k] * b[k]
        b[i] = v / L[i, i]
    for i in range(n - 1, -1, -1):
        v = b[i]
        for k in range(i + 1, n):
            v -= L[k, i] * b[k]
        b[i] = v / L[i, i]


@njit(cache=True, error_model="numpy")
def _form_normal(Gc, m, nc, wl, H):
    """Normal-equations matrix H = D + Gc' Gc (n x n), D = diag(1/wl^2, 0)."""
    n = m + nc
    R = 4 * nc
    for i in range(n):
        for j in range(i + 1):
            acc = 0.0
            for r in range(R):
                acc += Gc[r, i] * Gc[r, j]
            H[i, j] = acc
            H[j, i] = acc
    for j in range(m):
        H[j, j] += 1.0 / (wl[j] * wl[j])


@njit(cache=True, error_model="numpy")
def _lu_factor(K, N, piv):
    """In-place LU factorisation with partial pivoting; False if singular."""
    for k in range(N):
        p = k
        vmax = abs(K[k, k])
        for i in range(k + 1, N):
            v = abs(K[i, k])
            if v > vmax:
                vmax = v
                p = i
        piv[k] = p
        if not vmax > 0.0:
            return False
        if p != k:
            for j in range(N):
                tmp = K[k, j]
                K[k, j] = K[p, j]
                K[p, j] = tmp
        inv = 1.0 / K[k, k]
        for i in range(k + 1, N):
            f = K[i, k] * inv
            K[i, k] = f
            if f != 0.0:
                for j in range(k + 1, N):
                    K[i, j] -= f * K[k, j]
    return True


@njit(cache=True, error_model="numpy")
def _lu_solve(LU, piv, N, b):
    """Solve in place: b := K^-1 b."""
    for k in range(N):
        p = piv[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for i in range(N):
        v = b[i]
        for k in range(i):
            v -= LU[i, k] * b[k]
        b[i] = v
    for i in range(N - 1, -1, -1):
        v = b[i]
        for k in range(i + 1, N):
            v -= LU[i, k] * b[k]
        b[i] = v / LU[i, i]


@njit(cache=True, error_model="numpy")
def _kkt_solve(Gc, m, nc, wl, use_lu, LU, piv, L, r1, r2s, dx, dzs, b, sol):
    """Solve the scaled KKT system [[0, G-hat'], [G-hat, -I]] [dx; W dz] = [r1; W^-1 r2].

    r2s is the scaled right-hand side W^-1 r2 and dzs receives W dz. The diagonal linear
    rows are eliminated (dzs_lin = -dx_u / wl - r2s_lin); the reduced system
    [[D, Gc'], [Gc, -I]] [dx; dzs_cone] = b is solved either with its LU factors (use_lu; an
    extra step of iterative refinement changed nothing measurable), or, while the scaling is
    still well conditioned, through the normal equations (D + Gc' Gc) dx = b_1 + Gc' b_2
    (Cholesky factor L), which is about three times cheaper.
    """
    n = m + nc
    N = n + 4 * nc
    for j in range(n):
        b[j] = r1[j]
    for j in range(m):
        b[j] -= r2s[j] / wl[j]
    for r in range(4 * nc):
        b[n + r] = r2s[m + r]
    if use_lu:
        for i in range(N):
            sol[i] = b[i]
        _lu_solve(LU, piv, N, sol)
    else:
        for j in range(n):
            sol[j] = b[j]
        for r in range(4 * nc):
            br = b[n + r]
            for j in range(n):
                sol[j] += Gc[r, j] * br
        _chol_solve(L, n, sol)
        for r in range(4 * nc):
            v = -b[n + r]
            for j in range(n):
                v += Gc[r, j] * sol[j]
            sol[n + r] = v
    for j in range(n):
        dx[j] = sol[j]
    for j in range(m):
        dzs[j] = -sol[j] / wl[j] - r2s[j]
    for r in range(4 * nc):
        dzs[m + r] = sol[n + r]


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
