"""Reward signal rs of one grasp attempt (paper eq. 5, DESIGN D9), geometry-free.

rs = rs_neg        if there are fewer than two contacts, if any arm/hand part hit an
                   obstacle (the table), or if E_min > E_threshold (costThreshold);
rs = 0.5 + exp(-E_min)   otherwise.

The paper leaves E_min == E_threshold open; it is counted as a success here (eq. 5's second
case reads "<", the first ">"; a tie is measure-zero and either choice is faithful).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ilgm.config.profiles import switch_choices
from ilgm.stability.grasp_error import (
    DEFAULT_ALPHA,
    DEFAULT_BETA,
    DEFAULT_F_MIN,
    DEFAULT_LENGTH_SCALE,
    GraspError,
    grasp_error,
)


def _check_reward_params(cost_threshold: float, neg_reinforcement: float) -> None:
    if isinstance(cost_threshold, bool) or not isinstance(cost_threshold, (int, float)):
        raise ValueError(f"cost_threshold must be a real number, got {cost_threshold!r}")
    if not (math.isfinite(cost_threshold) and cost_threshold > 0.0):
        raise ValueError(f"cost_threshold must be finite and > 0, got {cost_threshold!r}")
    if isinstance(neg_reinforcement, bool) or not isinstance(neg_reinforcement, (int, float)):
        raise ValueError(f"neg_reinforcement must be a real number, got {neg_reinforcement!r}")
    # eq. 5: rs_neg "is a negative ... constant"; 0 is allowed (no punishment at all)
    if not (math.isfinite(neg_reinforcement) and neg_reinforcement <= 0.0):
        raise ValueError(f"neg_reinforcement must be finite and <= 0, got {neg_reinforcement!r}")


REWARD_FORMS = switch_choices("rewardForm")


def stable_reward(value: float, form: str = "exp") -> float:
    """The reward of a grasp that passes eq. 5's tests: 0.5 + exp(-E_min) as eq. 5 writes it
    (form "exp"), or 1.5 - E_min as the original simulator computed it (form "linear",
    switch rewardForm; `Object3d.reinforceGrasp`, docs/decisions.md "Profiles (D17)")."""
    return 1.5 - value if form == "linear" else 0.5 + math.exp(-value)


def _failure_reason(
    error: GraspError | None, n_contacts: int, collided: bool, cost_threshold: float
) -> str:
    """Why the attempt earns rs_neg, or "" when it is a success (eq. 5 / D9)."""
    if n_contacts < 2:
        return f"fewer than two contacts ({n_contacts})"
    if collided:
        return "collision with an obstacle"
    if error is None or not error.evaluable:
        return "grasp error not evaluable"
    if not error.value <= cost_threshold:
        return f"E_min {error.value:.6g} > costThreshold {cost_threshold:g}"
    return ""


def reward(
    error: GraspError | None,
    *,
    n_contacts: int,
    collided: bool,
    cost_threshold: float,
    neg_reinforcement: float,
    form: str = "exp",
) -> float:
    """rs of eq. 5: neg_reinforcement on failure, else 0.5 + exp(-E_min) (or 1.5 - E_min with
    form "linear", see `stable_reward`).

    error may be None when there are fewer than two contacts (nothing to evaluate).
    """
    _check_reward_params(cost_threshold, neg_reinforcement)
    if form not in REWARD_FORMS:
        raise ValueError(f"form must be one of {', '.join(REWARD_FORMS)}, got {form!r}")
    if isinstance(n_contacts, bool) or not isinstance(n_contacts, (int, np.integer)):
        raise ValueError(f"n_contacts must be an integer, got {n_contacts!r}")
    if n_contacts < 0:
        raise ValueError(f"n_contacts must be >= 0, got {n_contacts!r}")
    if not isinstance(collided, (bool, np.bool_)):
        raise ValueError(f"collided must be a bool, got {collided!r}")
    if error is not None and not isinstance(error, GraspError):
        raise ValueError(f"error must be a GraspError or None, got {type(error).__name__}")
    if error is None and n_contacts >= 2 and not collided:
        raise ValueError(f"error is None but n_contacts = {n_contacts} >= 2 needs a GraspError")
    if error is not None and error.n_contacts != n_contacts:
        raise ValueError(
            f"n_contacts = {n_contacts} disagrees with error.n_contacts = {error.n_contacts}"
        )
    if _failure_reason(error, int(n_contacts), bool(collided), cost_threshold):
        return float(neg_reinforcement)
    return stable_reward(error.value, form)  # type: ignore[union-attr]


@dataclass(frozen=True, slots=True)
class Evaluation:
    """One attempt's evaluation: the grasp error, its reward rs, success and why it failed."""

    error: GraspError
    reward: float
    success: bool
    reason: str


def evaluate_contacts(
    points: np.ndarray,
    normals: np.ndarray,
    directions: np.ndarray,
    center: np.ndarray,
    *,
    collided: bool,
    cost_threshold: float,
    neg_reinforcement: float,
    alpha: float = DEFAULT_ALPHA,
    beta: float = DEFAULT_BETA,
    f_min: float = DEFAULT_F_MIN,
    length_scale: float = DEFAULT_LENGTH_SCALE,
) -> Evaluation:
    """E_min (eq. 4), its terms and rs (eq. 5) for one contact list, in one call.

    The grasp error is computed even for a collided attempt (its terms stay informative);
    with fewer than two contacts it is the non-evaluable record.
    """
    _check_reward_params(cost_threshold, neg_reinforcement)
    if not isinstance(collided, (bool, np.bool_)):
        raise ValueError(f"collided must be a bool, got {collided!r}")
    err = grasp_error(
        points,
        normals,
        directions,
        center,
        alpha=alpha,
        beta=beta,
        f_min=f_min,
        length_scale=length_scale,
    )
    why = _failure_reason(err, err.n_contacts, bool(collided), cost_threshold)
    rs = float(neg_reinforcement) if why else 0.5 + math.exp(-err.value)
    return Evaluation(error=err, reward=rs, success=not why, reason=why)
