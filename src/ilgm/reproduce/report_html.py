"""The parts of report.html: the page's style, the claims table and each experiment's links
into it, a figure with the paper's caption and ours, the runs' table, the ceiling's table, the
links to the causes and the timing line; every value HTML-escaped (``_e``)."""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ilgm.reproduce.base import Figure
from ilgm.reproduce.report_text import CAUSE_NAMES, CAUSES


def _e(x: Any) -> str:
    return html.escape("" if x is None else str(x))


def _measured(rec: Mapping[str, Any]) -> str:
    if rec["measured"] is None:
        return "—"
    text = rec.get("measured_text") or f"{rec['measured']:.3g}"
    ci = rec.get("ci95")
    if ci:
        text += f" (95% CI {ci[0]:.3g} to {ci[1]:.3g})"
    return text


def _holds(rec: Mapping[str, Any]) -> tuple[str, str]:
    h = rec["holds"]
    if h is True:
        return "holds", "yes"
    if h is False:
        return "does not hold", "no"
    if rec.get("note") and ("not evaluat" in rec["note"] or "not judged" in rec["note"]):
        return "not evaluated", "na"
    return "reported only", "info"


_STYLE = """
body { font-family: system-ui, -apple-system, Segoe UI, sans-serif; margin: 1.5em auto;
       max-width: 1250px; padding: 0 1em; color: #222; line-height: 1.45; }
h1 { font-size: 1.6em; } h2 { margin-top: 2em; border-bottom: 1px solid #ccc; }
table { border-collapse: collapse; width: 100%; font-size: 0.86em; }
th, td { border: 1px solid #ddd; padding: 4px 6px; vertical-align: top; text-align: left; }
th { background: #f3f3f3; position: sticky; top: 0; }
.yes { background: #e3f4e1; } .no { background: #fbe3e0; } .na { background: #eeeeee; }
.info { background: #eef3fb; }
.badge { font-weight: 600; white-space: nowrap; padding: 0 3px; }
nav#contents { background: #f7f7f7; border: 1px solid #ddd; padding: 0.2em 1em 0.6em; }
nav#contents h2 { margin-top: 0.4em; border: none; } nav ol { margin: 0.2em 0; }
ul.claims li { margin-bottom: 0.2em; }
figure { margin: 1.2em 0; padding: 0.6em; border: 1px solid #ddd; background: #fcfcfc; }
figure img { max-width: 100%; height: auto; display: block; margin: 0 auto; }
figcaption { font-size: 0.9em; margin-top: 0.5em; }
q { font-style: italic; }
.meta { font-size: 0.9em; color: #444; } .warn { background: #fff6d6; padding: 0.6em;
       border: 1px solid #e6cf73; }
li { margin-bottom: 0.5em; }
code { background: #f3f3f3; padding: 0 3px; }
"""


def _table(records: Sequence[Mapping[str, Any]]) -> str:
    """The one claims table; each row has the id ``claim-<id>`` the sections link to, and
    its experiment links to that experiment's section."""
    rows = []
    for r in records:
        word, cls = _holds(r)
        note = f"<br><small>{_e(r['note'])}</small>" if r.get("note") else ""
        sec = _section_id(r["experiment"])
        rows.append(
            f"<tr class='{cls}' id='claim-{_e(r['id'])}'><td><a href='#{sec}'>"
            f"{_e(r['experiment'])}</a></td>"
            f"<td>{_e(r['claim'])}<br><small><code>{_e(r['id'])}</code></small></td>"
            f"<td>{_e(r['paper'])}</td><td>{_e(_measured(r))}</td><td>{_e(r['unit'])}</td>"
            f"<td><small>{_e(r['rule'])}</small>{note}</td>"
            f"<td class='badge'>{_e(word)}</td></tr>"
        )
    return (
        "<table><thead><tr><th>experiment</th><th>claim</th><th>paper</th>"
        "<th>this run</th><th>unit</th><th>rule</th><th>holds</th></tr></thead><tbody>"
        + "".join(rows)
        + "</tbody></table>"
    )


def _section_id(experiment: str) -> str:
    # "SE1b" -> "se1b"; the SE3a/SE3b comparison has its own section
    e = experiment.lower()
    return "se3-comparison" if "/" in e else e


def _claim_links(records: Sequence[Mapping[str, Any]]) -> str:
    """An experiment's claims as links into the claims table, each with its verdict."""
    items = []
    for r in records:
        word, cls = _holds(r)
        items.append(
            f"<li><a href='#claim-{_e(r['id'])}'>{_e(r['claim'])}</a> "
            f"<span class='badge {cls}'>{_e(word)}</span>: {_e(_measured(r))}</li>"
        )
    return "<ul class='claims'>" + "".join(items) + "</ul>"


def _figure_number(f: Figure) -> tuple[float, str]:
    # Figures in the paper's order: by the number in their id (fig3, fig4a, fig12b ...).
    # Figures of ours without a number in the paper (se4_offgrid) come last.
    digits = "".join(ch for ch in f.id if ch.isdigit()) if f.id.startswith("fig") else ""
    return (float(digits) if digits else math.inf, f.id)


def _figure(f: Figure, seed: int | None, root: Path | None = None) -> str:
    cap = f"<b>Paper:</b> <q>{_e(f.caption)}</q><br>" if f.caption else ""
    src = f"Drawn from seed {seed} (the first seed)." if seed is not None else ""
    # Only under figures whose panels are rendered grasps (it stood under curves and maps too)
    from ilgm.viz.figures import has_grasp_panels

    if src and root is not None and has_grasp_panels(root / f.path):
        src = src[:-1] + (
            "; each rendered grasp's panel names its seed, test log and trial "
            "(<code>ilgm show RUN --test NAME --trial N</code> draws it again)."
        )
    if f.drawn_from:
        src = f"Drawn from {f.drawn_from}."
    return (
        f"<figure id='{_e(f.id)}'><img src='{_e(f.path)}' alt='{_e(f.title)}' "
        f"loading='eager'><figcaption><b>{_e(f.title)}</b> "
        f"(<a href='{_e(f.path)}'>{_e(f.path)}</a>)<br>{cap}<b>This run:</b> "
        f"{_e(f.seen)}<br><small>{src}</small></figcaption></figure>"
    )


def _runs_table(meta: Mapping[str, Any]) -> str:
    rows = []
    for o in meta.get("outcomes", []):
        succ = o.get("train_success")
        succ_s = "—" if succ is None or not math.isfinite(succ) else f"{100 * succ:.1f}%"
        status = "ok" if o["ok"] else f"failed: {(o.get('error') or '').splitlines()[0]}"
        rows.append(
            f"<tr><td><a href='runs/{_e(o['folder'])}/run.json'>runs/{_e(o['folder'])}"
            f"</a></td><td>{o['trials']}</td><td>{succ_s}</td>"
            f"<td>{o['train_s']:.1f}</td><td>{o['test_s']:.1f}</td>"
            f"<td>{_e(status)}</td></tr>"
        )
    return (
        "<table><thead><tr><th>run folder</th><th>training trials</th>"
        "<th>success while training</th><th>train s</th><th>test s</th><th>status</th>"
        "</tr></thead><tbody>" + "".join(rows) + "</tbody></table>"
    )


CEILING_TEXT = (
    "<p>Per run (pooled over its test conditions): the success density of plans drawn "
    "uniformly over the learner's units (the untrained learner, tested), the share of test "
    "conditions where some of those plans succeeds, for SE4 where some plan also succeeds "
    "unchanged at every training node next to the test location, and the learned test success "
    "(all seeds' main test) with its share of conditions with a success. Learned success near "
    "the random density means nothing condition-specific was learned; a condition no random "
    "plan grasps is a limit of the body and the criterion (<code>ilgm ceiling</code>, "
    "docs/decisions.md 'The ceiling diagnostic').</p>"
)


def _ceiling_table(ceilings: Sequence[Any]) -> str:
    from ilgm.reproduce.ceiling import format_share as _pct

    rows = [
        "<table><tr><th>run</th><th>conditions</th><th>random plans a condition</th>"
        "<th>random-plan density</th><th>conditions with a successful plan</th>"
        "<th>... also at every neighbouring node (SE4)</th><th>learned test success</th>"
        "<th>conditions with a learned success</th></tr>"
    ]
    for c in ceilings:
        s = c.summary()
        rows.append(
            f"<tr><td>{_e(c.experiment)}</td><td>{len(c.conditions)}</td><td>{c.plans}</td>"
            f"<td>{_pct(s['random_density'])}</td><td>{_pct(s['some_plan'])}</td>"
            f"<td>{_pct(s.get('some_robust_plan'))}</td><td>{_pct(s.get('learned'))}</td>"
            f"<td>{_pct(s.get('learned_conditions'))}</td></tr>"
        )
    rows.append("</table>")
    return "\n".join(rows)


def _cause_links(keys: Sequence[str]) -> str:
    return ", ".join(
        f"<a href='#cause-{_e(k)}'>{_e(CAUSE_NAMES.get(k, k))}</a>" for k in keys if k in CAUSES
    )


def _timing(meta: Mapping[str, Any]) -> str:
    """Wall time with the one-time compile apart from the runs (they load it from the cache)."""
    stages = meta.get("stages_s") or {}
    bits = [f"wall time {meta.get('wall_s', float('nan')):.1f} s"]
    if meta.get("compile_s") is not None:
        c = float(meta["compile_s"])
        bits.append(
            f"of which the one-time compile of the kernels {c:.1f} s, apart from training"
            if c > 0
            else "the kernels were compiled already (cached): no compile time"
        )
    if stages.get("runs") is not None:
        bits.append(f"the runs {stages['runs']:.1f} s")
    return "; ".join(bits)
