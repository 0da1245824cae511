"""`ilgm ceiling`'s parser, apart from ``ilgm.reproduce.ceiling`` so that the CLI builds its
help without that module's imports (numba, the mechanics). The command itself loads them."""

from __future__ import annotations

from pathlib import Path

from ilgm.reproduce.ceiling_scope import CEILING_EXPERIMENTS, DEFAULT_PLANS

_DESCRIPTION = (
    "The ceiling diagnostic (issue 14, item 4): a limit of the body and the criterion told "
    "apart from a limit of the learner. Per test condition: the random-plan density, whether "
    "some plan succeeds, for SE4 the robust plans, and the learned test success of --runs."
)


def add_subparser(subparsers) -> None:
    """Register `ilgm ceiling` on the CLI's subparsers."""
    import argparse

    from ilgm.argtypes import positive_int, seed
    from ilgm.config.profiles import PROFILES

    c = subparsers.add_parser(
        "ceiling",
        help="random-plan density and reachable conditions beside the learned success "
        "(is it the body or the learner?)",
        description=_DESCRIPTION,
    )
    c.add_argument("experiment", choices=tuple(CEILING_EXPERIMENTS), metavar="EXPERIMENT",
                   help=f"one of {', '.join(CEILING_EXPERIMENTS)}")  # fmt: skip
    c.add_argument("--plans", type=positive_int, default=DEFAULT_PLANS,
                   help=f"random plans per condition (default {DEFAULT_PLANS})")  # fmt: skip
    c.add_argument("--profile", choices=PROFILES, help="the model's profile (default paper)")
    c.add_argument("--set", action="extend", nargs="+", metavar="TAG=VALUE",
                   help="override tags or switches, e.g. --set costModel=eq4")  # fmt: skip
    c.add_argument("--runs", nargs="+", type=Path, metavar="RUN",
                   help="trained run folders of the experiment: their learned success")  # fmt: skip
    c.add_argument("--trials-per-condition", type=positive_int, default=10, metavar="K",
                   help="test trials per condition and run for --runs (default 10)")  # fmt: skip
    c.add_argument("--seed", type=seed, default=0, help="the random plans' seed (default 0)")
    c.add_argument("--json", type=Path, metavar="FILE", help="also write the diagnostic as JSON")

    def run(args: argparse.Namespace) -> int:
        import sys

        from ilgm.config import parse_set_options
        from ilgm.config.profiles import profile_overrides
        from ilgm.reproduce.ceiling import ceiling, learned_from_runs, write

        overrides = profile_overrides(
            args.profile, parse_set_options(args.set or [], source="--set")
        )
        learned = None
        if args.runs:
            learned = learned_from_runs(args.runs, args.trials_per_condition)

        def show(i: int, n: int) -> None:
            if n > 1 and sys.stderr.isatty():
                print(f"\rceiling: condition {i}/{n}", end="" if i < n else "\n", file=sys.stderr)

        result = ceiling(
            args.experiment, plans=args.plans, overrides=overrides, seed=args.seed,
            learned=learned, progress=show,
        )  # fmt: skip
        print("\n".join(result.lines()))
        if args.json:
            write(result, args.json)
            print(f"wrote {args.json}")
        return 0

    c.set_defaults(func=run)
