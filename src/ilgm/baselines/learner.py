"""What every compared learner offers the comparison: training by a number of trials, and a
grasp plan for a test trial.

``train(trials)`` goes on training by that many trials (episodes of the experiment's
environment, or ILGM's own session trials); ``test_plan`` gives the plan the learner would
execute at test time for a condition, as the learner itself is tested: ILGM draws from its
learned distributions (D7), a policy gradient learner (PPO, SAC) takes its deterministic
action, CMA-ES its search distribution's mean, the random learner a fresh uniform plan.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from ilgm.gym.env import GraspEnv
from ilgm.motor import MotorPlan

__all__ = ["Baseline"]


class Baseline(ABC):
    """A learner on one experiment's environment ``env``, seeded by ``seed``."""

    name: str = ""

    def __init__(self, env: GraspEnv, seed: int) -> None:
        self.env = env
        self.seed = int(seed)
        self.trials_done = 0

    @abstractmethod
    def train(self, trials: int) -> None:
        """Go on training by ``trials`` trials."""

    @abstractmethod
    def test_plan(self, condition: int, rng: np.random.Generator) -> MotorPlan:
        """The plan executed in a test trial of ``condition`` (no learning from it)."""

    def _count(self, trials: int) -> int:
        trials = int(trials)
        if trials < 0:
            raise ValueError(f"{self.name}: trials must be >= 0, got {trials}")
        self.trials_done += trials
        return trials
