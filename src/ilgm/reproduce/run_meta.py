"""A reproduction's run.json and provenance: what it records of the machine, versions and
budget, the outcomes it reads back (for a rebuild, or the earlier runs ``--only`` keeps), and
OUT/provenance.json (which code made each result).
"""

from __future__ import annotations

import json
import os
import platform
import sys
from collections.abc import Mapping, Sequence
from datetime import UTC, datetime
from importlib import metadata
from pathlib import Path
from typing import Any

from ilgm import provenance
from ilgm.reproduce.out_folder import FIGURES, STAGED_FILES, TOOL, ReproduceError
from ilgm.reproduce.runner import RunOutcome
from ilgm.reproduce.specs import Budget


def _versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for name in ("ilgm", "numpy", "numba", "scipy", "matplotlib", "pyarrow", "joblib"):
        try:
            out[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            out[name] = "not installed"
    return out


def _machine() -> dict[str, Any]:
    return {
        "platform": platform.platform(),
        "machine": platform.machine(),
        "processor": platform.processor() or None,
        "cpu_count": os.cpu_count(),
        "python": sys.version.split()[0],
    }


def _now() -> str:
    return datetime.now(UTC).isoformat(timespec="seconds")


def _budget_dict(budget: Budget) -> dict[str, Any]:
    return {
        "name": budget.name,
        "scale": budget.scale,
        "min_trials": budget.min_trials,
        "test_scale": budget.test_scale,
        "min_tests": budget.min_tests,
        "description": budget.describe(),
    }


def _finished(out: Path) -> bool:
    """Does ``out`` hold a finished reproduction (its run.json ours, with outcomes)?"""
    try:
        meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(meta, dict) and meta.get("tool") == TOOL and "outcomes" in meta


def _outcomes_from_meta(out: Path, meta: Mapping[str, Any]) -> list[RunOutcome]:
    """The runs of a finished reproduction as its run.json records them."""
    from ilgm.reproduce.specs import spec_from_dict

    by_folder = {o["folder"]: o for o in meta["outcomes"]}
    outcomes = []
    for d in meta["runs"]:
        spec = spec_from_dict(d)
        o = by_folder.get(spec.folder, {"ok": False, "error": "no outcome recorded"})
        outcomes.append(
            RunOutcome(
                spec,
                out / "runs" / spec.folder,
                bool(o["ok"]),
                float(o.get("train_s", 0.0)),
                float(o.get("test_s", 0.0)),
                int(o.get("trials", 0)),
                float("nan") if o.get("train_success") is None else float(o["train_success"]),
                o.get("error"),
            )
        )
    return outcomes


def _kept_outcomes(
    out: Path, keys: Sequence[str], seeds: Sequence[int], budget: Budget, overrides: dict
) -> list[RunOutcome]:
    """The earlier runs to keep when ``out`` holds a finished reproduction with experiments
    this one does not rerun (``--only`` adds to it). Refused, with the reason, when the two
    would not measure alike (another budget, other seeds, other overrides): mixing them
    would make one report of two different things, and replacing them would delete results
    the user did not ask to delete."""
    try:
        meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    if not isinstance(meta, dict) or meta.get("tool") != TOOL:
        return []  # not ours: _prepare refuses it
    others = [k for k in meta.get("experiments", []) if k not in keys]
    if not others:
        return []  # every earlier experiment is rerun: nothing to keep
    if "outcomes" not in meta:
        raise ReproduceError(
            f"{out} holds an unfinished reproduction of {', '.join(meta['experiments'])}; "
            "--only would add to it and cannot: finish it (its command again) or choose "
            "another --out"
        )
    differ = []
    if meta.get("budget", {}).get("description") != budget.describe():
        differ.append(f"budget {meta.get('budget', {}).get('description')!r}")
    if list(meta.get("seeds", [])) != list(seeds):
        differ.append(f"seeds {meta.get('seeds')}")
    if dict(meta.get("overrides", {})) != overrides:
        differ.append(f"overrides {meta.get('overrides')}")
    if differ:
        raise ReproduceError(
            f"{out} holds a reproduction of {', '.join(meta['experiments'])} with "
            f"{'; '.join(differ)}; adding {', '.join(keys)} with other settings would mix two "
            "measurements in one report, and replacing it would delete its results: give the "
            "same budget, seeds, --profile and --set, or another --out"
        )
    return [o for o in _outcomes_from_meta(out, meta) if o.spec.experiment in others]


def _record_provenance(out: Path, meta: Mapping[str, Any]) -> None:
    """OUT/provenance.json: which code made each result (issue 24). A rebuild by other code
    than the runs' keeps the runs' digest, so that its numbers are listed stale, not current."""
    made = provenance.stamp(str(meta.get("command", TOOL)))
    runs_by = meta.get("source_sha256")
    if runs_by and runs_by != made["source_sha256"]:
        made["report_source_sha256"] = made["source_sha256"]
        made["source_sha256"] = runs_by
        made["commit"] = meta.get("commit")
    # only what the reproduction wrote: an ablation or a physics table copied in beside it
    # keeps its own record
    made_here = (*STAGED_FILES, "run.json") + (("physics.json",) if meta.get("physics") else ())
    names = [n for n in made_here if (out / n).is_file()]
    figures = sorted(f.relative_to(out) for f in (out / FIGURES).rglob("*") if f.is_file())
    provenance.record(out, made["command"], files=[*names, *figures], made_by=made)
