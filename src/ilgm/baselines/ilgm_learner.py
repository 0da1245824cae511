"""ILGM itself, trained by its own session loop (``TrainingLoop``: conditions, MAXREACH,
MAXROTATE, the profile's switches) on the environment's config, tested as ``ilgm test`` tests
it: its plans drawn from the learned distributions alone (D7)."""

from __future__ import annotations

import numpy as np

from ilgm.baselines.learner import Baseline
from ilgm.experiments.conditions import make_learner
from ilgm.gym.env import GraspEnv
from ilgm.motor import MotorPlan
from ilgm.session.loop import TrainingLoop

__all__ = ["ILGM"]


class ILGM(Baseline):
    """The ILGM session of the environment's config with ``seed``. Its trials are the
    session's counted trials (with viaMiss = abort, profile original, an attempt aborted at
    its via point is not counted, as in ``ilgm run``)."""

    def __init__(self, env: GraspEnv, seed: int) -> None:
        super().__init__(env, seed)
        self.name = f"ilgm-{env.config.profile}"
        config = env.config.with_overrides({"seed": self.seed}, source="baselines seed")
        self.loop = TrainingLoop(config, conditions=env.conditions)
        self.loop.total = 1 << 62  # the comparison sets the budget, not MAXBABBLE
        self._tester = make_learner(config)
        self._tested_at = -1

    def train(self, trials: int) -> None:
        n = self._count(trials)
        if n:
            self.loop.run(until=self.loop.trial + n, checkpoint_every=1 << 62)

    def test_plan(self, condition: int, rng: np.random.Generator) -> MotorPlan:
        if self._tested_at != self.loop.trial:
            # a copy of the weights: testing must not disturb a reach the loop has begun
            self._tester.set_state(self.loop.learner.get_state())
            self._tested_at = self.loop.trial
        # (the runner holds BLAS to one thread while it tests, as the session loops do)
        plan = self._tester.plan(self.env.conditions[condition].affordance, rng, testing=True)
        return MotorPlan(plan.v, plan.h, plan.r)
