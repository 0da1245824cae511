"""SE4, the ceiling of a learner that learns nothing location-specific (issue 14). The learned
success at the nodes equals that between them (se4_nodes.py): whatever the learner stores, it
behaves as one distribution over plans for every location. Such a learner can do no better than
the single plan that succeeds at the most test locations. Here PLANS random plans (the
untrained learner's, testing mode, as `ilgm ceiling` draws them; duplicates dropped) are each
executed unchanged at the 100 untrained test locations and scored as a test scores them; the
per-plan share of locations is the ceiling of a location-independent learner (its best plan)
and the curve of the best k plans' union the ceiling of a small menu. Since 600 plans are a
small part of the plan space (V x 100 H x 350 R units), the best plans are then improved by
coordinate ascent: each layer's unit in turn replaced by every unit of that layer, the best
kept, two rounds. Run from the repository root:

    python studies/se4_learner/se4_fixed_plan.py     # writes se4_fixed_plan.json beside it
"""

import json
import pathlib
import time

import numpy as np

from ilgm.config import load_config
from ilgm.experiments.conditions import make_learner
from ilgm.motor import MotorPlan, MotorSettings
from ilgm.reproduce.ceiling import _success, ceiling_conditions
from ilgm.session.loop import make_streams
from ilgm.trial import EvaluationParams

PLANS = 600
ASCENT_STARTS = 3  # the best random plans improved by coordinate ascent
ASCENT_ROUNDS = 2
SIM_LEARNER = {
    "profile": "paper",
    "costModel": "simulator",
    "hpLearning": "alone",
    "contactRepeats": "30",
    "testChoice": "fires",
    "se4Coding": "nearest",
    "viaMiss": "abort",
}
VARIANTS = {
    "paper": {"profile": "paper"},
    "paper + costModel=simulator, the simulator's learner": SIM_LEARNER,
    "original": {"profile": "original"},
}
HERE = pathlib.Path(__file__).parent


def _unit_plan(learner, v: int, h: int, r: int) -> MotorPlan:
    # The plan the learner's units (v, h, r) stand for (Step 8, eq. 15).
    hv, rv = learner._H.value(h), learner._R.value(r)
    return MotorPlan(float(learner._V.value(v)[0]), tuple(map(float, hv)), tuple(map(float, rv)))


def ascent(config, learner, tests, params, settings, start) -> tuple[list[int], float, int]:
    """Coordinate ascent over (v, h, r) from ``start``: the share of test locations where the
    plan succeeds, maximised one layer at a time. Returns the plan, its share, trials run."""
    sizes = (learner._V.size, learner._H.size, learner._R.size)
    best = list(start)
    trials = 0

    def share(key):
        nonlocal trials
        trials += len(tests)
        plan = _unit_plan(learner, *key)
        return sum(_success(config, plan, c, params, settings) for c in tests) / len(tests)

    best_share = share(best)
    for _ in range(ASCENT_ROUNDS):
        for layer in (2, 1, 0):
            for u in range(sizes[layer]):
                if u == best[layer]:
                    continue
                key = list(best)
                key[layer] = u
                s = share(key)
                if s > best_share:
                    best, best_share = key, s
    return best, best_share, trials


def plan_matrix(overrides: dict, plans: int = PLANS, seed: int = 0) -> dict:
    config = load_config("se4", overrides)
    tests = ceiling_conditions(config)
    learner = make_learner(config)
    rng = make_streams(seed, ("test",))["test"]
    params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    seen, rows, keys = set(), [], []
    for i in range(plans):
        plan = learner.plan(tests[i % len(tests)].affordance, rng, testing=True)
        key = (plan.v_index, plan.h_index, plan.r_index)
        if key in seen:
            continue
        seen.add(key)
        keys.append([int(k) if k is not None else -1 for k in key])
        rows.append([_success(config, plan, c, params, settings) for c in tests])
    ok = np.array(rows, dtype=bool)  # plans x locations
    share = ok.mean(axis=1)
    order = np.argsort(-share)
    # Greedy menu: the k plans whose union covers the most locations.
    covered = np.zeros(ok.shape[1], dtype=bool)
    menu = []
    for _ in range(10):
        gain = (ok & ~covered).sum(axis=1)
        j = int(np.argmax(gain))
        covered |= ok[j]
        menu.append(int(covered.sum()))
    return {
        "overrides": overrides,
        "plans": int(ok.shape[0]),
        "locations": int(ok.shape[1]),
        "mean_share": float(share.mean()),
        "best_share": float(share[order[0]]),
        "top10_shares": [float(share[j]) for j in order[:10]],
        "top10_plans": [keys[j] for j in order[:10]],
        "plans_with_share_at_least": {
            str(t): int((share >= t).sum()) for t in (0.1, 0.3, 0.5, 0.7, 0.85)
        },
        "greedy_menu_coverage": menu,
        "locations_with_any": int(ok.any(axis=0).sum()),
        "ascent": [
            dict(
                zip(
                    ("plan", "share", "trials"),
                    ascent(config, learner, tests, params, settings, keys[j]),
                    strict=True,
                )
            )
            for j in order[:ASCENT_STARTS]
        ],
    }


if __name__ == "__main__":
    t0 = time.time()
    out = {"plans_drawn": PLANS, "variants": {}}
    for name, ov in VARIANTS.items():
        r = plan_matrix(ov)
        r["s"] = time.time() - t0
        out["variants"][name] = r
        print(
            name,
            {
                k: r[k]
                for k in (
                    "plans",
                    "mean_share",
                    "best_share",
                    "top10_shares",
                    "plans_with_share_at_least",
                    "greedy_menu_coverage",
                    "ascent",
                )
            },
            flush=True,
        )
        (HERE / "se4_fixed_plan.json").write_text(json.dumps(out, indent=1) + "\n")
    out["wall_s"] = time.time() - t0
    (HERE / "se4_fixed_plan.json").write_text(json.dumps(out, indent=1) + "\n")
