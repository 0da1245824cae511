"""An ablation's result as the reader sees it: its table (Markdown, and HTML for the
reproduction report), its figure, and the ablations a reproduction folder holds. Apart from the
ablation itself (``ilgm.reproduce.ablation``), which runs reproductions, so that the
reproduction's report reads ablations without importing the code that runs it (no cycle)."""

from __future__ import annotations

import json
import math
from pathlib import Path

__all__ = ["figure", "html_table", "load_for_report", "markdown"]


def _cell(row: dict | None) -> str:
    if row is None:
        return "-"
    ci = row["ci95"]
    value = row["measured"]
    text = f"{value:.3g}" if isinstance(value, int | float) and math.isfinite(value) else "-"
    if ci:
        text += f" [{ci[0]:.3g}, {ci[1]:.3g}]"
    return text


def html_table(result: dict) -> str:
    """The ablation table as HTML (the reproduction report's "ablation" section)."""
    import html

    claims = result["claims"]
    first = next(iter(result["variants"].values()), {})
    paper = [first.get(c, {}).get("paper") for c in claims]
    head = "".join(f"<th>{html.escape(c)}</th>" for c in claims)
    rows = [f"<table><tr><th>variant</th>{head}</tr>"]
    given = "".join(f"<td>{p:g}</td>" if isinstance(p, int | float) else "<td>-</td>"
                    for p in paper)  # fmt: skip
    rows.append(f"<tr><td>the paper</td>{given}</tr>")
    for label, cells in result["variants"].items():
        row = "".join(f"<td>{html.escape(_cell(cells.get(c)))}</td>" for c in claims)
        rows.append(f"<tr><td>{html.escape(label)}</td>{row}</tr>")
    return "\n".join(rows) + "</table>"


def load_for_report(out: Path) -> list[dict]:
    """The ablations a reproduction folder holds for its report: ``OUT/ablation/*.json`` (an
    `ilgm ablate` folder's ablation.json, copied there under any name, with its figure beside
    it under the same stem as .png), each with ``figure`` set to that PNG's path relative to
    OUT when it exists."""
    found = []
    for p in sorted((Path(out) / "ablation").glob("*.json")):
        try:
            result = json.loads(p.read_text())
        except (OSError, ValueError):
            continue
        if not isinstance(result, dict) or "variants" not in result:
            continue
        png = p.with_suffix(".png")
        result["figure"] = f"ablation/{png.name}" if png.is_file() else None
        found.append(result)
    return found


def markdown(result: dict) -> str:
    """The ablation table: a row per variant, a column per key claim."""
    claims = result["claims"]
    head = "| variant | " + " | ".join(claims) + " |"
    lines = [
        f"Ablation from the `{result['base']}` profile, {result['seeds']} seeds, budget "
        f"{result['budget']}: each switch alone turned to the other profile's value.",
        "",
        head,
        "|" + "---|" * (len(claims) + 1),
    ]
    first = next(iter(result["variants"].values()), {})
    paper = [first.get(c, {}).get("paper") for c in claims]
    lines.append(
        "| the paper | "
        + " | ".join(f"{p:g}" if isinstance(p, int | float) else "-" for p in paper)
        + " |"
    )
    for label, rows in result["variants"].items():
        lines.append(f"| {label} | " + " | ".join(_cell(rows.get(c)) for c in claims) + " |")
    return "\n".join(lines) + "\n"


def figure(result: dict, path: Path) -> None:
    """A panel per key claim: each variant's value with its 95% interval, the base's value as
    a line, the paper's as a dashed line."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    claims = result["claims"]
    labels = list(result["variants"])
    fig, axes = plt.subplots(
        1, len(claims), figsize=(2.2 * len(claims) + 2, 0.32 * len(labels) + 1.8), sharey=True
    )
    axes = [axes] if len(claims) == 1 else list(axes)
    ys = range(len(labels))
    for ax, claim in zip(axes, claims, strict=True):
        for y, label in zip(ys, labels, strict=True):
            row = result["variants"][label].get(claim)
            if row is None or not isinstance(row["measured"], int | float):
                continue
            ci = row["ci95"] or (row["measured"], row["measured"])
            ax.plot(ci, (y, y), color="0.5", lw=2)
            ax.plot(row["measured"], y, "o", color="C0" if y else "k")
        base = result["variants"][labels[0]].get(claim)
        if base and isinstance(base["measured"], int | float):
            ax.axvline(base["measured"], color="k", lw=0.8)
        paper = base.get("paper") if base else None
        if isinstance(paper, int | float):
            ax.axvline(paper, color="C3", ls="--", lw=1, label="paper")
        ax.set_title(claim.replace("se", "SE", 1), fontsize=8)
        ax.tick_params(labelsize=7)
    axes[0].set_yticks(list(ys), labels, fontsize=7)
    axes[0].invert_yaxis()
    fig.suptitle(
        f"Each switch alone, from the {result['base']} profile ({result['seeds']} seeds; "
        "black line: the base, red dashed: the paper)",
        fontsize=9,
    )
    fig.tight_layout()
    from ilgm.viz.figures import save_figure

    save_figure(fig, path, dpi=120)  # atomic, closed
