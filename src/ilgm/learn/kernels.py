"""Compiled (numba) kernels of the learner's hot path.

Same functions and signatures as :mod:`ilgm.learn.reference` (the readable oracle they are
tested against); see there for the equations. Compiled once and cached on disk. No fastmath
and no threads, so a run is bit-for-bit repeatable for a given Generator state. The loops
assume column-major (Fortran-order) weight matrices, as the learner stores them; other
layouts work, slower.
"""

from __future__ import annotations

import numba
import numpy as np

__all__ = [
    "activate",
    "learn_reach",
    "learn_rotation",
    "normalise",
    "pick",
    "reach",
    "rotation",
    "softmax",
    "wrist_probability",
]

_jit = numba.njit(cache=True, nogil=True)


@_jit
def _matvec(W, x):
    # W @ x, summing over j in order. The learner stores W column-major, so the inner loop
    # runs down a contiguous column and vectorises across i without reassociating any sum.
    n, m = W.shape
    out = np.zeros(n)
    for j in range(m):
        xj = x[j]
        for i in range(n):
            out[i] += W[i, j] * xj
    return out


@_jit
def _normalise_inplace(p):
    # [p]^+ / sum (eqs. 7, 11, 12); uniform when all zero.
    n = p.size
    s = 0.0
    for i in range(n):
        if p[i] > 0.0:
            s += p[i]
        else:
            p[i] = 0.0
    if s > 0.0:
        for i in range(n):
            p[i] /= s
    else:
        for i in range(n):
            p[i] = 1.0 / n
    return p


@_jit
def normalise(net):
    return _normalise_inplace(net.copy())


@_jit
def softmax(net, temperature):
    # exp((net - max) / T) / sum (footnote 1; switch layerActivation).
    m = net.max()
    e = np.exp((net - m) / temperature)
    return e / e.sum()


@_jit
def _activate_inplace(net, temperature):
    # eq. 7 at temperature 0 (the same arithmetic as before the switch), else the softmax.
    if temperature > 0.0:
        return softmax(net, temperature)
    return _normalise_inplace(net)


@_jit
def activate(net, temperature):
    return _activate_inplace(net.copy(), temperature)


@_jit
def pick(p, alpha, u_coin, u_pick):
    n = p.size
    if u_coin < alpha:
        return min(int(u_pick * n), n - 1), True
    # Inverse CDF; the first unit whose cumulative sum exceeds x (searchsorted "right").
    total = 0.0
    for i in range(n):
        total += p[i]
    x = u_pick * total
    c = 0.0
    for i in range(n):
        c += p[i]
        if c > x:
            return i, False
    return n - 1, False


@_jit
def reach(W_AV, W_AH, a, alpha_v, alpha_h, u, t_v, t_h):
    p_v = _activate_inplace(_matvec(W_AV, a), t_v)
    p_h = _activate_inplace(_matvec(W_AH, a), t_h)
    v, v_expl = pick(p_v, alpha_v, u[0], u[1])
    h, h_expl = pick(p_h, alpha_h, u[2], u[3])
    return v, v_expl, p_v[v], h, h_expl, p_h[h]


@_jit
def wrist_probability(W_VR, W_HR, W_AR, v_code, h_code, a, t_r):
    r_v = _activate_inplace(_matvec(W_VR, v_code), t_r)
    r_h = _activate_inplace(_matvec(W_HR, h_code), t_r)
    r_a = _activate_inplace(_matvec(W_AR, a), t_r)
    return _normalise_inplace(r_v * r_h * r_a)


@_jit
def rotation(W_VR, W_HR, W_AR, v_code, h_code, a, alpha, u, t_r):
    p_r = wrist_probability(W_VR, W_HR, W_AR, v_code, h_code, a, t_r)
    r, r_expl = pick(p_r, alpha, u[0], u[1])
    return r, r_expl, p_r[r]


@_jit
def _outer_add(W, k, x, y):
    # W += (k x) y^T in place, rounding as the numpy reference; column by column (W is
    # column-major).
    kx = k * x
    for j in range(y.size):
        yj = y[j]
        for i in range(x.size):
            W[i, j] += kx[i] * yj


@_jit
def learn_reach(W_AV, W_AH, a, v_code, h_code, k_av, k_ah):
    _outer_add(W_AV, k_av, v_code, a)
    _outer_add(W_AH, k_ah, h_code, a)


@_jit
def learn_rotation(W_VR, W_HR, W_AR, a, v_code, h_code, r_code, k_vr, k_hr, k_ar):
    _outer_add(W_VR, k_vr, r_code, v_code)
    _outer_add(W_HR, k_hr, r_code, h_code)
    _outer_add(W_AR, k_ar, r_code, a)
