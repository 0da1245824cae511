"""Of each physics-judged test of a reproduction, how many trials are grips, lifted, both?
(issue 29, item 1: the six-direction verdict reported beside the lift test's for every
physics-judged claim.)

    python studies/physics_test/grip_share.py REPRODUCTION_FOLDER [--markdown]

Reads every run's test logs (runs/*/tests/*.parquet: the columns `lifted`, `grip`, `success`)
and pools them over seeds by run and test: the trials, the lifted ones (the lift test), the
grips (the six-direction test), the successes (what the profile's `physicsTest` counts), and
the lifted trials that are not grips (supports: carried through the lift and shake, dropped
with the load along some direction). Prints a table; nothing is written.
"""

import glob
import sys
from collections import defaultdict
from pathlib import Path

import pyarrow.parquet as pq

root = Path(sys.argv[1])
rows = defaultdict(lambda: [0, 0, 0, 0, 0, set()])
for f in sorted(glob.glob(str(root / "runs" / "*" / "tests" / "*.parquet"))):
    run = Path(f).parents[1].name
    key, seed = run.rsplit("-seed", 1)
    t = pq.read_table(f, columns=["lifted", "grip", "success"]).to_pydict()
    r = rows[(key, Path(f).stem)]
    for lifted, grip, success in zip(t["lifted"], t["grip"], t["success"], strict=True):
        r[0] += 1
        r[1] += bool(lifted)
        r[2] += bool(grip)
        r[3] += bool(success)
        r[4] += bool(lifted) and not bool(grip)
    r[5].add(int(seed))
print("| run | test | seeds | trials | lifted | grips | successes | lifted, not grips |")
print("|---|---|---|---|---|---|---|---|")
for (key, test), (n, lifted, grip, success, support, seeds) in sorted(rows.items()):
    share = f"{support} ({support / lifted:.0%} of lifted)" if lifted else "0"
    print(f"| {key} | {test} | {len(seeds)} | {n} | {lifted} | {grip} | {success} | {share} |")
