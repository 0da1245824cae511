"""One ILGM experiment as a Gymnasium environment: one episode is one trial.

``reset`` presents an input condition (the session loop's Step 1, D8: one of the
experiment's conditions drawn uniformly with the environment's generator, or the one named by
``options={"condition": i}``); the observation is that condition's affordance vector A, the
Affordance layer's input (``ilgm.experiments.conditions.affordance``). ``step`` takes a grasp
plan scaled to [-1, 1] (``ilgm.gym.actions``), executes and evaluates it with the package's
one trial (``ilgm.trial.run_trial``: MG, ME) and returns the reward rs of eq. 5 (D9) as the
config's profile computes it; the episode then terminates. ``info`` holds the grasp error
E_min and its terms (eq. 4), the contacts, the grasp class (D14), the table collision, and the
executed plan in its units; ``last_evaluation`` keeps the whole ``TrialEvaluation``.

The mechanics are deterministic: a seed fixes the conditions drawn, an action the trial.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium
import numpy as np
from gymnasium import spaces

from ilgm.analysis.grasp_class import contact_digits
from ilgm.config import SimulationConfig, load_config
from ilgm.experiments.conditions import Condition, make_learner, training_conditions
from ilgm.experiments.environments import EXPERIMENTS
from ilgm.gym.actions import ACTION_NAMES, PlanScale
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.session.loop import aborted, condition_trial
from ilgm.trial import EvaluationParams, TrialEvaluation

__all__ = ["GraspEnv", "make_config", "trial_info"]


def make_config(
    experiment: str,
    *,
    profile: str = "paper",
    object_type: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    seed: int | None = None,
) -> SimulationConfig:
    """The config of an experiment key (``ilgm.experiments.environments.EXPERIMENTS``) with its
    profile (D17), another object (SE1b: sphere, cube, cylinder) and tag overrides."""
    key = experiment.lower()
    if key not in EXPERIMENTS:
        raise ValueError(
            f"unknown experiment {experiment!r} (experiments: {', '.join(EXPERIMENTS)})"
        )
    values: dict[str, Any] = {"profile": profile}
    if object_type is not None:
        values["objectType"] = object_type  # objectSize follows it (the type's default)
    if seed is not None:
        values["seed"] = int(seed)
    values.update(overrides or {})
    return load_config(EXPERIMENTS[key], values, override_source=f"environment {key}")


def _term(x: float) -> float | None:
    """A term of E, or None where it has no value (fewer than two contacts: nan in the
    ``GraspError``; None compares equal to itself, as Gymnasium's determinism check needs)."""
    return None if math.isnan(x) else float(x)


def trial_info(evaluation: TrialEvaluation) -> dict[str, Any]:
    """What a trial did, by name: the ``info`` of a step. E_min is inf and its terms None
    when the grasp error is not evaluable (fewer than two contacts, eq. 5's first case)."""
    err = evaluation.error
    trial = evaluation.trial
    plan = trial.plan
    segments = tuple(c.segment for c in evaluation.contacts)
    return {
        "success": evaluation.success,
        "rs": evaluation.reward,
        "E_min": float(err.value),
        "E_force": _term(err.force),
        "E_torque": _term(err.torque),
        "E_slip": _term(err.slip),
        "n_contacts": len(segments),
        "contacts": segments,
        "digits": tuple(contact_digits(segments)),
        "grasp_class": evaluation.grasp_class,
        "n_digits": evaluation.n_digits,
        "collision": bool(trial.table_collision),
        "via_reached": bool(trial.via_reached),
        "outcome": trial.outcome,
        # the executed plan in its units: v, (azimuth, elevation, radius), (bank, pitch, heading)
        "plan": (plan.v, *plan.h, *(plan.r if plan.r is not None else (0.0, 0.0, 0.0))),
    }


# Conditions by resolved config, shared by the environments of one config: the mechanics
# cache a scene's compiled records by the scene object (256 at most, ilgm.motor.execute), so
# 16 copies of SE4 with their own 100 scenes each would rebuild them at every trial (measured:
# SyncVectorEnv of 16 SE4 copies 20x slower than one copy before this).
_CONDITIONS: dict[str, tuple[Condition, ...]] = {}
_CONDITIONS_MAX = 16


def _shared_conditions(config: SimulationConfig) -> tuple[Condition, ...]:
    key = config.dumps_toml()
    hit = _CONDITIONS.get(key)
    if hit is None:
        if len(_CONDITIONS) >= _CONDITIONS_MAX:
            _CONDITIONS.clear()
        hit = _CONDITIONS[key] = tuple(training_conditions(config))
    return hit


class GraspEnv(gymnasium.Env):
    """An ILGM experiment (``experiment``: a key of
    ``ilgm.experiments.environments.EXPERIMENTS``) as a one-step episodic environment.
    ``profile``: ``paper``, ``original`` or ``hybrid`` (D17); ``overrides``: config tags, as
    ``ilgm run --set``; ``object_type``: SE1b's object; ``config``: a resolved config instead."""

    metadata = {"render_modes": []}

    def __init__(
        self,
        experiment: str = "se1b",
        *,
        profile: str = "paper",
        object_type: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        config: SimulationConfig | None = None,
    ) -> None:
        super().__init__()
        self.experiment = experiment.lower()
        if config is None:
            config = make_config(
                experiment, profile=profile, object_type=object_type, overrides=overrides
            )
        self.config = config
        # first: MuJoCo asked for and missing is one line before any work (issue 30)
        self._params = EvaluationParams.from_config(config)
        self.conditions: tuple[Condition, ...] = _shared_conditions(config)
        # The learner only for its layers' ranges: the plan space ILGM searches.
        self.plan_scale = PlanScale.from_learner(make_learner(config))
        self._settings = MotorSettings.from_config(config)
        self._via_abort = config.viaMiss == "abort"
        n = int(config.affordance_size)
        self.observation_space = spaces.Box(0.0, 1.0, shape=(n,), dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(ACTION_NAMES),), dtype=np.float32)
        self._observations = tuple(
            np.clip(np.asarray(c.affordance, dtype=np.float32), 0.0, 1.0) for c in self.conditions
        )
        self.condition: int | None = None
        self.last_evaluation: TrialEvaluation | None = None

    @property
    def n_conditions(self) -> int:
        return len(self.conditions)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        wanted = None if options is None else options.get("condition")
        if wanted is None:
            self.condition = int(self.np_random.integers(self.n_conditions))
        else:
            i = int(wanted)
            if not 0 <= i < self.n_conditions or i != wanted:
                raise ValueError(
                    f"reset option condition = {wanted!r} is not one of 0..{self.n_conditions - 1}"
                    f" (the {self.experiment} conditions)"
                )
            self.condition = i
        cond = self.conditions[self.condition]
        return self._observations[self.condition].copy(), {
            "condition": self.condition,
            "label": cond.label,
        }

    def plan(self, action: np.ndarray) -> MotorPlan:
        """The motor plan an action stands for."""
        return self.plan_scale.to_plan(action)

    def evaluate(self, plan: MotorPlan, condition: int) -> TrialEvaluation:
        """One trial of ``plan`` in a condition, scored as a test scores it: with viaMiss =
        abort (profile original) a via point not reached is no grasp (``aborted``)."""
        cond = self.conditions[condition]
        ev = condition_trial(plan, cond, self.config, self._params, self._settings)
        if self._via_abort and not ev.trial.via_reached:
            ev = aborted(ev, self.config.negReinforcement)
        return ev

    def step(self, action) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if self.condition is None:
            raise RuntimeError("call reset() before step(): an episode is one trial")
        condition = self.condition
        ev = self.evaluate(self.plan(action), condition)
        self.condition = None  # the trial is over: the next needs a reset
        self.last_evaluation = ev
        info = trial_info(ev)
        info["condition"] = condition
        return self._observations[condition].copy(), float(ev.reward), True, False, info
