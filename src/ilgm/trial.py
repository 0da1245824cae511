"""One trial end to end, as data flowing one way (DESIGN, "The house"):

    plan -> execute (MG) -> contacts -> virtual palm (D10) -> grasp_error (ME) -> reward (eq. 5)

`evaluate_trial` is the movement evaluation of an executed trial; `run_trial` executes a plan
and evaluates it. Neither knows of learning: the session hands the reward to the learner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ilgm.analysis.grasp_class import grasp_class, lockman_grasp
from ilgm.motor import DEFAULT_SETTINGS, MotorPlan, MotorSettings, Trial, execute
from ilgm.motor.virtual_palm import virtual_palm_contact
from ilgm.stability import GraspError, grasp_error, reward
from ilgm.world import Scene


@dataclass(frozen=True)
class EvaluationParams:
    """The ME module's parameters (Appendix 3 eq. 29 and D1, D2)."""

    cost_threshold: float = 0.8  # costThreshold, E_threshold
    neg_reinforcement: float = -0.05  # negReinforcement, rs_neg
    palm_threshold: float = 150.0  # palmThreshold (D10)
    alpha: float = 0.5
    beta: float = 0.1  # costBeta's default (docs/decisions.md, "Stability and reward")
    f_min: float = 1.0
    length_scale: float | None = None  # None: the object's grasp radius (D2, docs/decisions.md)

    @classmethod
    def from_config(cls, config) -> EvaluationParams:
        return cls(
            cost_threshold=config.costThreshold,
            neg_reinforcement=config.negReinforcement,
            palm_threshold=config.palmThreshold,
            alpha=config.costAlpha,
            beta=config.costBeta,
        )


@dataclass(frozen=True)
class TrialEvaluation:
    trial: Trial
    # The force-bearing contacts the ME module evaluates: the trial's contacts whose push
    # direction goes into the object (d . N > 0), plus the virtual palm when D10 adds it.
    contacts: tuple
    error: GraspError
    reward: float
    success: bool  # positive reward: a stable (or nearly stable) grasp
    grasp_class: str  # power / precision / lateral pinch / none (D14)
    n_digits: int
    lockman: bool  # Lockman et al.'s criterion (a stable grasp or a finger wrapped round)
    # Touches that bear no force: flexing would move the segment away from the object (the
    # back of a finger or of the hand against it), so it could only pull (D1).
    non_bearing: tuple = ()


def bears_force(contact) -> bool:
    """A contact can push on the object only if its push direction goes into it: d . N > 0.
    One with d . N <= 0 (the back of a finger or of the hand against the object) would have
    to pull, which a touch cannot; eq. 4's slip term alone (beta per radian) charges it too
    little to keep it out of the force balance. See docs/decisions.md (D1)."""
    return float(np.dot(contact.direction, contact.normal)) > 0.0


def evaluate_trial(
    trial: Trial, scene: Scene, params: EvaluationParams | None = None
) -> TrialEvaluation:
    """The movement evaluation (ME) of an executed trial: E_min, its terms and rs."""
    p = EvaluationParams() if params is None else params
    contacts = tuple(c for c in trial.contacts if bears_force(c))
    non_bearing = tuple(c for c in trial.contacts if not bears_force(c))
    if trial.outcome == "contact":
        # D10 looks at the fingers that push: the virtual palm counteracts their forces.
        palm = virtual_palm_contact(trial.with_contacts(contacts), scene, p.palm_threshold)
        if palm is not None and not any(c.segment == "palm" for c in non_bearing):
            contacts = (palm, *contacts)
    if contacts:
        points = np.array([c.point for c in contacts])
        normals = np.array([c.normal for c in contacts])
        directions = np.array([c.direction for c in contacts])
    else:
        points = normals = directions = np.zeros((0, 3))
    scale = p.length_scale if p.length_scale is not None else scene.object.grasp_radius
    err = grasp_error(
        points,
        normals,
        directions,
        scene.center,
        alpha=p.alpha,
        beta=p.beta,
        f_min=p.f_min,
        length_scale=scale,
    )
    rs = reward(
        err,
        n_contacts=len(contacts),
        collided=trial.table_collision,
        cost_threshold=p.cost_threshold,
        neg_reinforcement=p.neg_reinforcement,
    )
    success = rs > 0
    final_rot = trial.path_hand_rotation[-1]
    cls, n_digits = grasp_class(contacts, final_rot, success)
    return TrialEvaluation(
        trial,
        contacts,
        err,
        float(rs),
        bool(success),
        cls,
        n_digits,
        lockman_grasp(contacts, success) and not trial.table_collision,
        non_bearing,
    )


def run_trial(
    plan: MotorPlan,
    scene: Scene,
    *,
    reach_target: str = "INDEX1",
    auto_palm: bool = False,
    params: EvaluationParams | None = None,
    settings: MotorSettings = DEFAULT_SETTINGS,
    start_arm_deg: tuple[float, float, float, float] | None = None,
) -> TrialEvaluation:
    """Execute a plan (MG) and evaluate it (ME)."""
    trial = execute(
        plan,
        scene,
        reach_target=reach_target,
        auto_palm=auto_palm,
        settings=settings,
        start_arm_deg=start_arm_deg,
    )
    return evaluate_trial(trial, scene, params)
