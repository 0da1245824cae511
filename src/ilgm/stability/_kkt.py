"""The Newton step's linear systems of the grasp error's interior-point method (``_socp``):
the scaled constraint rows, the normal equations solved by Cholesky while mu is large, and
the augmented (KKT) system by LU near the end, where the normal equations lose the small
directions of nearly planar grasps. Compiled (numba); see ``_socp`` for the cache across
files."""

from __future__ import annotations

import math

from numba import njit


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
