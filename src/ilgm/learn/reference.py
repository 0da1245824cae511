"""Plain numpy implementation of the learner's hot path: the readable reference.

It is the test oracle for the compiled kernels in :mod:`ilgm.learn.kernels`, which implement
the same functions with the same signatures. Random numbers are drawn by the caller and passed
in (``u``), two per layer: a coin against alpha and a draw that picks the unit, so both
implementations consume the Generator identically.
"""

from __future__ import annotations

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


def normalise(net: np.ndarray) -> np.ndarray:
    """[net]^+ / sum([net]^+) (eqs. 6-7, 10-11); uniform when the rectified net is all 0.

    Linear, not softmax (DESIGN "Facts from the original simulator").
    """
    p = np.maximum(net, 0.0)
    s = p.sum()
    if s > 0.0:
        return p / s
    return np.full(p.shape, 1.0 / p.size)


def softmax(net: np.ndarray, temperature: float) -> np.ndarray:
    """exp(net / T) / sum (footnote 1's softmax approximation to Step 1; switch
    layerActivation). The largest net input is subtracted first, which changes no ratio and
    keeps the exponentials in range; equal net inputs give the uniform distribution, as eq. 7
    does."""
    e = np.exp((net - net.max()) / temperature)
    return e / e.sum()


def activate(net: np.ndarray, temperature: float) -> np.ndarray:
    """A layer's probabilities from its net input: eq. 7 (``normalise``) when ``temperature``
    is 0, else the softmax at that temperature (switch layerActivation)."""
    if temperature > 0.0:
        return softmax(net, temperature)
    return normalise(net)


def pick(p: np.ndarray, alpha: float, u_coin: float, u_pick: float) -> tuple[int, bool]:
    """Step 2 / Step 6 (eqs. 8, 13). Returns (unit, explored).

    ``u_coin < alpha``: uniform pick (explore); alpha = 1 always explores, alpha = 0 never.
    Otherwise inverse-CDF sampling of p with ``u_pick``; searching with side="right"
    never lands on a zero-probability unit.
    """
    n = p.size
    if u_coin < alpha:
        return min(int(u_pick * n), n - 1), True
    c = np.cumsum(p)
    i = int(c.searchsorted(u_pick * c[-1], side="right"))
    return min(i, n - 1), False


def reach(
    W_AV: np.ndarray,
    W_AH: np.ndarray,
    a: np.ndarray,
    alpha_v: float,
    alpha_h: float,
    u: np.ndarray,
    t_v: float,
    t_h: float,
) -> tuple[int, bool, float, int, bool, float]:
    """Steps 1-2: (v*, explored, P(v*), h*, explored, P(h*)); ``u``: 4 uniforms; ``t_v``,
    ``t_h``: the layers' softmax temperatures (0: eq. 7)."""
    p_v = activate(W_AV @ a, t_v)  # eqs. 6-7
    p_h = activate(W_AH @ a, t_h)
    v, v_expl = pick(p_v, alpha_v, u[0], u[1])  # eq. 8
    h, h_expl = pick(p_h, alpha_h, u[2], u[3])
    return v, v_expl, float(p_v[v]), h, h_expl, float(p_h[h])


def wrist_probability(
    W_VR: np.ndarray,
    W_HR: np.ndarray,
    W_AR: np.ndarray,
    v_code: np.ndarray,
    h_code: np.ndarray,
    a: np.ndarray,
    t_r: float,
) -> np.ndarray:
    """Steps 4-5 (eqs. 10-12): normalised product of the three normalised R inputs. With a
    softmax (``t_r`` > 0) each input is a softmax (eqs. 10-11) and eq. 12's product of the
    three is the softmax of their summed net inputs."""
    r_v = activate(W_VR @ v_code, t_r)
    r_h = activate(W_HR @ h_code, t_r)
    r_a = activate(W_AR @ a, t_r)
    return normalise(r_v * r_h * r_a)


def rotation(
    W_VR: np.ndarray,
    W_HR: np.ndarray,
    W_AR: np.ndarray,
    v_code: np.ndarray,
    h_code: np.ndarray,
    a: np.ndarray,
    alpha: float,
    u: np.ndarray,
    t_r: float,
) -> tuple[int, bool, float]:
    """Steps 4-6: (r*, explored, P(r*)); ``u``: 2 uniforms; ``t_r``: as wrist_probability."""
    p_r = wrist_probability(W_VR, W_HR, W_AR, v_code, h_code, a, t_r)
    r, r_expl = pick(p_r, alpha, u[0], u[1])  # eq. 13
    return r, r_expl, float(p_r[r])


def learn_reach(
    W_AV: np.ndarray,
    W_AH: np.ndarray,
    a: np.ndarray,
    v_code: np.ndarray,
    h_code: np.ndarray,
    k_av: float,
    k_ah: float,
) -> None:
    """Eq. 16, in place: W_AV += k_av V A^T, W_AH += k_ah H A^T (k = eta rs)."""
    W_AV += np.multiply.outer(k_av * v_code, a)
    W_AH += np.multiply.outer(k_ah * h_code, a)


def learn_rotation(
    W_VR: np.ndarray,
    W_HR: np.ndarray,
    W_AR: np.ndarray,
    a: np.ndarray,
    v_code: np.ndarray,
    h_code: np.ndarray,
    r_code: np.ndarray,
    k_vr: float,
    k_hr: float,
    k_ar: float,
) -> None:
    """Eq. 16 and D3, in place: W_VR += k R V^T, W_HR += k R H^T, W_AR += k R A^T."""
    W_VR += np.multiply.outer(k_vr * r_code, v_code)
    W_HR += np.multiply.outer(k_hr * r_code, h_code)
    W_AR += np.multiply.outer(k_ar * r_code, a)
