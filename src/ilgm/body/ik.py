"""Jacobian-transpose inverse kinematics on the four arm joints (Appendix 2, eq. 20).

theta <- theta + eta J^T (p_desired - p). The rate eta is chosen at each step as the one that
minimises the linearised error along J^T e (Buss 2004), then the step is capped and the joints
are clamped to their limits, so the iteration respects the limits and never diverges. A solve
always returns an `IKResult` that says whether the target was reached and, if not, why.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from ilgm.body.arm_hand import (
    ARM_JOINTS,
    LOWER,
    SHOULDER,
    UPPER,
    arm_reach_length,
    check_posture,
    reach_target_point,
)
from ilgm.body.kinematics import _frames, arm_jacobian_column, point_of

REACH_TOLERANCE = 3.0  # units; the original simulator's success distance
MAX_JOINT_STEP = 0.06  # rad per step: caps the arm's speed, so a reach takes tens of steps


@nb.njit(cache=True)
def jt_step(q, rot, pos, t0, t1, t2, eff_joint, l0, l1, l2, max_step, q_new):
    """One Jacobian-transpose step (eq. 20) of the arm joints from posture q (its frames rot,
    pos current) toward the target t, for the effector point l fixed in joint eff_joint's
    frame. Writes the new posture into q_new; returns the error |t - p| before the step."""
    p0, p1, p2 = point_of(rot, pos, eff_joint, l0, l1, l2)
    e0, e1, e2 = t0 - p0, t1 - p1, t2 - p2
    err = np.sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    # The Jacobian J (eq. 18) by columns, g = J^T e and J g: written out for the four arm
    # joints (no arrays: this runs at every step of every reach).
    a0, a1, a2 = arm_jacobian_column(rot, pos, 0, p0, p1, p2)
    b0, b1, b2 = arm_jacobian_column(rot, pos, 1, p0, p1, p2)
    c0, c1, c2 = arm_jacobian_column(rot, pos, 2, p0, p1, p2)
    d0, d1, d2 = arm_jacobian_column(rot, pos, 3, p0, p1, p2)
    g0 = a0 * e0 + a1 * e1 + a2 * e2
    g1 = b0 * e0 + b1 * e1 + b2 * e2
    g2 = c0 * e0 + c1 * e1 + c2 * e2
    g3 = d0 * e0 + d1 * e1 + d2 * e2
    jg0 = a0 * g0 + b0 * g1 + c0 * g2 + d0 * g3
    jg1 = a1 * g0 + b1 * g1 + c1 * g2 + d1 * g3
    jg2 = a2 * g0 + b2 * g1 + c2 * g2 + d2 * g3
    for k in range(q.shape[0]):
        q_new[k] = q[k]
    den = jg0 * jg0 + jg1 * jg1 + jg2 * jg2
    if den <= 1e-300:
        return err
    # The rate that minimises the linearised error along J^T e (Buss 2004), then capped.
    eta = (e0 * jg0 + e1 * jg1 + e2 * jg2) / den
    g0, g1, g2, g3 = eta * g0, eta * g1, eta * g2, eta * g3
    biggest = max(abs(g0), abs(g1), abs(g2), abs(g3))
    scale = max_step / biggest if biggest > max_step else 1.0
    for c, gc in enumerate((g0, g1, g2, g3)):
        j = ARM_JOINTS[c]
        q_new[j] = min(max(q[j] + gc * scale, LOWER[j]), UPPER[j])
    return err


def arm_step(
    q: np.ndarray,
    target: np.ndarray,
    eff_joint: int,
    eff_local: np.ndarray,
    max_step: float,
    hand: str = "ours",
) -> tuple[np.ndarray, float]:
    """One eq. 20 step of this body's arm toward `target` for the effector (joint frame, local
    point): the new posture and the error before the step."""
    rot, pos = _frames(q, hand)
    q_new = np.empty_like(q)
    err = jt_step(q, rot, pos, *target, eff_joint, *eff_local, max_step, q_new)
    return q_new, float(err)


@dataclass(frozen=True)
class IKResult:
    """The record of a reach: never a silent failure (STYLE 4)."""

    q: np.ndarray
    reached: bool
    steps: int
    residual: float  # distance from the effector to the target at the end
    reason: str  # "reached", "beyond reach", "stalled at joint limits", "max steps"


def solve_ik(
    q0: np.ndarray,
    target: np.ndarray,
    reach_target: str = "INDEX1",
    *,
    tolerance: float = REACH_TOLERANCE,
    max_steps: int = 400,
    max_step: float = MAX_JOINT_STEP,
    hand: str = "ours",
) -> IKResult:
    """Bring the Reach2Target point (of the hand model `hand`) to `target` by
    Jacobian-transpose steps of the arm joints."""
    q = check_posture(q0, "solve_ik q0").copy()
    target = np.asarray(target, dtype=np.float64)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise ValueError(f"solve_ik: target must be 3 finite numbers, got {target!r}")
    joint, local = reach_target_point(reach_target, hand)
    reach = arm_reach_length(reach_target, hand)
    dist = float(np.linalg.norm(target - SHOULDER))
    err = np.inf
    stalled = 0
    for step in range(max_steps + 1):
        q_new, err = arm_step(q, target, joint, local, max_step, hand)
        if err < tolerance:
            return IKResult(q, True, step, float(err), "reached")
        if step == max_steps:
            break
        stalled = stalled + 1 if np.max(np.abs(q_new - q)) < 1e-7 else 0
        q = q_new
        if stalled >= 3:
            break
    if dist > reach:
        reason = f"beyond reach: target {dist:.0f} units from the shoulder, arm reach {reach:.0f}"
    elif stalled >= 3:
        reason = "stalled at joint limits"
    else:
        reason = "max steps"
    return IKResult(q, False, step, float(err), reason)
