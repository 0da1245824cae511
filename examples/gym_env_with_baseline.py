"""The Gym environment with a baseline: `ilgm/SE1b-v0` (one episode is one trial: the
observation the affordance vector, the action a grasp plan in [-1, 1]^7, the reward rs of
eq. 5), played 60 episodes by random actions through the plain Gymnasium loop, and by the
CMA-ES baseline of `ilgm baselines` (`ilgm.baselines.cmaes.CMAES`), its mean plan tested
after every 10 training episodes. Every failure earns the same rs_neg = -0.1, so a few
dozen episodes leave CMA-ES on that plateau: the search has nothing to climb until it meets a
success. Needs `pip install ilgm[gym]`.

    python examples/gym_env_with_baseline.py [OUT_FOLDER]
"""

import sys
from pathlib import Path

import gymnasium
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from ilgm.baselines.cmaes import CMAES  # noqa: E402
from ilgm.gym import GraspEnv  # noqa: E402  (and registers the environments)

out = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/examples")
out.mkdir(parents=True, exist_ok=True)
EPISODES, EVERY = 60, 10
env = gymnasium.make("ilgm/SE1b-v0")
env.action_space.seed(0)
rewards, grasps = [], 0
for episode in range(EPISODES):
    obs, info = env.reset(seed=0 if episode == 0 else None)
    obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
    rewards.append(reward)
    grasps += info["success"]
print(f"random actions: {grasps} successes in {EPISODES}, best rs {max(rewards):.3f}")


class Seen(GraspEnv):
    """The environment, keeping the reward of each trial the baseline runs in it."""

    def evaluate(self, plan, condition):
        ev = super().evaluate(plan, condition)
        self.seen.append(ev.reward)
        return ev


seen = Seen("se1b")  # as gymnasium.make("ilgm/SE1b-v0").unwrapped
seen.seen = []
cmaes, rng = CMAES(seen, seed=0), np.random.default_rng(0)
tested = []
for _ in range(EPISODES // EVERY):
    cmaes.train(EVERY)
    ev = seen.evaluate(cmaes.test_plan(0, rng), 0)
    seen.seen.pop()  # a test, not a training episode
    tested.append((cmaes.trials_done, ev.reward))
print("CMA-ES's mean plan after 10, 20, ... episodes:", [round(r, 3) for _, r in tested])

fig, ax = plt.subplots(figsize=(8, 4.5))
x = np.arange(1, EPISODES + 1)
ax.scatter(x, rewards, s=12, color="grey", label="random action, each episode's rs")
ax.plot(x, np.maximum.accumulate(rewards), color="grey", lw=1, label="random: the best so far")
ax.scatter(x, seen.seen, s=12, marker="x", color="C1", label="CMA-ES baseline, each episode's rs")
n, r = np.array(tested).T
ax.plot(n, r, color="C1", marker="o", label="CMA-ES: its mean plan, tested every 10 episodes")
ax.axhline(0.0, color="C2", lw=0.8, ls=":", label="above: a success, rs = 0.5 + exp(-E_min)")
ax.set_xlabel("episode (one trial each)")
ax.set_ylabel("reward rs (eq. 5)")
ax.set_title("ilgm/SE1b-v0 (the sphere), seed 0: random actions and the CMA-ES baseline")
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(out / "gym_env_with_baseline.png", dpi=100)
print(out / "gym_env_with_baseline.png")
