"""What a reproduction measures and draws: the experiments it knows (``EXPERIMENTS``, the
comparisons across them), one record per claim (``measure``) and the figures (``draw``).
"""

from __future__ import annotations

import traceback
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from ilgm.reproduce import se1a, se1b, se2, se3, se4
from ilgm.reproduce.base import Experiment, Figure
from ilgm.reproduce.claims import aggregate, not_evaluated
from ilgm.reproduce.data import RunData
from ilgm.viz.figures import write_message_figure

EXPERIMENTS: dict[str, Experiment] = {
    e.key: e
    for e in (
        se1a.EXPERIMENT,
        se1b.EXPERIMENT,
        se2.EXPERIMENT_2A,
        se2.EXPERIMENT_2B,
        se3.EXPERIMENT_3A,
        se3.EXPERIMENT_3B,
        se4.EXPERIMENT,
    )
}
COMPARISONS: tuple[Experiment, ...] = (se3.COMPARISON,)


def _observe(exp: Experiment, runs: dict[str, RunData]) -> tuple[dict, str | None]:
    try:
        return exp.observe(runs), None
    except Exception as e:  # a measurement bug must not lose the other claims: say it
        return {}, f"measurement failed: {type(e).__name__}: {e}"


def measure(
    keys: Sequence[str], data: dict[int, dict[str, RunData]], seeds: Sequence[int]
) -> list[dict[str, Any]]:
    """One record per claim of the selected experiments (and of the comparisons touching them)."""
    records: list[dict[str, Any]] = []
    chosen = [EXPERIMENTS[k] for k in keys]
    for cmp in COMPARISONS:
        touched = [k for k in cmp.claims[0].needs if k in keys]
        if touched:
            chosen.append(cmp)
    for exp in chosen:
        needs = exp.claims[0].needs if exp.claims and exp.claims[0].needs else (exp.key,)
        missing = [k for k in needs if k not in keys]
        if missing:
            for c in exp.claims:
                records.append(
                    not_evaluated(
                        c,
                        seeds,
                        f"needs {' and '.join(needs)}; "
                        f"{', '.join(missing)} was not run (--only "
                        f"{','.join(needs)} runs both)",
                    )
                )
            continue
        per_seed: dict[int, dict] = {}
        errors: dict[int, str] = {}
        for s in seeds:
            obs, err = _observe(exp, data[s])
            per_seed[s] = obs
            if err:
                errors[s] = err
            failed = [r for r in data[s].values() if r.spec.experiment in needs and not r.ok]
            if failed:
                errors[s] = (
                    f"run {failed[0].spec.folder} failed: "
                    + ((failed[0].error or "").splitlines()[0])
                )
        for c in exp.claims:
            rec = aggregate(c, {s: per_seed[s].get(c.id) for s in seeds})
            if errors and rec["holds"] is None and c.test is not None:
                rec["note"] = "; ".join(
                    filter(None, [rec["note"], *dict.fromkeys(errors.values())])
                )
            records.append(rec)
    return records


def draw(
    keys: Sequence[str],
    runs: dict[str, RunData],
    fig_dir: Path,
    log: Callable[[str], None] = print,
    *,
    all_seeds: Mapping[int, dict[str, RunData]] | None = None,
) -> list[Figure]:
    """The figures of the selected experiments, from one seed's runs (and, for an experiment
    with ``figures_all``, from ``all_seeds``). A figure that fails is replaced by a PNG saying
    so (and the error is printed): the report never points at nothing."""
    figures: list[Figure] = []
    chosen = [EXPERIMENTS[k] for k in keys]
    chosen += [c for c in COMPARISONS if any(k in keys for k in c.claims[0].needs)]
    for exp in chosen:
        try:
            if exp.figures_all is not None:
                figures += exp.figures_all(all_seeds or {0: runs}, fig_dir)
            figures += exp.figures(runs, fig_dir)
        except Exception as e:
            name = f"{exp.key}_failed.png"
            write_message_figure(
                fig_dir / name, f"{exp.title}: figures failed", f"{type(e).__name__}: {e}"
            )
            log(
                f"figures of {exp.key} failed: {type(e).__name__}: {e}\n"
                f"{traceback.format_exc(limit=5)}"
            )
            figures.append(
                Figure(
                    f"{exp.key}_failed",
                    exp.key.upper(),
                    f"{exp.title}: figures failed",
                    f"figures/{name}",
                    "",
                    f"{type(e).__name__}: {e}",
                )
            )
    return figures
