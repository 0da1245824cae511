"""docs/results/baselines.md's table and figure from the `ilgm baselines` folders in
docs/results/baselines/<experiment>/ (their results.json): every experiment's rows in one
table (markdown, printed) and one learning-curve figure (docs/results/baselines/curves.png).

    python studies/baselines_table/baselines_report.py
"""

from __future__ import annotations

import json
from pathlib import Path

from ilgm.baselines.plot import plot_curves
from ilgm.baselines.table import markdown_table, summary_rows

HERE = Path(__file__).resolve().parents[2] / "docs" / "results" / "baselines"
ORDER = ("se1b", "se2a", "se2b", "se3", "se4")


def main() -> None:
    records = []
    for exp in ORDER:
        p = HERE / exp / "results.json"
        if p.is_file():
            records += json.loads(p.read_text())
    print(markdown_table(summary_rows(records)))
    plot_curves(records, HERE / "curves.png")


if __name__ == "__main__":
    main()
