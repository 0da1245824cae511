"""One trial end to end, fast: the twin of `ilgm.trial.run_trial`.

    plan -> execute_kernel (MG and the virtual palm, compiled) -> grasp_error_kernel (ME,
    compiled) -> reward (eq. 5) -> TrialEvaluation

`run_trial_fast` takes run_trial's arguments and returns the same `TrialEvaluation`, bit for
bit (tests/motor/test_fast.py): two compiled calls a trial, and the Python records built once.
The grasp class and Lockman's criterion stay Python (once a trial, a few microseconds).
"""

from __future__ import annotations

import math

import numpy as np

from ilgm.analysis.grasp_class import grasp_class, lockman_grasp
from ilgm.motor.fast import _STATS, OUT_CONTACT, execute_kernel, kernel_args, trial_from_kernel
from ilgm.motor.movement import DEFAULT_SETTINGS, MotorSettings
from ilgm.motor.plan import MotorPlan
from ilgm.motor.trial import Contact
from ilgm.stability import _kernel as _stability
from ilgm.stability.grasp_error import DEFAULT_BETA, GraspError, _check_scalar
from ilgm.stability.reward import _check_reward_params
from ilgm.trial import EvaluationParams, TrialEvaluation
from ilgm.world import Scene

__all__ = ["run_trial_fast"]

# The compiled grasp error with its diagnostics: named grasp_error_full in some versions of
# ilgm.stability._kernel, grasp_error_kernel (with the same eight results) in others.
_grasp_error = getattr(_stability, "grasp_error_full", _stability.grasp_error_kernel)
_NOT_EVALUABLE = _stability.STATUS_NAMES[_stability.STATUS_NOT_EVALUABLE]
_STATUS = _stability.STATUS_NAMES

_PARAMS: dict[int, tuple] = {}


def _checked(p: EvaluationParams) -> tuple[float, float, float, float, float, float, bool]:
    """(alpha, beta, f_min, cost threshold, rs_neg, palm threshold, palm threshold valid),
    validated as grasp_error and reward validate them; cached per params object."""
    hit = _PARAMS.get(id(p))
    if hit is not None and hit[0] is p:
        return hit[1]
    alpha = _check_scalar("alpha", p.alpha, lo=0.0, lo_open=False, hi=1.0)
    beta = _check_scalar("beta", DEFAULT_BETA if p.beta is None else p.beta, lo=0.0,
                         lo_open=False, hi=math.inf)
    f_min = _check_scalar("f_min", p.f_min, lo=0.0, lo_open=True, hi=math.inf)
    _check_reward_params(p.cost_threshold, p.neg_reinforcement)
    t = p.palm_threshold
    ok = bool(np.isfinite(t) and t >= 0)
    out = (alpha, beta, f_min, float(p.cost_threshold), float(p.neg_reinforcement),
           float(t) if ok else -1.0, ok)
    if len(_PARAMS) > 256:
        _PARAMS.clear()
    _PARAMS[id(p)] = (p, out)
    return out


def run_trial_fast(plan: MotorPlan, scene: Scene, *, reach_target: str = "INDEX1",
                   auto_palm: bool = False, params: EvaluationParams | None = None,
                   settings: MotorSettings = DEFAULT_SETTINGS,
                   start_arm_deg: tuple[float, float, float, float] | None = None
                   ) -> TrialEvaluation:
    """`ilgm.trial.run_trial`, compiled: execute a plan (MG) and evaluate it (ME)."""
    p = EvaluationParams() if params is None else params
    alpha, beta, f_min, cost_threshold, rs_neg, palm_threshold, palm_ok = _checked(p)
    args, via, reach = kernel_args(plan, scene, reach_target, auto_palm, settings,
                                   start_arm_deg, palm_threshold, _STATS)
    res = execute_kernel(*args)
    trial = trial_from_kernel(plan, res, via, reach)
    outcome, pts, nrm, dirs = res[0], res[11], res[12], res[13]
    if outcome == OUT_CONTACT and not palm_ok:
        raise ValueError(f"palm_threshold must be >= 0, got {p.palm_threshold!r}")
    contacts = trial.contacts
    if res[17]:  # D10: the palm as a virtual finger, first
        vp = res[18]
        palm = Contact("palm", vp[0:3].copy(), vp[3:6].copy(), trial.palm_normal.copy(),
                       gap=float(vp[6]), virtual=True)
        contacts = (palm, *contacts)
        pts = np.concatenate((palm.point[None], pts))
        nrm = np.concatenate((palm.normal[None], nrm))
        dirs = np.concatenate((palm.direction[None], dirs))
    m = len(contacts)
    scale = p.length_scale if p.length_scale is not None else scene.object.grasp_radius
    scale = _check_scalar("length_scale", scale, lo=0.0, lo_open=True, hi=math.inf)
    if m < 2:
        forces = np.full(m, np.nan)
        forces.flags.writeable = False
        err = GraspError(value=math.inf, force=math.nan, torque=math.nan, slip=math.nan,
                         forces=forces, n_contacts=m, evaluable=False,
                         reason=f"fewer than two contacts (M = {m})", gap=math.nan,
                         iterations=0, status=_NOT_EVALUABLE)
    else:
        value, force, torque, slip, forces, status, iterations, gap = _grasp_error(
            pts, nrm, dirs, args[2], alpha, beta, f_min, scale)
        forces.flags.writeable = False
        err = GraspError(value=value, force=force, torque=torque, slip=slip, forces=forces,
                         n_contacts=m, evaluable=True, reason="", gap=gap,
                         iterations=iterations, status=_STATUS[status])
    # eq. 5 (ilgm.stability.reward)
    collided = trial.table_collision
    if m < 2 or collided or not err.evaluable or not err.value <= cost_threshold:
        rs = rs_neg
    else:
        rs = 0.5 + math.exp(-err.value)
    success = rs > 0
    cls, n_digits = grasp_class(contacts, trial.path_hand_rotation[-1], success)
    return TrialEvaluation(trial, contacts, err, float(rs), bool(success), cls, n_digits,
                           lockman_grasp(contacts, success) and not collided)
