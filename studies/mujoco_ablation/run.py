"""Which of the `mujoco` learner's levers carries which share of SE4's gain (issue 31,
item 3)? `ilgm ablate` from the `mujoco` profile: each learner switch the profile sets apart
turned back alone to Appendix 3's value, and all of them at once (Appendix 3's learner), SE4
at the paper's budget, 3 seeds (0-2), each a reproduction of its own in OUT/<variant>.

    python studies/mujoco_ablation/run.py [OUT] [--jobs 1]   # goes on where an earlier run stopped
"""

import sys

from ilgm.reproduce.ablation import ablate

LEVERS = ("layerActivation", "rewardAggregate", "testChoice", "exploration")

if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if not a.startswith("--")]
    jobs = int(sys.argv[sys.argv.index("--jobs") + 1]) if "--jobs" in sys.argv else 1
    out = args[0] if args and not args[0].isdigit() else "/tmp/abl_mujoco"
    ablate(out, base="mujoco", seeds=3, only=("se4",), switches=LEVERS, jobs=jobs, resume=True)
