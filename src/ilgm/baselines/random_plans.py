"""The floor: uniform random plans over the action box (the layers' ranges), no learning."""

from __future__ import annotations

import numpy as np

from ilgm.baselines.learner import Baseline
from ilgm.motor import MotorPlan

__all__ = ["RandomPlans"]


class RandomPlans(Baseline):
    """Every plan drawn uniformly from [-1, 1]^7; training changes nothing, so its trials are
    counted but not executed."""

    name = "random"

    def train(self, trials: int) -> None:
        self._count(trials)

    def test_plan(self, condition: int, rng: np.random.Generator) -> MotorPlan:
        return self.env.plan(rng.uniform(-1.0, 1.0, self.env.action_space.shape))
