"""Learning trials per second by process CPU time, per scene, for A/B runs on a noisy machine
(docs/benchmarks.md): `ilgm.bench`'s loop, 300 warm-up steps, then the best of 5 passes of
1,000 steps. Usage: python studies/benchmarks/benchmarks_speed.py se1a,se2a,se4"""

import sys
import time

from ilgm.bench import _Loop
from ilgm.config import load_config
from ilgm.trial import run_trial

out = {}
for scene in sys.argv[1].split(","):
    loop = _Loop(load_config(scene), run_trial)
    for _ in range(300):
        loop.step()
    best = float("inf")
    for _ in range(5):
        t = time.process_time()
        for _ in range(1000):
            loop.step()
        best = min(best, time.process_time() - t)
    out[scene] = round(1000 / best)
print(out)
