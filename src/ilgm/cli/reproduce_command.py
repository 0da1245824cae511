"""`ilgm reproduce`: every experiment of the paper run, measured and reported (the pipeline
is ilgm.reproduce's); its parser, the budget it builds from the options and the command line
it records."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ilgm.argtypes import positive_int
from ilgm.cli.common import EXIT_ERROR, _add_profile, _fraction, _positive
from ilgm.config.profiles import profile_overrides  # light: no numpy


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from ilgm.reproduce import FULL, QUICK, TINY, Budget, ReproduceError, reproduce

    base = TINY if args.tiny else QUICK if args.quick else FULL
    budget = Budget(
        base.name if args.budget_scale is None and args.test_scale is None else "custom",
        scale=base.scale if args.budget_scale is None else args.budget_scale,
        min_trials=base.min_trials if args.min_trials is None else args.min_trials,
        test_scale=base.test_scale if args.test_scale is None else args.test_scale,
        min_tests=base.min_tests,
    )
    command = "ilgm " + " ".join(sys.argv[1:]) if sys.argv[1:2] == ["reproduce"] else None
    from ilgm.config import parse_set_options

    overrides = profile_overrides(args.profile, parse_set_options(args.set or [], source="--set"))
    try:
        if args.report_only:
            from ilgm.reproduce.pipeline import rebuild

            result = rebuild(args.out, physics=args.physics)
        else:
            result = reproduce(
                args.out,
                budget=budget,
                seeds=args.seeds,
                only=args.only,
                jobs=args.jobs,
                command=command or _reproduce_command(args),
                overrides=overrides,
                physics=args.physics,
            )
    except ReproduceError as e:
        print(f"ilgm reproduce: error: {e}", file=sys.stderr)
        return EXIT_ERROR
    failed = [o for o in result.outcomes if not o.ok]
    held = sum(r["holds"] is True for r in result.records)
    not_held = sum(r["holds"] is False for r in result.records)
    print(f"{held} claims hold, {not_held} do not; report {result.report}")
    if failed:
        print(
            f"{len(failed)} run(s) failed: {', '.join(o.spec.folder for o in failed)}",
            file=sys.stderr,
        )
        return 1
    return 0


def _reproduce_command(args: argparse.Namespace) -> str:
    # The command as it would be typed (for run.json) when called through main(argv).
    parts = ["ilgm reproduce", f"--out {args.out}", f"--seeds {args.seeds}", f"--jobs {args.jobs}"]
    if args.quick:
        parts.append("--quick")
    if args.tiny:
        parts.append("--tiny")
    if args.only:
        parts.append(f"--only {args.only}")
    for name in ("budget_scale", "min_trials", "test_scale"):
        if getattr(args, name) is not None:
            parts.append(f"--{name.replace('_', '-')} {getattr(args, name)}")
    if args.profile:
        parts.append(f"--profile {args.profile}")
    if args.set:
        parts.append("--set " + " ".join(args.set))
    return " ".join(parts)


def add_reproduce(sub) -> None:
    rp = sub.add_parser(
        "reproduce",
        help="run every experiment of the paper and write a report",
        description="Run the paper's experiments (SE1a-SE4) with its budgets (MAXBABBLE of "
        "Appendix 3), measure each claim by a rule written in advance, draw the figures and "
        "write OUT/report.html, OUT/measurements.json, OUT/run.json, OUT/figures/*.png and the "
        "run folders OUT/runs/. See docs/reproduction.md.",
    )
    rp.add_argument(
        "--out",
        type=Path,
        default=Path("reproduction"),
        metavar="DIR",
        help="output folder (default reproduction/)",
    )
    rp.add_argument(
        "--quick",
        action="store_true",
        help="reduced budgets for a fast look: MAXBABBLE x 0.1, at least 300 trials",
    )
    rp.add_argument(
        "--seeds",
        type=_positive,
        default=1,
        metavar="K",
        help="run seeds 0..K-1; pooled values with 95%% intervals (Wilson, bootstrap over "
        "seeds: docs/reproduction.md) (default 1)",
    )
    rp.add_argument(
        "--only",
        metavar="LIST",
        help="a subset, e.g. se2a,se3b (se1a se1b se2a se2b se3a se3b se4; se3 = se3a,se3b)",
    )
    rp.add_argument(
        "--jobs",
        type=_positive,
        default=2,
        metavar="N",
        help="parallel runs (processes, default 2)",
    )
    rp.add_argument(
        "--budget-scale",
        type=_fraction,
        metavar="F",
        help="MAXBABBLE x F (overrides --quick's 0.1)",
    )
    rp.add_argument(
        "--min-trials",
        type=_positive,
        metavar="N",
        help="never fewer training trials a run than N when scaled (default 300)",
    )
    rp.add_argument(
        "--test-scale", type=_fraction, metavar="F", help="the larger test counts x F (default 1)"
    )
    _add_profile(rp)
    rp.add_argument(
        "--set",
        action="extend",
        nargs="+",
        metavar="TAG=VALUE",
        help="override tags or switches in every run, e.g. --set hpLearning=original",
    )
    # For CI: every run, test and figure at a budget of seconds.
    rp.add_argument("--tiny", action="store_true", help=argparse.SUPPRESS)
    rp.add_argument(
        "--report-only",
        action="store_true",
        help="measure, draw and write the report again from the runs already in DIR (no training)",
    )
    rp.add_argument(
        "--physics",
        type=positive_int,
        nargs="?",
        const=1000,
        metavar="N",
        help="also the lift test in MuJoCo (issue 12): the share of criterion successes held, "
        "and criterion against physics over N random contact trials an experiment (default "
        "1000); needs the physics extra",
    )
    rp.set_defaults(func=_cmd_reproduce)
