"""report.html: a self-contained page (inline style, no script, figures as relative PNG paths
beside it): a table of contents, one table of the claims (paper versus this run, holds or not),
where we differ and why (the causes written once, linked from each difference), and the
experiments in the paper's order, each with its claims linked and its figures beside the
paper's captions.

The sentences on results are generated from the records; the only fixed prose is what the code
itself knows: the decisions in docs/decisions.md that bear on each experiment.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ilgm.reproduce.base import Experiment, Figure
from ilgm.reproduce.specs import Budget

__all__ = [
    "CAUSES",
    "causes_for",
    "differences",
    "differences_text",
    "observations",
    "write_report",
]

# What the code knows of its own departures from the paper (docs/decisions.md), by topic.
CAUSES: dict[str, str] = {
    "budget": "This reproduction trained with {budget}; the paper's claims are about models "
    "trained with its full budgets (Appendix 3), and fewer trials leave the distributions "
    "closer to uniform.",
    "noise": "Counts out of 10 test trials carry binomial noise of about ±1.5 (one standard "
    "deviation at a rate of 0.5): the Wilson interval of 6 of 10 runs from 3.1 to 8.3, and a "
    "claim holds only if the paper's count lies inside ours (--seeds K pools more trials and "
    "counts the spread between seeds).",
    "table": "The SE2 table is ours (the paper does not describe it): a board 600 x 600 x 40 "
    "centred on the object; with the table below the object the arm starts from a rest posture "
    "with the hand above the board's near edge, and any arm or hand segment in the board is a "
    "collision (rs_neg) (docs/decisions.md, 'The SE2 table').",
    "beta": "The cost's weights are ours (the paper gives the form of E, not its weights): the "
    "slip term beta = 0.1 per radian summed over contacts, alpha = 0.5; a larger beta rejects "
    "more grasps, a smaller one accepts contact sets that push tangentially "
    "(docs/decisions.md, 'beta').",
    "push": "Contact forces push along the direction the contact point moves when its whole "
    'digit flexes (D1, PUSH_MODEL "digit"); the original simulator used the segment\'s own '
    "joint only. This decides which contact sets are stable, hence which classes are learned "
    "(docs/decisions.md, 'D1, push directions').",
    "solve": "E_min is the exact minimum of eq. 4 over the force magnitudes (a convex program), "
    "where the original hill-climbed to a good-enough cost: marginal grasps fare differently.",
    "weights": "Initial weights are uniform with each source unit's outgoing weights of unit "
    "length (columns), where the original normalised rows and used a softmax; with the paper's "
    "linear normalisation this lets successes shape the distribution within the budget "
    "(docs/decisions.md, 'Initial weights').",
    "classes": "Grasp classes follow D14: power whenever the palm (real or virtual, D10) is a "
    "contact; a lateral pinch needs the thumb and the index only, the index touching with its "
    "side (normal within 45° of the hand's transverse axis).",
    "dowel": "The dowel is the original's (radius 100, length 700); the hand starts horizontal, "
    "palm down; the orientation difference is that of the across-knuckles axis and the dowel in "
    "the frontal plane, over transport and approach; 'constant' means within 15°.",
    "lockman": "Lockman et al.'s criterion is modelled as a stable grasp or a finger with both "
    "phalanges on the dowel (D14); the paper does not say how it applied it to the model.",
    "location": "SE4's grid (PAR and MER -45..45, radius 1100) and the half-step shift of the "
    "test locations are ours; the paper shows the grid only in Fig. 13a.",
}

_TOPICS: tuple[tuple[str, tuple[str, ...]], ...] = (
    ("se1a.", ("weights",)),
    ("se1b.", ("beta", "push", "solve", "classes", "weights")),
    ("se2", ("table", "beta", "push", "classes")),
    ("se3a.ten.", ("noise", "beta", "push", "lockman", "dowel")),
    ("se3a.", ("beta", "push", "dowel")),
    ("se3b.", ("beta", "push", "dowel")),
    ("se3.", ("dowel", "weights")),
    ("se4.", ("location", "beta", "push")),
)


def cause_topics(record_id: str, budget: Budget) -> list[str]:
    """The keys of ``CAUSES`` that bear on a claim, most likely first."""
    topics: list[str] = []
    if budget.scale < 1.0:
        topics.append("budget")
    for prefix, ts in _TOPICS:
        if record_id.startswith(prefix):
            topics += [t for t in ts if t not in topics]
            break
    return topics


def causes_for(record_id: str, budget: Budget) -> list[str]:
    """The known departures that bear on a claim, most likely first."""
    return [CAUSES[t].format(budget=budget.describe()) for t in cause_topics(record_id, budget)]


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


def _value(records: Sequence[Mapping[str, Any]], rid: str) -> float | None:
    for r in records:
        if r["id"] == rid:
            return r["measured"]
    return None


def _rates(records, crit: str) -> str:
    vals = [_value(records, f"se3a.hundred.{crit}.{t}") for t in ("0", "45", "90")]
    return ", ".join("—" if v is None else f"{v:.2f}" for v in vals)


def _group_hint(exp: str, rs: Sequence[Mapping[str, Any]], records) -> str | None:
    """One sentence from the data on what the failing claims' numbers say together."""
    ids = {r["id"] for r in rs}
    if exp == "SE1b" and any(i.endswith(".two_digit_rare") for i in ids):
        d = next((r for r in records if r["id"] == "se1b.pooled.two_digit_rare"), rs[0])
        det = d.get("details") or {}
        m, three = det.get("n_two", 0) or 0, det.get("n_three_plus", 0) or 0
        return (
            f"Precision-type grips are few and mostly two-digit (pooled: {m:.3g} with two "
            f"digits, {three:.3g} with three or more): two contacts (thumb and index, or two "
            "fingertips) pass our stability criterion more often than three or more."
        )
    if exp == "SE3a" and any(i.startswith(("se3a.ten.", "se3a.hundred.")) for i in ids):
        return (
            f"Over 100 trials per orientation (0°, 45°, 90°) the stable rates are "
            f"{_rates(records, 'stable')} (paper 0.6, 0, 0.4) and the Lockman rates "
            f"{_rates(records, 'lockman')} (paper 0.8, 0.7, 0.5)."
        )
    if exp == "SE3a/SE3b":
        end = next((r for r in records if r["id"] == "se3.fig9b.end"), None)
        rob = next((r for r in records if r["id"] == "se3.robust"), None)
        bits = []
        if end and end["measured"] is not None:
            d = end["details"]
            bits.append(f"mismatch at contact off {d.get('off', 0):.2f}, on {d.get('on', 0):.2f}")
        if rob and rob["measured"] is not None:
            d = rob["details"]
            bits.append(f"stable success off {d.get('off', 0):.2f}, on {d.get('on', 0):.2f}")
        v90 = _value(records, "se3b.success.90")
        if v90 is not None:
            bits.append(f"SE3b's stable success on the vertical dowel {v90:.2f}")
        if bits:
            return "The affordance-on model does not do better here: " + "; ".join(bits) + "."
    if exp == "SE3b" and "se3b.supination_both" in ids:
        r = next(r for r in rs if r["id"] == "se3b.supination_both")
        d = r["details"] or {}
        return (
            f"On the horizontal dowel {d.get('n_supinated') or 0:.3g} successful grasps end "
            f"supinated and {d.get('n_pronated') or 0:.3g} pronated: one of the two postures "
            "of Fig. 10 A1/A2 is not shown to be learned."
        )
    if exp == "SE4" and "se4.generalization" in ids:
        r = next(r for r in rs if r["id"] == "se4.generalization")
        d = r["details"] or {}
        return (
            f"{r['measured']:.3g} of 100 untrained locations grasped (inside the training "
            f"patch {d.get('inside', 0):.3g} of {d.get('n_inside', 0):.3g})."
        )
    return None


def differences(records: Sequence[Mapping[str, Any]], budget: Budget) -> list[dict[str, Any]]:
    """ "Where we differ and why", one entry per experiment with claims that do not hold:
    ``items`` (each claim, paper versus this run), ``hint`` (what the numbers say together,
    generated) and ``causes`` (the departures of ours that bear on them, docs/decisions.md)."""
    groups: dict[str, list[Mapping[str, Any]]] = {}
    for r in records:
        if r["holds"] is False:
            groups.setdefault(r["experiment"], []).append(r)
    out = []
    for exp, rs in groups.items():
        items = []
        for r in rs:
            ci = f", 95% CI {r['ci95'][0]:.3g} to {r['ci95'][1]:.3g}" if r.get("ci95") else ""
            items.append(
                f"{r['claim']} Paper: {r['paper']}; this run: "
                f"{r.get('measured_text') or r['measured']}{ci}."
            )
        out.append(
            {
                "experiment": exp,
                "items": items,
                "hint": _group_hint(exp, rs, records),
                "causes": causes_for(rs[0]["id"], budget)[:4],
                "cause_keys": cause_topics(rs[0]["id"], budget)[:4],
                "ids": [r["id"] for r in rs],
            }
        )
    return out


def differences_text(records: Sequence[Mapping[str, Any]], budget: Budget) -> list[str]:
    """``differences`` as one plain-text paragraph per experiment."""
    return [
        f"{g['experiment']}: "
        + " ".join(g["items"])
        + (f" {g['hint']}" if g["hint"] else "")
        + (" What we think causes it: " + " ".join(g["causes"]) if g["causes"] else "")
        for g in differences(records, budget)
    ]


def observations(records: Sequence[Mapping[str, Any]]) -> list[str]:
    """Sentences on values without a claim that bear on the differences (generated)."""
    out = []
    single = [r for r in records if r["id"].endswith(".single_digit") and r["measured"] is not None]
    many = [r for r in single if r["measured"] > 0.2]
    if many:
        out.append(
            "Single-digit grasps: "
            + "; ".join(
                f"{r['experiment']} {r.get('measured_text') or r['measured']}" for r in many
            )
            + " of the successful test grasps involve one digit only (the palm and the thumb "
            "tip, or the two phalanges of one finger on an edge). Our stability criterion (eq. "
            "4 with the forces' directions fixed by the hand, D1) accepts them; the paper's "
            "figures show grasps of two to five digits. A palm plus one digit counts as a power "
            "grasp (D14), so they weigh on every class count above."
        )
    pulls = [
        r
        for r in records
        if r["id"].endswith(".pulling_contact")
        and r["measured"] is not None
        and r["measured"] > 0.1
    ]
    if pulls:
        out.append(
            "Pulling contacts: "
            + "; ".join(
                f"{r['experiment']} {r.get('measured_text') or r['measured']}" for r in pulls
            )
            + " of the successful test grasps have a contact whose push direction points out "
            "of the object (d . N < 0: a force it could only apply by pulling), e.g. the back "
            "of the hand against the object opposed by a thumb tip. In eq. 1 as implemented, "
            "F_net = sum f (d . N) N with f >= f_min, such a contact balances a pushing one; the "
            "paper's slip condition (eq. 3) would reject any force outside the friction cone, "
            "but here it is the soft term beta acos(d . N) with beta = 0.1, which costs a "
            "pulling contact at most 0.31. We read this as a defect of our stability model (a "
            "contact should be required to push, d . N > 0), not as the paper's; it inflates "
            "the power class and the success rates."
        )
    rates = [
        r
        for r in records
        if r["id"].endswith(".success") and r["measured"] is not None and r["id"].count(".") <= 2
    ]
    if rates:
        out.append(
            "Test success rates after training: "
            + "; ".join(f"{r['id'].rsplit('.', 1)[0]} {r['measured']:.2f}" for r in rates)
            + ". The paper "
            "gives none (but SE4's 85/100); the classes and positions above are measured on "
            "these successful test grasps, so a low rate leaves them on few grasps."
        )
    return out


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


# Where each cause's paragraph stands (written once) and its short name in the links.
CAUSE_NAMES: dict[str, str] = {
    "budget": "reduced budget",
    "noise": "ten-trial noise",
    "table": "the SE2 table",
    "beta": "the cost's weights (beta)",
    "push": "push directions (D1)",
    "solve": "the exact E_min",
    "weights": "initial weights",
    "classes": "grasp classes (D14)",
    "dowel": "the dowel and its measures",
    "lockman": "Lockman's criterion",
    "location": "SE4's grid",
}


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


def write_report(
    path: Path,
    *,
    records: Sequence[Mapping[str, Any]],
    figures: Sequence[Figure],
    meta: Mapping[str, Any],
    experiments: Sequence[Experiment],
    budget: Budget,
    ceilings: Sequence[Any] = (),
    ablations: Sequence[Mapping[str, Any]] = (),
    physics: Sequence[Mapping[str, Any]] = (),
    baselines: Sequence[Mapping[str, Any]] = (),
) -> Path:
    """Write report.html atomically: a table of contents; one claims table (each experiment's
    section links into it); where we differ, per experiment, linking to the causes, which are
    written once; then the experiments in the paper's order, each with its figures in the
    paper's order; the ceiling, the ablations and the runs."""
    counts = {w: 0 for w in ("holds", "does not hold", "not evaluated", "reported only")}
    for r in records:
        counts[_holds(r)[0]] += 1
    m = meta.get("machine", {})
    seeds = list(meta.get("seeds", []))
    first_seed = seeds[0] if seeds else None
    diffs = differences(records, budget)
    cross = sorted((f for f in figures if "/" in f.experiment), key=_figure_number)
    keys = {e.key for e in experiments}
    others = [f for f in figures if "/" not in f.experiment and f.experiment.lower() not in keys]
    used_causes = list(dict.fromkeys(k for g in diffs for k in g["cause_keys"]))
    for k in ("beta", "push", "weights"):  # bear on every experiment
        if k not in used_causes:
            used_causes.append(k)

    toc = ["<nav id='contents'><h2>Contents</h2><ol>"]
    toc.append(f"<li><a href='#claims'>Claims: paper versus this run</a> ({len(records)})</li>")
    toc.append("<li><a href='#differences'>Where we differ and why</a><ol>")
    toc += [
        f"<li><a href='#diff-{_e(_section_id(g['experiment']))}'>{_e(g['experiment'])}</a></li>"
        for g in diffs
    ]
    toc.append("</ol></li><li><a href='#causes'>Our choices behind the differences</a></li>")
    toc.append("<li>The experiments, in the paper's order<ol>")
    for exp in experiments:
        figs = sorted((f for f in figures if f.experiment.lower() == exp.key), key=_figure_number)
        sub = "; ".join(f"<a href='#{_e(f.id)}'>{_e(f.title)}</a>" for f in figs)
        toc.append(
            f"<li><a href='#{_e(exp.key)}'>{_e(exp.title)}</a>" + (f": {sub}" if sub else "")
            + "</li>"
        )  # fmt: skip
        if exp.key == "se3b" and cross:
            sub = "; ".join(f"<a href='#{_e(f.id)}'>{_e(f.title)}</a>" for f in cross)
            toc.append(f"<li><a href='#se3-comparison'>SE3a versus SE3b</a>: {sub}</li>")
    toc.append("</ol></li>")
    if physics:
        toc.append("<li><a href='#physics'>Held in physics: the criterion against MuJoCo</a></li>")
    if ceilings:
        toc.append("<li><a href='#ceiling'>The ceiling: the body or the learner?</a></li>")
    if ablations:
        toc.append("<li><a href='#ablation'>Ablation: which switch carries which result</a></li>")
    if baselines:
        toc.append("<li><a href='#baselines'>ILGM against other learners</a></li>")
    toc.append("<li><a href='#runs'>Runs and timings</a></li></ol></nav>")

    parts = [
        "<!DOCTYPE html><html lang='en'><head><meta charset='utf-8'>",
        "<title>ILGM reproduction report</title>",
        f"<style>{_STYLE}</style></head><body>",
        "<h1>ILGM reproduction: Oztop, Bradley &amp; Arbib (2004), Exp Brain Res 158:480-503</h1>",
        f"<p class='meta'>Command: <code>{_e(meta.get('command'))}</code><br>"
        f"Budget: {_e(budget.describe())}; seeds {_e(', '.join(map(str, seeds)))}"
        f"; {meta.get('jobs')} jobs.<br>Machine: {_e(m.get('platform'))}, {m.get('cpu_count')} "
        f"CPUs; versions {_e(', '.join(f'{k} {v}' for k, v in meta.get('versions', {}).items()))}"
        f".<br>Started {_e(meta.get('started'))}, finished {_e(meta.get('finished'))}; "
        f"{_e(_timing(meta))}.</p>",
    ]
    if meta.get("kept_from_earlier"):
        parts.append(
            "<p class='meta'>Added to an earlier reproduction (<code>--only</code>): the runs "
            f"{_e(', '.join(meta['kept_from_earlier']))} are the earlier ones, kept.</p>"
        )
    over = meta.get("overrides", {})
    if over.get("profile") == "mujoco" or over.get("successModel") == "physics":
        parts.append(
            "<p class='meta'>Success model: <b>physics</b>. A trial succeeds here when the "
            "hand holds the object in MuJoCo through a squeeze, gravity, a lift and a shake, "
            "gripped by opposing contacts with the forearm out of play, its reward eq. 5's "
            "shape on the slip (<code>successModel physics</code>; docs/decisions.md, 'The "
            "physics success model'). Each claim below asks whether the paper's result "
            "survives when a grasp must hold.</p>"
        )
    if budget.scale < 1.0 or budget.test_scale < 1.0:
        parts.append(
            f"<p class='warn'>Reduced budget ({_e(budget.name)}): "
            f"{_e(budget.describe())}. Use it for a fast look: the claims are the paper's, "
            "about fully trained models, so a claim that does not hold here "
            "may hold with <code>ilgm reproduce</code> at the full budget.</p>"
        )
    parts.append(
        f"<p><b>{counts['holds']}</b> claims hold, <b>{counts['does not hold']}</b> do not, "
        f"{counts['not evaluated']} not evaluated, {counts['reported only']} values reported "
        "without a claim. Each rule was written before the results were seen and is judged on "
        "95% intervals that stay in range (Wilson for proportions of trials, bootstrap over "
        "seeds; docs/decisions.md, 'Claims judged as a statistician would'): a directional "
        "claim holds only if its interval excludes the no-learning baseline, a number of the "
        "paper if it lies inside our interval.</p>"
    )
    parts += toc
    parts.append("<h2 id='claims'>Claims: paper versus this run</h2>")
    parts.append(_table(records))

    parts.append("<h2 id='differences'>Where we differ and why</h2>")
    for g in diffs:
        n = len(g["items"])
        parts.append(
            f"<h3 id='diff-{_e(_section_id(g['experiment']))}'>{_e(g['experiment'])}: {n} "
            f"claim{'s' if n > 1 else ''} do{'' if n > 1 else 'es'} not hold</h3><ul>"
            + "".join(
                f"<li>{_e(i)} <a href='#claim-{_e(rid)}'>(in the table)</a></li>"
                for i, rid in zip(g["items"], g["ids"], strict=True)
            )
            + "</ul>"
        )
        if g["hint"]:
            parts.append(f"<p><b>What the numbers say:</b> {_e(g['hint'])}</p>")
        if g["cause_keys"]:
            parts.append(
                "<p><b>What we think causes it</b> (most likely first; each explained "
                f"<a href='#causes'>once below</a>): {_cause_links(g['cause_keys'])}.</p>"
            )
    if not diffs:
        parts.append("<p>Every evaluated claim holds.</p>")
    obs = observations(records)
    if obs:
        parts.append(
            "<p>What else the measurements show:</p><ul>"
            + "".join(f"<li>{_e(o)}</li>" for o in obs)
            + "</ul>"
        )
    na = [r for r in records if _holds(r)[0] == "not evaluated"]
    if na:
        parts.append(
            "<p>Not evaluated: "
            + "; ".join(f"{_e(r['id'])} ({_e(r['note'])})" for r in na)
            + ".</p>"
        )
    parts.append("<h2 id='causes'>Our choices behind the differences</h2><p>Each written once; "
                 "the experiments' differences above link here (docs/decisions.md has the "
                 "reasons).</p><ul>")  # fmt: skip
    for k in used_causes:
        parts.append(
            f"<li id='cause-{_e(k)}'><b>{_e(CAUSE_NAMES.get(k, k))}.</b> "
            f"{_e(CAUSES[k].format(budget=budget.describe()))}</li>"
        )
    parts.append("</ul>")

    for exp in experiments:
        parts.append(f"<h2 id='{_e(exp.key)}'>{_e(exp.title)}</h2>")
        note = exp.tests_note(budget)
        if note:
            parts.append(f"<p class='meta'>Tests: {_e(note)}.</p>")
        own = [r for r in records if r["id"].startswith(exp.key + ".")]
        if own:
            parts.append("<p>Its claims (rows of the <a href='#claims'>claims table</a>):</p>")
            parts.append(_claim_links(own))
        if any(_section_id(g["experiment"]) == exp.key for g in diffs):
            parts.append(f"<p>Why some do not hold: <a href='#diff-{_e(exp.key)}'>where we "
                         "differ</a>.</p>")  # fmt: skip
        mine = [c for c in ceilings if c.experiment.split("_")[0] == exp.key]
        if mine:
            parts.append("<p>The ceiling (see <a href='#ceiling'>the ceiling</a>):</p>")
            parts.append(_ceiling_table(mine))
        figs = sorted((f for f in figures if f.experiment.lower() == exp.key), key=_figure_number)
        parts += [_figure(f, first_seed, path.parent) for f in figs]
        if exp.key == "se3b" and cross:
            parts.append("<h2 id='se3-comparison'>SE3a versus SE3b</h2>")
            own = [r for r in records if r["id"].startswith("se3.")]
            if own:
                parts.append("<p>Its claims (rows of the <a href='#claims'>claims table</a>):</p>")
                parts.append(_claim_links(own))
            parts += [_figure(f, first_seed, path.parent) for f in cross]
    if cross and "se3b" not in keys:
        parts.append("<h2 id='se3-comparison'>SE3a versus SE3b</h2>")
        parts += [_figure(f, first_seed, path.parent) for f in cross]
    parts += [_figure(f, first_seed, path.parent) for f in others]
    if physics:
        from ilgm.reproduce.physics_check import physics_table_html

        parts.append("<h2 id='physics'>Held in physics: the criterion against MuJoCo</h2>")
        parts.append(
            "<p>The paper's success criterion (eq. 4 below costThreshold) stands in for 'the "
            "object stays in the hand'. Here MuJoCo judges (docs/decisions.md, 'The lift "
            "test'): the hand set to the trial's final posture, the object free, the digits "
            "squeezing 5 degrees further, then gravity on for 1 s; held when the object moves "
            "less than 5 mm in the hand's frame. Per experiment: of the main test's criterion "
            "successes (every seed), the share held, with its Wilson 95% interval; and over "
            "random contact trials (the untrained learner's plans that touch the object), how "
            "often the criterion and physics agree.</p>"
        )
        parts.append(physics_table_html(physics, records))
    if ceilings:
        parts.append("<h2 id='ceiling'>The ceiling: a limit of the body or of the learner?</h2>")
        parts.append(CEILING_TEXT)
        parts.append(_ceiling_table(ceilings))
    if ablations:
        from ilgm.reproduce.ablation_table import html_table

        parts.append("<h2 id='ablation'>Ablation: which switch carries which result</h2>")
        for a in ablations:
            parts.append(
                f"<p>From the <code>{_e(a.get('base'))}</code> profile, each switch alone turned "
                f"to the other profile's value; {_e(a.get('seeds'))} seeds, budget "
                f"{_e(a.get('budget'))} (<code>ilgm ablate</code>; value [95% interval]).</p>"
            )
            parts.append(html_table(a))
            if a.get("figure"):
                parts.append(
                    f"<figure><img src='{_e(a['figure'])}' alt='ablation from {_e(a.get('base'))}'"
                    " loading='eager'></figure>"
                )
    if baselines:
        from ilgm.baselines.report import html_table as baselines_table

        parts.append("<h2 id='baselines'>ILGM against other learners at equal budgets</h2>")
        parts.append(
            "<p>Random plans, CMA-ES, PPO and SAC on the experiment's Gymnasium environment "
            "and ILGM in its own session loop, each for the same number of training trials "
            "(<code>ilgm baselines</code>; pooled test success over seeds with its bootstrap "
            "interval; the repertoire among the successful test grasps). The task column is "
            "the profile whose mechanics and reward the learner met.</p>"
        )
        for b in baselines:
            parts.append(f"<h3>{_e(b['name'])}</h3>")
            parts.append(baselines_table(list(b["rows"])))
            if b.get("figure"):
                parts.append(
                    f"<figure><img src='{_e(b['figure'])}' alt='learning curves, "
                    f"{_e(b['name'])}' loading='eager'></figure>"
                )
    parts.append("<h2 id='runs'>Runs and timings</h2>")
    parts.append(f"<p class='meta'>{_e(_timing(meta))}. Train and test seconds per run exclude "
                 "the compile.</p>")  # fmt: skip
    parts.append(_runs_table(meta))
    parts.append(
        "<p class='meta'>Files: <a href='measurements.json'>measurements.json</a>, "
        "<a href='run.json'>run.json</a>, figures in <code>figures/</code>, run "
        "folders in <code>runs/</code> (each runs again with <code>ilgm run "
        "runs/FOLDER/config.toml</code>, and any of its trials draws with <code>ilgm show"
        "</code>), per-trial extras in <code>extras/</code>.</p>"
    )
    parts.append("<p><a href='#contents'>Back to the contents</a></p></body></html>")
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text("\n".join(parts), encoding="utf-8")
    tmp.replace(path)
    return path
