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
    JOINT_AXIS,
    JOINT_OFFSET,
    JOINT_PARENT,
    LOWER,
    SHOULDER,
    UPPER,
    arm_reach_length,
    check_posture,
    reach_target_point,
)
from ilgm.body.kinematics import _fk, _jacobian

REACH_TOLERANCE = 3.0  # units; the original simulator's success distance
MAX_JOINT_STEP = 0.06  # rad per step: caps the arm's speed, so a reach takes tens of steps


@nb.njit(cache=True)
def jt_step(
    q, target, eff_joint, eff_local, max_step, parent, offset, axis, base, arm_joints, lower, upper
):
    """One Jacobian-transpose step (eq. 20) of the arm joints toward `target`.

    Returns the new posture and the error before the step.
    """
    rot, pos = _fk(q, parent, offset, axis, base)
    p = pos[eff_joint] + rot[eff_joint] @ eff_local
    e = target - p
    err = np.sqrt(e[0] ** 2 + e[1] ** 2 + e[2] ** 2)
    jac = _jacobian(rot, pos, arm_joints, axis, p)
    g = jac.T @ e
    jg = jac @ g
    den = jg[0] ** 2 + jg[1] ** 2 + jg[2] ** 2
    q_new = q.copy()
    if den <= 1e-300:
        return q_new, err
    eta = (e[0] * jg[0] + e[1] * jg[1] + e[2] * jg[2]) / den
    dq = eta * g
    biggest = np.max(np.abs(dq))
    if biggest > max_step:
        dq = dq * (max_step / biggest)
    for c in range(arm_joints.shape[0]):
        j = arm_joints[c]
        v = q_new[j] + dq[c]
        if v < lower[j]:
            v = lower[j]
        elif v > upper[j]:
            v = upper[j]
        q_new[j] = v
    return q_new, err


def arm_step(
    q: np.ndarray, target: np.ndarray, eff_joint: int, eff_local: np.ndarray, max_step: float
) -> tuple[np.ndarray, float]:
    """One eq. 20 step of this body's arm toward `target` for the effector (joint frame, local
    point): `jt_step` with the body's chain arrays."""
    return jt_step(
        q,
        target,
        eff_joint,
        eff_local,
        max_step,
        JOINT_PARENT,
        JOINT_OFFSET,
        JOINT_AXIS,
        SHOULDER,
        ARM_JOINTS,
        LOWER,
        UPPER,
    )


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
) -> IKResult:
    """Bring the Reach2Target point to `target` by Jacobian-transpose steps of the arm joints."""
    q = check_posture(q0, "solve_ik q0").copy()
    target = np.asarray(target, dtype=np.float64)
    if target.shape != (3,) or not np.all(np.isfinite(target)):
        raise ValueError(f"solve_ik: target must be 3 finite numbers, got {target!r}")
    joint, local = reach_target_point(reach_target)
    reach = arm_reach_length(reach_target)
    dist = float(np.linalg.norm(target - SHOULDER))
    err = np.inf
    stalled = 0
    for step in range(max_steps + 1):
        q_new, err = arm_step(q, target, joint, local, max_step)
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
