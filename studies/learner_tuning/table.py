"""The tuning rounds as one Markdown table (docs/results/mujoco/README.md prints it).

python studies/learner_tuning/table.py
"""

import json
import pathlib
from collections import defaultdict

import numpy as np

HERE = pathlib.Path(__file__).parent
PAPER = {"profile": "mujoco", "physicsTest": "both"}  # every variant's base

rows: dict[str, list] = defaultdict(list)
overrides: dict[str, dict] = {}
for path in sorted(HERE.glob("round*.jsonl")):
    for line in path.read_text().splitlines():
        r = json.loads(line)
        rows[r["variant"]].append(r)
        ov = {k: v for k, v in r["overrides"].items() if k not in PAPER}
        # round 6 wrote the cap as it was spelt then (exploration capped, exploitRandomness
        # x, default 0.2): on SE4, whose table has 1, it is training's Randomness x
        if ov.pop("exploration", None) == "capped":
            ov["Randomness"] = ov.pop("exploitRandomness", "0.2")
        overrides[r["variant"]] = ov

print(
    "| learner (beside `mujoco`, physicsTest both) | departures | validation score, of 100 "
    "(seeds 100 / 101 / 102) | mean | training, s of one core |"
)
print("|---|---|---|---|---|")
for name, rs in sorted(rows.items(), key=lambda kv: -np.mean([r["score"] for r in kv[1]])):
    rs.sort(key=lambda r: r["seed"])
    ov = overrides[name]
    text = ", ".join(f"{k} {v}" for k, v in ov.items()) or "Appendix 3's"
    scores = " / ".join(f"{r['score']:.0f}" for r in rs)
    cpu = " / ".join(f"{r['train_cpu_s']:.0f}" for r in rs)
    print(f"| {text} | {len(ov)} | {scores} | {np.mean([r['score'] for r in rs]):.1f} | {cpu} |")
