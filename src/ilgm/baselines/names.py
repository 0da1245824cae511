"""The compared learners by name (no heavy imports: the CLI builds its help from these)."""

from __future__ import annotations

__all__ = ["DEFAULT_LEARNERS", "ILGM_PROFILES", "LEARNERS"]

LEARNERS: dict[str, str] = {
    "random": "uniform random plans over the layers' ranges (no learning)",
    "cmaes": "CMA-ES (cma), one search per input condition, maximising rs",
    "ppo": "PPO (Stable-Baselines3, CPU), SB3's defaults but the rollout length",
    "sac": "SAC (Stable-Baselines3, CPU), SB3's defaults",
    "ilgm-paper": "ILGM, profile paper (its own session loop)",
    "ilgm-original": "ILGM, profile original (its own session loop, the simulator's task)",
}
DEFAULT_LEARNERS: tuple[str, ...] = tuple(LEARNERS)
# The task an ILGM learner meets is its profile's, whatever the comparison's profile.
ILGM_PROFILES: dict[str, str] = {"ilgm-paper": "paper", "ilgm-original": "original"}
