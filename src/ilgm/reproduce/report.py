"""report.html: a self-contained page (inline style, no script, figures as relative PNG paths
beside it): a table of contents, one table of the claims (paper versus this run, holds or not),
where we differ and why (the causes written once, linked from each difference), and the
experiments in the paper's order, each with its claims linked and its figures beside the
paper's captions.

The sentences on results are generated from the records; the only fixed prose is what the code
itself knows: the decisions in docs/decisions.md that bear on each experiment.

The page's parts are ``reproduce.report_html``'s, its generated prose ``reproduce.report_text``'s
(importable from here as before).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ilgm.reproduce.base import Experiment, Figure
from ilgm.reproduce.report_html import (
    _STYLE,
    CEILING_TEXT,
    _cause_links,
    _ceiling_table,
    _claim_links,
    _e,
    _figure,
    _figure_number,
    _holds,
    _runs_table,
    _section_id,
    _table,
    _timing,
)
from ilgm.reproduce.report_text import (
    CAUSE_NAMES,
    CAUSES,
    cause_topics,
    causes_for,
    differences,
    differences_text,
    observations,
)
from ilgm.reproduce.specs import Budget

__all__ = [
    "CAUSES",
    "CAUSE_NAMES",
    "cause_topics",
    "causes_for",
    "differences",
    "differences_text",
    "observations",
    "write_report",
]


def _quick_can_judge(n_seeds: int) -> str:
    """What a reduced run can and cannot judge, said on the report's first screen (issue 30:
    a one-seed tenth-budget run read as broken)."""
    seeds = (
        "With one seed the intervals are over that seed's test trials only: its luck counts "
        "as a result (SE1a's front map may come out the paper's opposite). "
        if n_seeds <= 1
        else ""
    )
    return (
        "What this run can judge: that every experiment trains, tests and is drawn end to end, "
        f"and roughly where each measure stands. {seeds}What it cannot: whether a claim is "
        "reproduced; for that, <code>ilgm reproduce --seeds 10</code> at the full budget (the "
        "committed results, docs/results)."
    )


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
            "may hold with <code>ilgm reproduce</code> at the full budget. "
            f"{_quick_can_judge(len(seeds))}</p>"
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
