"""Many trials a step: the vector form of ``GraspEnv``, one process, no per-copy wrappers.

A trial is one compiled call (``run_trial``); what costs beside it in a vector of
``gymnasium.make`` copies is each copy's wrappers and the per-copy bookkeeping. Here the
copies share one experiment (its scenes, codes and plan ranges, built once) and differ only
in their generators and current conditions. Every episode ends after one step, so the copies
reset in the same step (``AutoresetMode.SAME_STEP``): ``step`` returns the next conditions'
observations, and each trial's ``info`` entries as arrays (``"final_obs"`` the observation
the trial was planned for). Seeding as ``SyncVectorEnv``: ``reset(seed=s)`` seeds copy i with
s + i, so a seed gives the episodes of that many ``GraspEnv`` seeded so (a test checks it).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium.utils import seeding
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from ilgm.config import SimulationConfig
from ilgm.gym.env import GraspEnv, trial_info

__all__ = ["GraspVectorEnv"]

# info entries gathered into arrays (the rest, the contact and digit tuples, the plan and the
# outcome, into object arrays)
_NUMERIC = {
    "success": bool,
    "rs": np.float64,
    "E_min": np.float64,
    "n_contacts": np.int64,
    "n_digits": np.int64,
    "collision": bool,
    "via_reached": bool,
    "condition": np.int64,
}
_TERMS = ("E_force", "E_torque", "E_slip")


class GraspVectorEnv(VectorEnv):
    """``num_envs`` copies of an experiment's ``GraspEnv`` (same arguments)."""

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP}

    def __init__(
        self,
        num_envs: int = 8,
        experiment: str = "se1b",
        *,
        profile: str = "paper",
        object_type: str | None = None,
        overrides: Mapping[str, Any] | None = None,
        config: SimulationConfig | None = None,
    ) -> None:
        if isinstance(num_envs, bool) or int(num_envs) != num_envs or num_envs < 1:
            raise ValueError(f"num_envs must be a whole number >= 1, got {num_envs!r}")
        self.num_envs = int(num_envs)
        self.env = GraspEnv(
            experiment, profile=profile, object_type=object_type, overrides=overrides,
            config=config,
        )  # fmt: skip
        self.single_observation_space = self.env.observation_space
        self.single_action_space = self.env.action_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self._rngs = [seeding.np_random()[0] for _ in range(self.num_envs)]
        self._conditions = np.full(self.num_envs, -1, dtype=np.int64)

    def _draw(self, i: int) -> None:
        self._conditions[i] = int(self._rngs[i].integers(self.env.n_conditions))

    def _observations(self) -> np.ndarray:
        obs = self.env._observations
        return np.stack([obs[c] for c in self._conditions])

    def reset(
        self, *, seed: int | list[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        if seed is None:
            seeds: list[int | None] = [None] * self.num_envs
        elif isinstance(seed, int):
            seeds = [seed + i for i in range(self.num_envs)]
        else:
            seeds = list(seed)
            if len(seeds) != self.num_envs:
                raise ValueError(f"reset got {len(seeds)} seeds for {self.num_envs} environments")
        for i, s in enumerate(seeds):
            if s is not None:
                self._rngs[i] = seeding.np_random(s)[0]
            self._draw(i)
        return self._observations(), {"condition": self._conditions.copy()}

    def step(
        self, actions
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        a = np.asarray(actions)
        if a.shape != self.action_space.shape:
            raise ValueError(f"actions must have shape {self.action_space.shape}, got {a.shape}")
        if np.any(self._conditions < 0):
            raise RuntimeError("call reset() before step()")
        final_obs = self._observations()
        infos = []
        rewards = np.empty(self.num_envs, dtype=np.float64)
        for i in range(self.num_envs):
            c = int(self._conditions[i])
            ev = self.env.evaluate(self.env.plan(a[i]), c)
            info = trial_info(ev)
            info["condition"] = c
            infos.append(info)
            rewards[i] = ev.reward
            self._draw(i)  # SAME_STEP autoreset: the next trial's condition
        ones = np.ones(self.num_envs, dtype=bool)
        out: dict[str, Any] = {"final_obs": final_obs, "_final_obs": ones}
        for key in infos[0]:
            values = [info[key] for info in infos]
            if key in _NUMERIC:
                out[key] = np.array(values, dtype=_NUMERIC[key])
            elif key in _TERMS:  # None (no value) as nan in an array
                out[key] = np.array([np.nan if v is None else v for v in values])
            else:
                column = np.empty(self.num_envs, dtype=object)
                for j, v in enumerate(values):  # element by element: tuples stay whole
                    column[j] = v
                out[key] = column
            out[f"_{key}"] = ones
        return (
            self._observations(),
            rewards,
            ones.copy(),
            np.zeros(self.num_envs, dtype=bool),
            out,
        )
