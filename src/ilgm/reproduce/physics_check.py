"""The physics check of a reproduction (issue 12, `ilgm reproduce --physics`).

Per experiment:

- of the test trials our criterion calls successful (the experiment's main test, every seed:
  SE3 "hundred", SE4 "untrained100", else "test"), the share that hold in physics, with its
  Wilson 95% interval;
- of `n_random` random contact trials (plans drawn by the untrained learner in testing mode,
  as the ceiling diagnostic draws them, cycling through the experiment's test conditions;
  a trial counts once it touches the object), the 2x2 agreement of the criterion (eq. 5
  positive, a missed via point a failure under viaMiss = abort) with physics (held).

Written to ``OUT/physics.json``; the report shows it beside the paper's claims. A part of the
reproduction that uses the physics (``ilgm.physics``), so it lives here: the physics package
never imports the reproduction (issue 24, the layers).
"""

from __future__ import annotations

import json
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from ilgm.physics_engine.params import DEFAULT_PARAMS, LiftParams

PHYSICS_FILE = "physics.json"
RANDOM_SEED_KEY = 12  # the random contact trials' stream: SeedSequence(seed, spawn_key=(12,))
N_RANDOM = 1000


def _random_contacts(config, n: int, seed: int, params: LiftParams) -> list[tuple[bool, bool]]:
    """(criterion success, held) of n random contact trials under `config`."""
    from ilgm.experiments.conditions import make_learner
    from ilgm.motor import MotorSettings
    from ilgm.physics_engine.lift import lift_test
    from ilgm.reproduce.ceiling import ceiling_conditions, trial_as_tested
    from ilgm.trial import EvaluationParams

    conds = ceiling_conditions(config)
    learner = make_learner(config)
    stream = np.random.SeedSequence(seed, spawn_key=(RANDOM_SEED_KEY,))
    rng = np.random.Generator(np.random.PCG64(stream))
    ev_params = EvaluationParams.from_config(config)
    settings = MotorSettings.from_config(config)
    out: list[tuple[bool, bool]] = []
    draws = 0
    while len(out) < n and draws < 200 * n:
        cond = conds[draws % len(conds)]
        draws += 1
        plan = learner.plan(cond.affordance, rng, testing=True)
        ev, success = trial_as_tested(config, plan, cond, ev_params, settings)
        if not ev.trial.contacts:
            continue
        out.append(
            (success, lift_test(ev.trial.q_final, cond.scene, params, hand=ev.trial.hand).held)
        )
    return out


def _share(k: int, n: int) -> dict[str, Any]:
    from ilgm.analysis.intervals import wilson

    ci = wilson(k, n)
    return {
        "k": int(k),
        "n": int(n),
        "share": k / n if n else None,
        "ci95": None if ci is None else [float(ci[0]), float(ci[1])],
    }


def physics_of_reproduction(
    out: str | Path,
    *,
    n_random: int = N_RANDOM,
    params: LiftParams = DEFAULT_PARAMS,
    log: Callable[[str], None] = print,
) -> list[dict[str, Any]]:
    """The physics check of the reproduction in `out` (its run.json and run folders); writes
    and returns ``OUT/physics.json``'s records, one per experiment."""
    from ilgm.physics.run import agreement_table, lift_rows
    from ilgm.reproduce.ceiling_scope import MAIN_TEST
    from ilgm.session.api import load_run

    if n_random < 0:
        raise ValueError(f"n_random must be >= 0, got {n_random!r}")
    out = Path(out)
    meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    from ilgm.session.run_folder import is_run_folder

    runs: dict[str, list[dict[str, Any]]] = {}
    for r in meta["runs"]:  # the runs that ran (a failed one has no run folder)
        if is_run_folder(out / "runs" / r["folder"]):
            runs.setdefault(r["experiment"], []).append(r)
    records = []
    for exp, specs in runs.items():
        t0, c0 = time.perf_counter(), time.process_time()
        test = MAIN_TEST.get(exp, "test")
        held_rows = []
        for spec in specs:
            run_dir = out / "runs" / spec["folder"]
            if not (run_dir / "tests" / f"{test}.parquet").is_file():
                continue
            run = load_run(run_dir)
            rows = [r for r in run.test_log(test).to_pylist() if r["success"]]
            held_rows += lift_rows(run, rows, params)
        first = [s for s in specs if s["seed"] == min(x["seed"] for x in specs)]
        pairs: list[tuple[bool, bool]] = []
        for i, spec in enumerate(first):  # n_random split over the experiment's runs
            k = n_random // len(first) + (1 if i < n_random % len(first) else 0)
            cfg = load_run(out / "runs" / spec["folder"]).config
            pairs += _random_contacts(cfg, k, int(spec["seed"]), params)
        table = agreement_table([{"success": s, "held": h} for s, h in pairs])
        rec = {
            "experiment": exp,
            "test": test,
            "held_of_successes": _share(sum(r["held"] for r in held_rows), len(held_rows)),
            "random_contact_trials": len(pairs),
            "agreement": {
                "success_held": table[(True, True)],
                "success_dropped": table[(True, False)],
                "failure_held": table[(False, True)],
                "failure_dropped": table[(False, False)],
            },
            "agree": _share(table[(True, True)] + table[(False, False)], len(pairs)),
            "wall_s": round(time.perf_counter() - t0, 2),
            "cpu_s": round(time.process_time() - c0, 2),
        }
        records.append(rec)
        h = rec["held_of_successes"]
        log(
            f"physics {exp}: {h['k']} of {h['n']} criterion successes held; "
            f"{len(pairs)} random contact trials, agreement {table} ({rec['wall_s']} s)"
        )
    (out / PHYSICS_FILE).write_text(json.dumps(records, indent=1) + "\n", encoding="utf-8")
    return records


def load_physics(out: str | Path) -> list[dict[str, Any]]:
    """``OUT/physics.json``'s records, or [] when the reproduction has none."""
    path = Path(out) / PHYSICS_FILE
    if not path.is_file():
        return []
    return json.loads(path.read_text(encoding="utf-8"))


def physics_table_html(
    physics: Sequence[Mapping[str, Any]], records: Sequence[Mapping[str, Any]]
) -> str:
    """The report's table: per experiment the paper's success claim beside the held share
    and the agreement of criterion and physics over random contact trials."""
    from html import escape

    def pct(s: Mapping[str, Any]) -> str:
        if not s["n"]:
            return "no trials"
        lo, hi = s["ci95"]
        return f"{100 * s['share']:.0f}% ({s['k']} of {s['n']}) [{100 * lo:.0f}, {100 * hi:.0f}]"

    claims: dict[str, str] = {}
    for exp in {p["experiment"] for p in physics}:
        mine = [r for r in records if str(r.get("experiment", "")).lower() == exp]
        pick = (
            [r for r in mine if r["id"].endswith("pooled.success")]
            or [r for r in mine if ".success" in r["id"]]
            or [r for r in mine if ".stable" in r["id"]]
        )
        if pick:
            r = pick[0]
            claims[exp] = (
                f"{r.get('claim', '')} Paper: {r.get('paper', '')}. "
                f"Ours: {r.get('measured_text', '')}"
            )
    rows = [
        "<table><tr><th>experiment</th><th>the paper's claim (success)</th>"
        "<th>criterion successes held in physics [95%]</th><th>random contact trials</th>"
        "<th>success, held</th><th>success, dropped</th><th>failure, held</th>"
        "<th>failure, dropped</th><th>agreement [95%]</th></tr>"
    ]
    for p in physics:
        a = p["agreement"]
        rows.append(
            f"<tr><td>{escape(p['experiment'].upper())}</td>"
            f"<td>{escape(claims.get(p['experiment'], ''))}</td>"
            f"<td>{pct(p['held_of_successes'])}</td><td>{p['random_contact_trials']}</td>"
            f"<td>{a['success_held']}</td><td>{a['success_dropped']}</td>"
            f"<td>{a['failure_held']}</td><td>{a['failure_dropped']}</td>"
            f"<td>{pct(p['agree'])}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


__all__ = [
    "N_RANDOM",
    "PHYSICS_FILE",
    "load_physics",
    "physics_of_reproduction",
    "physics_table_html",
]
