"""docs/results/physics.md's tables from the physics.json of each profile's reproduction
(copied here into paper/ and original/): python studies/physics_table/make_table.py"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parents[2] / "docs" / "results" / "physics"


def pct(s: dict) -> str:
    if not s["n"]:
        return "no successes"
    lo, hi = s["ci95"]
    return f"{100 * s['share']:.1f}% ({s['k']} of {s['n']}) [{100 * lo:.1f}, {100 * hi:.1f}]"


def table(records: list[dict]) -> str:
    lines = [
        "| experiment | criterion successes held in physics [95%] | random contact trials | "
        "success, held | success, dropped | failure, held | failure, dropped | agreement [95%] |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for r in records:
        a = r["agreement"]
        lines.append(
            f"| {r['experiment'].upper()} | {pct(r['held_of_successes'])} | "
            f"{r['random_contact_trials']} | {a['success_held']} | {a['success_dropped']} | "
            f"{a['failure_held']} | {a['failure_dropped']} | {pct(r['agree'])} |"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    for profile in ("paper", "original"):
        path = HERE / profile / "physics.json"
        if path.is_file():
            print(f"### `{profile}` profile\n\n{table(json.loads(path.read_text()))}\n")
