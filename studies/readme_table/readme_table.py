"""The README's results table from the committed records: paper | `paper` profile |
`original` profile | `hybrid` profile | `mujoco` profile, one row per claim. Run from the
repository root:

    python studies/readme_table/readme_table.py   # prints the Markdown table
"""

from __future__ import annotations

import json
from pathlib import Path

HERE = Path(__file__).resolve().parents[2] / "docs" / "results"


def cell(r: dict | None) -> str:
    if r is None:
        return "not run"
    ci = r.get("ci95")
    interval = f" [{ci[0]:.3g}, {ci[1]:.3g}]" if ci and ci[0] is not None else ""
    verdict = {True: "**holds**", False: "does not hold"}.get(
        r.get("holds"), "reported / not judged"
    )
    return f"{r.get('measured_text')}{interval}: {verdict}"


def main() -> None:
    paper = json.loads((HERE / "paper" / "measurements.json").read_text())
    others = {
        name: {r["id"]: r for r in json.loads((HERE / name / "measurements.json").read_text())}
        for name in ("original", "hybrid", "mujoco")
    }
    print("| experiment | claim | paper | `paper` profile, 10 seeds [95% interval] | "
          "`original` profile, 10 seeds [95% interval] | "
          "`hybrid` profile, 10 seeds [95% interval] | "
          "`mujoco` profile (held in MuJoCo), 10 seeds [95% interval] |")  # fmt: skip
    print("|---|---|---|---|---|---|---|")
    for r in paper:
        said = str(r.get("paper") or "").replace("|", "/").replace("\n", " ")
        said = said if len(said) <= 60 else said[:60]
        print(f"| {r['experiment']} | {r['claim']} | {said} | {cell(r)} | "
              f"{cell(others['original'].get(r['id']))} | "
              f"{cell(others['hybrid'].get(r['id']))} | "
              f"{cell(others['mujoco'].get(r['id']))} |")  # fmt: skip


if __name__ == "__main__":
    main()
