"""The comparison in a reproduction's report: ``OUT/baselines/<name>/results.json`` (an
`ilgm baselines` output folder copied in, with its curves.png), read by the report writer
(no gymnasium or torch import: the records are plain data)."""

from __future__ import annotations

import html
import json
from pathlib import Path
from typing import Any

from ilgm.baselines.table import fmt, summary_rows

__all__ = ["html_table", "load_for_report"]


def load_for_report(out: Path) -> list[dict[str, Any]]:
    """Per folder of ``OUT/baselines``: its name, its table rows and its figure (relative to
    OUT, None when absent). A folder whose results.json does not read is left out."""
    found = []
    for p in sorted((Path(out) / "baselines").glob("*/results.json")):
        try:
            records = json.loads(p.read_text())
            rows = summary_rows(records)
        except (OSError, ValueError, KeyError, TypeError):
            continue
        png = p.with_name("curves.png")
        figure = f"baselines/{p.parent.name}/curves.png" if png.is_file() else None
        found.append({"name": p.parent.name, "rows": rows, "figure": figure})
    return found


def html_table(rows: list[dict[str, Any]]) -> str:
    """The rows as an HTML table: final success [95% interval] and the repertoire."""
    head = (
        "<tr><th>experiment</th><th>task</th><th>learner</th><th>seeds x trials</th>"
        "<th>final test success [95% interval]</th><th>classes / seed (pooled)</th>"
        "<th>digit sets / seed</th><th>class entropy (bits)</th>"
        "<th>approach spread (deg)</th></tr>"
    )
    body = []
    for r in rows:
        cells = (
            r["experiment"].upper(),
            r["task_profile"],
            r["learner"],
            f"{r['seeds']} x {r['trials']}",
            f"{r['final_success']:.3f} [{fmt(r['ci_low'], 3)}, {fmt(r['ci_high'], 3)}]",
            f"{r['classes']:.1f} ({r['classes_pooled']})",
            f"{r['digit_sets']:.1f}",
            fmt(r["class_entropy_bits"], 2),
            fmt(r["approach_spread_deg"], 1),
        )
        body.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in cells) + "</tr>")
    return "<table>" + head + "".join(body) + "</table>"
