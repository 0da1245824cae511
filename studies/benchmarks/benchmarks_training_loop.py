"""TrainingLoop's learning trials per second by process CPU time (se1b, se2a, se4): 300
warm-up steps, then the best of 3 passes of 2,000. For A/B runs of two trees (docs/benchmarks.md),
e.g. PYTHONPATH=/tmp/worktree/src python studies/benchmarks/benchmarks_training_loop.py,
alternated with main."""

import time

import ilgm.session.loop as loop_module
from ilgm.config import load_config
from ilgm.session.loop import TrainingLoop

out = {}
for scene in ("se1b", "se2a", "se4"):
    loop = TrainingLoop(load_config(scene, {"MAXBABBLE": "100000"}))
    for _ in range(300):
        loop.step()
    best = float("inf")
    for _ in range(3):
        t = time.process_time()
        for _ in range(2000):
            loop.step()
        best = min(best, time.process_time() - t)
    out[scene] = round(2000 / best)
print(loop_module.__file__, out)
