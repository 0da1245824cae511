"""The cones of the grasp error's program (``_socp``): products with G and its transpose, the
Nesterov-Todd scaling of the nonnegative orthant and the second-order cones Q^4, their Jordan
algebra, and the longest step that stays inside them. Compiled (numba); see ``_socp`` for the
cache across files."""

from __future__ import annotations

import math

import numpy as np
from numba import njit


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
