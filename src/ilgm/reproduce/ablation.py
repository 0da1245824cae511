"""`ilgm ablate`: which of the original simulator's choices carries which result (issue 14).

From one profile (``--from original``, the default, or ``paper``), each switch whose two
profiles differ is turned alone to the other profile's value, and the selected experiments
are reproduced with ``--seeds`` seeds for the base and for every such variant (each a
reproduction folder of its own under ``OUT/<variant>``, with its report). The key claims of
each experiment are gathered into one table (``ablation.md``, ``ablation.json``) and one
figure (``ablation.png``): value and 95% interval per variant, the base and the paper's value
marked.

    ilgm ablate [--from original|paper] [--seeds 5] [--only se4,se3a,se1b,se2a,se2b]
                [--switches contactModel,enclosureModel] [--out ablation] [--resume]
                [--quick | --tiny]
"""

from __future__ import annotations

import json
import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

from ilgm.reproduce.ablation_table import (  # noqa: F401  (html_table, load_for_report: old names)
    figure,
    html_table,
    load_for_report,
    markdown,
)

if TYPE_CHECKING:  # the budgets load with the command, not with the CLI's parser
    from ilgm.reproduce.specs import Budget

__all__ = ["KEY_CLAIMS", "ablate", "variants"]

# The claims the ablation reads, per experiment (ids of measurements.json).
KEY_CLAIMS: dict[str, tuple[str, ...]] = {
    "se4": ("se4.generalization",),
    "se3a": ("se3a.ten.stable.0", "se3a.ten.stable.45", "se3a.ten.stable.90"),
    "se1b": ("se1b.pooled.success", "se1b.pooled.power_most", "se1b.pooled.two_digit_rare"),
    "se2a": ("se2a.success",),
    "se2b": ("se2b.success",),
}
DEFAULT_ONLY = tuple(KEY_CLAIMS)


def variants(base: str, switches: Sequence[str] | None = None) -> list[tuple[str, dict]]:
    """(label, overrides) of the base profile and of each switch turned alone to the other
    profile's value (only switches whose profiles differ, or those named in ``switches``)."""
    from ilgm.config.profiles import PROFILES, SWITCHES

    if base not in PROFILES:
        raise ValueError(f"--from must be one of {', '.join(PROFILES)}, got {base!r}")
    # each switch turned to the paper's value, or (from paper) to the simulator's; the
    # mujoco profile is the paper's with the switches MUJOCO_SWITCHES sets apart
    other = "paper" if base in ("original", "mujoco") else "original"
    names = {s.name for s in SWITCHES}
    if switches is not None:
        bad = [n for n in switches if n not in names]
        if bad:
            raise ValueError(f"--switches: unknown switch(es) {', '.join(bad)}")
    out = [(base, {"profile": base})]
    for s in SWITCHES:
        if switches is not None and s.name not in switches:
            continue
        if s.value(base) == s.value(other):
            continue
        out.append((f"{s.name}={s.value(other)}", {"profile": base, s.name: str(s.value(other))}))
    learner = [
        s for s in SWITCHES
        if s.where == "learner" and s.value(base) != s.value(other)
        and (switches is None or s.name in switches)
    ]  # fmt: skip
    if base == "mujoco" and len(learner) > 1:  # every learner switch at once: Appendix 3's
        out.append(
            (
                "Appendix 3's learner",
                {"profile": base} | {s.name: str(s.value(other)) for s in learner},
            )
        )
    return out


def _row(record: dict) -> dict[str, Any]:
    ci = record.get("ci95")
    return {
        "measured": record.get("measured"),
        "text": record.get("measured_text"),
        "ci95": ci if ci and ci[0] is not None else None,
        "holds": record.get("holds"),
        "paper": record.get("paper_value"),
    }


def _earlier_records(
    folder: Path, *, seeds: int, keys: Sequence[str], budget, overrides: dict
) -> list[dict] | None:
    """The claims of a complete reproduction in ``folder`` made by this code (the package's
    source digest) with these seeds, experiments, budget and overrides; None if there is none
    or anything differs."""
    from ilgm.reproduce.pipeline import _budget_dict, source_digest

    try:
        meta = json.loads((folder / "run.json").read_text())
        records = json.loads((folder / "measurements.json").read_text())
    except (OSError, ValueError):
        return None
    same = (
        meta.get("status") == "complete"
        and meta.get("source_sha256") == source_digest()
        and meta.get("seeds") == list(range(seeds))
        and set(meta.get("experiments", ())) == set(keys)
        and meta.get("budget") == _budget_dict(budget)
        and meta.get("overrides") == dict(overrides)
    )
    return records if same and isinstance(records, list) else None


def ablate(
    out: str | os.PathLike[str] = "ablation",
    *,
    base: str = "original",
    seeds: int = 5,
    only: Sequence[str] = DEFAULT_ONLY,
    switches: Sequence[str] | None = None,
    budget: Budget | None = None,
    jobs: int = 2,
    resume: bool = False,
    log: Callable[[str], None] = print,
) -> dict[str, Any]:
    """Run the ablation (see the module docstring); returns what ablation.json holds
    (``budget``: default the paper's, FULL). ``resume``: a variant whose folder holds a
    complete reproduction by the same code and settings is read, not run again (an
    interrupted ablation goes on where it stopped)."""
    from ilgm import bounds
    from ilgm.reproduce.pipeline import reproduce
    from ilgm.reproduce.specs import FULL
    from ilgm.session.run_folder import RunLock, write_text_atomic

    budget = FULL if budget is None else budget
    seeds = bounds.count(seeds, "seeds")
    jobs = bounds.count(jobs, "jobs")

    keys = [k for k in only if k in KEY_CLAIMS]
    if not keys:
        raise ValueError(f"--only: none of {', '.join(only)} is one of {', '.join(KEY_CLAIMS)}")
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    # One writer a folder (issue 25): a second ablation into it at once is refused here.
    with RunLock(out):
        table: dict[str, dict[str, dict]] = {}
        runs = variants(base, switches)
        for i, (label, overrides) in enumerate(runs, 1):
            log(f"ilgm ablate: [{i}/{len(runs)}] {label}")
            folder = out / label.replace("=", "-")
            earlier = None
            if resume:
                earlier = _earlier_records(
                    folder, seeds=seeds, keys=keys, budget=budget, overrides=overrides
                )
            if earlier is not None:
                log(f"ilgm ablate: {label}: read from {folder} (complete, same code and settings)")
            else:
                earlier = reproduce(
                    folder,
                    budget=budget,
                    seeds=seeds,
                    only=keys,
                    jobs=jobs,
                    log=lambda s: None,
                    overrides=overrides,
                    command=f"ilgm ablate (variant {label})",
                ).records
            records = {r["id"]: r for r in earlier}
            claims = [c for k in keys for c in KEY_CLAIMS[k] if c in records]
            table[label] = {c: _row(records[c]) for c in claims}
        result = {
            "base": base,
            "seeds": seeds,
            "budget": budget.name,
            "experiments": keys,
            "claims": [c for k in keys for c in KEY_CLAIMS[k]],
            "variants": table,
        }
        # atomic: an ablation stopped while writing leaves the previous ones whole
        write_text_atomic(out / "ablation.json", json.dumps(result, indent=1))
        write_text_atomic(out / "ablation.md", markdown(result))
        figure(result, out / "ablation.png")
        from ilgm import provenance

        made = f"ilgm ablate --from {base} --seeds {seeds} --only {','.join(keys)}"
        provenance.record(out, made, files=["ablation.json", "ablation.md", "ablation.png"])
        log(
            f"ilgm ablate: wrote {out / 'ablation.md'}, {out / 'ablation.json'}, "
            f"{out / 'ablation.png'}"
        )
        return result


def add_subparser(subparsers) -> None:
    """Register `ilgm ablate` on the CLI's subparsers."""
    import argparse

    from ilgm.argtypes import positive_int

    a = subparsers.add_parser(
        "ablate",
        help="each switch of a profile alone turned to the other profile's value (issue 14)",
        description=__doc__.split("\n\n")[0],
    )
    a.add_argument("--from", dest="base", choices=("original", "paper"), default="original")
    a.add_argument("--seeds", type=positive_int, default=5, help="seeds per variant (default 5)")
    a.add_argument(
        "--only",
        default=",".join(DEFAULT_ONLY),
        help=f"experiments, of {','.join(KEY_CLAIMS)} (default all)",
    )
    a.add_argument("--switches", help="only these switches (comma-separated names)")
    a.add_argument("--out", type=Path, default=Path("ablation"))
    a.add_argument(
        "--jobs", type=positive_int, default=2, help="parallel runs (processes, default 2)"
    )
    a.add_argument(
        "--resume",
        action="store_true",
        help="read the variants that an earlier run of the same code and settings completed "
        "in --out instead of running them again",
    )
    size = a.add_mutually_exclusive_group()
    size.add_argument("--quick", action="store_true", help="a tenth of the paper's budgets")
    size.add_argument("--tiny", action="store_true", help="the smallest budgets (for tests)")

    def run(args: argparse.Namespace) -> int:
        import sys

        from ilgm.reproduce import FULL, QUICK, TINY, ReproduceError

        budget = TINY if args.tiny else QUICK if args.quick else FULL
        only = [k.strip() for k in args.only.split(",") if k.strip()]
        names = None if not args.switches else [k.strip() for k in args.switches.split(",")]
        try:
            ablate(
                args.out, base=args.base, seeds=args.seeds, only=only, switches=names,
                budget=budget, jobs=args.jobs, resume=args.resume,
            )  # fmt: skip
        except (ValueError, ReproduceError) as e:
            print(f"ilgm ablate: error: {e}", file=sys.stderr)
            return 2
        return 0

    a.set_defaults(func=run)
