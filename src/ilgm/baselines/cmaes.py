"""CMA-ES (Hansen's ``cma``) per input condition: one search distribution over the plan for
each condition, maximising rs (eq. 5)."""

from __future__ import annotations

import numpy as np

from ilgm.baselines.learner import Baseline
from ilgm.gym.env import GraspEnv
from ilgm.motor import MotorPlan

__all__ = ["CMAES", "SIGMA0"]

# The initial step size, a quarter of the [-1, 1] box's width (cma's advice: about a quarter
# to a sixth of the search range), from the box's centre.
SIGMA0 = 0.5


class CMAES(Baseline):
    """One ``cma.CMAEvolutionStrategy`` per condition (bounds [-1, 1], default population
    size), the trial budget shared evenly: each generation goes to the condition that has had
    the fewest trials. A generation cut short by the budget is evaluated but not told. The
    test plan of a condition is its distribution's mean in the bounded space (``cma``'s
    ``result.xfavorite``, its "current best estimate of the optimum")."""

    name = "cmaes"

    def __init__(self, env: GraspEnv, seed: int) -> None:
        import cma

        super().__init__(env, seed)
        dim = env.action_space.shape[0]
        self._es = [
            cma.CMAEvolutionStrategy(
                np.zeros(dim),
                SIGMA0,
                # cma takes seed 0 as "from the clock": keep every seed positive and distinct
                {"bounds": [-1.0, 1.0], "seed": 1 + self.seed * 1000 + c, "verbose": -9},
            )
            for c in range(env.n_conditions)
        ]
        self._trials = np.zeros(env.n_conditions, dtype=np.int64)

    def train(self, trials: int) -> None:
        left = self._count(trials)
        while left > 0:
            c = int(np.argmin(self._trials))
            es = self._es[c]
            xs = es.ask()
            xs = xs[:left]
            losses = [-self.env.evaluate(self.env.plan(x), c).reward for x in xs]
            if len(xs) == es.popsize:
                es.tell(xs, losses)
            self._trials[c] += len(xs)
            left -= len(xs)

    def test_plan(self, condition: int, rng: np.random.Generator) -> MotorPlan:
        return self.env.plan(np.clip(self._es[condition].result.xfavorite, -1.0, 1.0))
