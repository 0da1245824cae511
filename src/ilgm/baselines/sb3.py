"""PPO and SAC from Stable-Baselines3 (``pip install ilgm[rl]``), on the CPU, with the
library's default hyperparameters except PPO's rollout length (below): the baselines as
people run them. An episode is one trial, so the discount does not matter."""

from __future__ import annotations

import math

import numpy as np

from ilgm.baselines.learner import Baseline
from ilgm.gym.env import GraspEnv
from ilgm.motor import MotorPlan

__all__ = ["PPOBaseline", "SACBaseline", "ppo_rollout"]

# PPO's rollout length at most (SB3's default is 2048): a checkpoint every 1,000-4,500 trials
# must fall on a rollout's end, or the trials of a rollout cut short are spent untrained.
MAX_ROLLOUT = 256
MAX_BATCH = 64  # SB3's default minibatch


def ppo_rollout(chunk: int) -> tuple[int, int]:
    """(n_steps, batch_size) for training in chunks of ``chunk`` trials: the longest rollout
    of at most MAX_ROLLOUT steps that divides the chunk (so that no trial of the budget is
    spent outside a trained rollout), and the largest minibatch of at most MAX_BATCH that
    divides the rollout. Chunks with no divisor of 8 or more get MAX_ROLLOUT, the budget then
    cut at the last whole rollout's end."""
    n = max((d for d in range(8, MAX_ROLLOUT + 1) if chunk % d == 0), default=MAX_ROLLOUT)
    batch = max(d for d in range(2, min(MAX_BATCH, n) + 1) if n % d == 0)
    return n, batch


def _torch_one_thread() -> None:
    import torch

    # One thread: the machine's cores are shared, and a seed then gives one run.
    torch.set_num_threads(1)


class _SB3(Baseline):
    algorithm: str = ""

    def __init__(self, env: GraspEnv, seed: int, *, chunk: int | None = None) -> None:
        super().__init__(env, seed)
        _torch_one_thread()
        self.model = self._make(env, chunk)

    def _make(self, env: GraspEnv, chunk: int | None):
        raise NotImplementedError

    def train(self, trials: int) -> None:
        n = self._count(trials)
        if n == 0:
            return
        from stable_baselines3.common.callbacks import BaseCallback

        stop_at = self.model.num_timesteps + n

        class _Budget(BaseCallback):
            """Stops the learner at the trial budget (never past it)."""

            def _on_step(self) -> bool:
                return self.num_timesteps < stop_at

        self.model.learn(n, reset_num_timesteps=False, callback=_Budget())

    def test_plan(self, condition: int, rng: np.random.Generator) -> MotorPlan:
        obs = self.env._observations[condition]
        action, _ = self.model.predict(obs, deterministic=True)
        return self.env.plan(np.clip(action, -1.0, 1.0))


class PPOBaseline(_SB3):
    name = "ppo"

    def _make(self, env: GraspEnv, chunk: int | None):
        from stable_baselines3 import PPO

        n_steps, batch = ppo_rollout(chunk if chunk else MAX_ROLLOUT)
        return PPO(
            "MlpPolicy", env, n_steps=n_steps, batch_size=batch, seed=self.seed, device="cpu",
            verbose=0,
        )  # fmt: skip


class SACBaseline(_SB3):
    name = "sac"

    def _make(self, env: GraspEnv, chunk: int | None):
        from stable_baselines3 import SAC

        # learning_starts: SB3's 100, or less on a budget too small to learn after it
        starts = 100 if chunk is None else min(100, max(1, math.ceil(chunk / 2)))
        return SAC("MlpPolicy", env, learning_starts=starts, seed=self.seed, device="cpu",
                   verbose=0)  # fmt: skip
