"""Record the golden trials (run once, from the code the golden file is to pin):

    python tests/golden/record.py tests/golden/golden_trials.json

Per case, random plans from a fixed seed, keeping the first 9 successes, the first 11 other
trials that touched the object and the first 6 that did not (or fewer where a case has none):
308 plans or more, weighted toward the trials where the mechanics matter.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from cases import PARAMS, cases, random_plan, summary  # noqa: E402

from ilgm.trial import run_trial  # noqa: E402

QUOTA = {"success": 9, "contact": 11, "other": 6}
MAX_TRIES = 4000


def main(out: str) -> None:
    records = []
    for name, (scene, start, target, auto_palm) in cases().items():
        rng = np.random.default_rng([17, len(records)])
        kept = {k: 0 for k in QUOTA}
        for _ in range(MAX_TRIES):
            plan = random_plan(rng, auto_palm)
            ev = run_trial(
                plan,
                scene,
                reach_target=target,
                auto_palm=auto_palm,
                params=PARAMS,
                start_arm_deg=start,
            )
            kind = "success" if ev.success else ("contact" if ev.trial.contacts else "other")
            if kept[kind] >= QUOTA[kind]:
                continue
            kept[kind] += 1
            rec = {"case": name, "v": plan.v, "h": list(plan.h)}
            rec["r"] = None if plan.r is None else list(plan.r)
            rec.update(summary(ev))
            records.append(rec)
            if all(kept[k] >= QUOTA[k] for k in QUOTA):
                break
        print(name, kept, flush=True)
    Path(out).write_text(json.dumps({"records": records}, indent=0))
    print(len(records), "records ->", out)


if __name__ == "__main__":
    main(sys.argv[1])
