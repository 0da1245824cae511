"""ILGM's experiments as Gymnasium environments (``pip install ilgm[gym]``).

Importing this package registers them::

    import gymnasium, ilgm.gym
    env = gymnasium.make("ilgm/SE2a-v0")              # or profile="original", overrides={...}
    envs = gymnasium.make_vec("ilgm/SE2a-v0", 16, vectorization_mode="vector_entry_point")

``ilgm/SE1b-v0`` (the sphere; ``object_type="cube"`` or ``"cylinder"``), ``ilgm/SE2a-v0``,
``ilgm/SE2b-v0``, ``ilgm/SE3-v0`` (the dowel, affordance on) and ``ilgm/SE4-v0``. One episode
is one trial: observation the affordance vector, action the grasp plan scaled to [-1, 1]
(``ilgm.gym.actions``), reward rs (eq. 5).
"""

from __future__ import annotations

import gymnasium

from ilgm.experiments.environments import ENV_IDS, EXPERIMENTS, env_id
from ilgm.gym.actions import ACTION_NAMES, PlanScale
from ilgm.gym.env import GraspEnv, make_config, trial_info
from ilgm.gym.vector import GraspVectorEnv

__all__ = [
    "ACTION_NAMES",
    "ENV_IDS",
    "EXPERIMENTS",
    "GraspEnv",
    "GraspVectorEnv",
    "PlanScale",
    "env_id",
    "make_config",
    "register_envs",
    "trial_info",
]


def register_envs() -> None:
    """Register every experiment's environment (again: a no-op for those registered)."""
    for key, name in ENV_IDS.items():
        if name in gymnasium.registry:
            continue
        gymnasium.register(
            id=name,
            entry_point="ilgm.gym.env:GraspEnv",
            vector_entry_point="ilgm.gym.vector:GraspVectorEnv",
            kwargs={"experiment": key},
        )


register_envs()
