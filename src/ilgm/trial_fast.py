"""One trial end to end, fast: the twin of `ilgm.trial.run_trial`.

    plan -> execute_kernel (MG, force-bearing contacts and the virtual palm, compiled)
    -> grasp_error_kernel (ME, compiled) -> reward (eq. 5) -> TrialEvaluation

`run_trial_fast` takes run_trial's arguments and returns the same `TrialEvaluation`, bit for
bit (tests/motor/test_fast.py): two compiled calls a trial, and the Python records built once.
The grasp class and Lockman's criterion stay Python (once a trial, a few microseconds).
"""

from __future__ import annotations

import math

import numpy as np

from ilgm.analysis.grasp_class import grasp_class, lockman_grasp
from ilgm.motor.fast import (
    _C_BEARS,
    _C_DIR,
    _C_GAP,
    _C_NORMAL,
    _C_POINT,
    _C_SIZE,
    _F_VP,
    _STATS,
    OUT_CONTACT,
    execute_kernel,
    kernel_args,
    trial_from_kernel,
)
from ilgm.motor.movement import DEFAULT_SETTINGS, MotorSettings
from ilgm.motor.plan import MotorPlan
from ilgm.motor.trial import Contact
from ilgm.stability import _kernel as _stability
from ilgm.stability.grasp_error import GraspError, _check_scalar
from ilgm.stability.reward import _check_reward_params
from ilgm.trial import EvaluationParams, TrialEvaluation
from ilgm.world import Scene

__all__ = ["run_trial_fast"]

# The compiled grasp error with its diagnostics: named grasp_error_full in some versions of
# ilgm.stability._kernel, grasp_error_kernel (with the same eight results) in others.
_grasp_error = getattr(_stability, "grasp_error_full", _stability.grasp_error_kernel)
_STATUS = _stability.STATUS_NAMES

_PARAMS: dict[tuple[int, int], tuple] = {}
# The forces of a list of fewer than two contacts (all nan), read-only as grasp_error's.
_NO_FORCES = (np.full(0, np.nan), np.full(1, np.nan))
for _f in _NO_FORCES:
    _f.flags.writeable = False


def _checked(p: EvaluationParams, scene: Scene) -> tuple:
    """(alpha, beta, f_min, cost threshold, rs_neg, palm threshold, palm threshold valid,
    length scale), validated as grasp_error and reward validate them; cached per params and
    scene (both immutable)."""
    key = (id(p), id(scene))
    hit = _PARAMS.get(key)
    if hit is not None and hit[0] is p and hit[1] is scene:
        return hit[2]
    alpha = _check_scalar("alpha", p.alpha, lo=0.0, lo_open=False, hi=1.0)
    beta = _check_scalar("beta", p.beta, lo=0.0, lo_open=False, hi=math.inf)
    f_min = _check_scalar("f_min", p.f_min, lo=0.0, lo_open=True, hi=math.inf)
    _check_reward_params(p.cost_threshold, p.neg_reinforcement)
    t = p.palm_threshold
    ok = bool(np.isfinite(t) and t >= 0)
    scale = p.length_scale if p.length_scale is not None else scene.object.grasp_radius
    scale = _check_scalar("length_scale", scale, lo=0.0, lo_open=True, hi=math.inf)
    out = (
        alpha,
        beta,
        f_min,
        float(p.cost_threshold),
        float(p.neg_reinforcement),
        float(t) if ok else -1.0,
        ok,
        scale,
    )
    if len(_PARAMS) > 256:
        _PARAMS.clear()
    _PARAMS[key] = (p, scene, out)
    return out


def run_trial_fast(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    params: EvaluationParams | None = None,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
) -> TrialEvaluation:
    """`ilgm.trial.run_trial`, compiled: execute a plan (MG) and evaluate it (ME)."""
    p = EvaluationParams() if params is None else params
    alpha, beta, f_min, cost_threshold, rs_neg, palm_threshold, palm_ok, scale = _checked(p, scene)
    args, via, reach = kernel_args(
        plan, scene, reach_target, auto_palm, settings, start_arm_deg, palm_threshold, _STATS
    )
    res = execute_kernel(*args)
    trial = trial_from_kernel(plan, res, via, reach)
    outcome, has_vp, non_bearing_count, F, C = res[0], res[3], res[4], res[8], res[10]
    if outcome == OUT_CONTACT and not palm_ok:
        raise ValueError(f"palm_threshold must be >= 0, got {p.palm_threshold!r}")
    contacts = trial.contacts
    non_bearing = ()
    rows = C
    if non_bearing_count:  # D1: only contacts that push bear force; the others apart
        bears = C[:, _C_BEARS] > 0.0
        contacts = tuple(c for c, b in zip(trial.contacts, bears, strict=True) if b)
        non_bearing = tuple(c for c, b in zip(trial.contacts, bears, strict=True) if not b)
        rows = C[bears]
    if has_vp:  # D10: the palm as a virtual finger, first
        palm = Contact(
            "palm",
            F[_F_VP : _F_VP + 3],
            F[_F_VP + 3 : _F_VP + 6],
            trial.palm_normal.copy(),
            gap=float(F[_F_VP + 6]),
            virtual=True,
        )
        contacts = (palm, *contacts)
        row = np.empty((1, _C_SIZE))
        row[0, _C_POINT : _C_POINT + 3] = palm.point
        row[0, _C_NORMAL : _C_NORMAL + 3] = palm.normal
        row[0, _C_DIR : _C_DIR + 3] = palm.direction
        row[0, _C_GAP] = palm.gap
        row[0, _C_BEARS] = 1.0
        rows = np.concatenate((row, rows))
    m = len(contacts)
    if m < 2:
        forces = _NO_FORCES[m]
        err = GraspError.not_evaluable(forces)
    else:
        value, force, torque, slip, forces, status, iterations, gap = _grasp_error(
            np.ascontiguousarray(rows[:, _C_POINT : _C_POINT + 3]),
            np.ascontiguousarray(rows[:, _C_NORMAL : _C_NORMAL + 3]),
            np.ascontiguousarray(rows[:, _C_DIR : _C_DIR + 3]),
            args[2],
            alpha,
            beta,
            f_min,
            scale,
        )
        forces.flags.writeable = False
        err = GraspError(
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
            status=_STATUS[status],
        )
    # eq. 5 (ilgm.stability.reward)
    collided = trial.table_collision
    if m < 2 or collided or not err.evaluable or not err.value <= cost_threshold:
        rs = rs_neg
    else:
        rs = 0.5 + math.exp(-err.value)
    success = rs > 0
    cls, n_digits = grasp_class(contacts, trial.path_hand_rotation[-1], success)
    return TrialEvaluation(
        trial,
        contacts,
        err,
        float(rs),
        bool(success),
        cls,
        n_digits,
        lockman_grasp(contacts, success) and not collided,
        non_bearing,
    )
