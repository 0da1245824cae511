"""``ilgm sweep``: the command line of ``run_sweep``.

    ilgm sweep EXPERIMENT --seeds 0-31 [--set eta=0.25,0.5,1.0 ...] [--trials N]
               [--test-trials M] [--out DIR] [--backend joblib|dask|ray]
               [--scheduler ADDRESS] [--jobs N] [--profile paper|original] [--quiet]

``--profile P`` is a sweep of one over the tag ``profile`` (the point folders say
``profile=P``); ``--set profile=paper,original`` sweeps both, ``--set hpLearning=paper,original``
one switch.

``add_subparser(subparsers)`` registers it on the ``ilgm`` parser; ``main(argv)`` runs it
alone. A bad request prints one line and exits 2 before anything is written; a sweep with
points that did not finish exits 1; Ctrl-C exits 130 (the same command then goes on).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ilgm.argtypes import positive_int
from ilgm.config.profiles import PROFILES  # light: no numpy

__all__ = ["add_subparser", "main"]

EXIT_FAILED = 1
EXIT_ERROR = 2
EXIT_INTERRUPTED = 130
BACKENDS = ("joblib", "dask", "ray")  # as ilgm.sweep.BACKENDS, without importing it here


_positive = positive_int


def default_out(experiment: str) -> Path:
    """``runs/<name>-sweep``, the name being the experiment's or the file's stem."""
    name = Path(experiment).name.removesuffix(".res").removesuffix(".toml")
    return Path("runs") / f"{name}-sweep"


def _cmd_sweep(args: argparse.Namespace) -> int:
    # Imported here so that `ilgm --help` does not load matplotlib, scipy or an engine.
    from ilgm.config import ConfigError
    from ilgm.session import SessionError
    from ilgm.sweep.grid import SweepError, parse_grid, parse_seeds
    from ilgm.sweep.runner import run_sweep

    try:
        grid = parse_grid(args.set or [])
        if args.profile is not None:
            if any(t.lower() == "profile" for t in grid):
                raise SweepError("the profile is given twice (--profile and --set profile=...)")
            grid = {"profile": [args.profile], **grid}
        result = run_sweep(
            args.experiment,
            parse_seeds(args.seeds),
            grid,
            trials=args.trials,
            test_trials=args.test_trials,
            out=args.out if args.out is not None else default_out(args.experiment),
            backend=args.backend,
            scheduler=args.scheduler,
            jobs=args.jobs,
            progress=not args.quiet,
        )
    except (ConfigError, SessionError, SweepError) as e:
        print(f"ilgm sweep: error: {e}", file=sys.stderr)
        return EXIT_ERROR
    except KeyboardInterrupt as e:  # Ctrl-C, SIGTERM, SIGHUP (ilgm.signals)
        from ilgm.signals import exit_status, signal_name, stop_workers

        stop_workers()
        out = args.out if args.out is not None else default_out(args.experiment)
        print(
            f"ilgm sweep: stopped by {signal_name(getattr(e, 'signum', 2))}: the finished "
            f"points kept in {out}; the same command goes on with the rest",
            file=sys.stderr,
        )
        return exit_status(e)
    if args.quiet:
        print(f"{len(result.table)} points complete; table {result.table_path}")
    for label, error in result.failed.items():
        print(f"ilgm sweep: {label}: {error}", file=sys.stderr)
    return 0 if result.complete else EXIT_FAILED


def add_subparser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Register ``sweep`` (its options and handler, ``func``) on ``ilgm``'s subparsers."""
    s = subparsers.add_parser(
        "sweep",
        help="train and test many seeds and parameter values in parallel",
        description="Run every combination of --seeds and the --set values (each point a "
        "run folder, trained then tested) in parallel through joblib, Dask or Ray; write a "
        "table (summary.parquet, summary.csv) and a plot (summary.png) of the measures. "
        "Run again, it skips the points already done.",
    )
    s.add_argument(
        "experiment",
        metavar="EXPERIMENT",
        help="a shipped experiment (see `ilgm list`) or a .res/.toml file",
    )
    s.add_argument(
        "--seeds", required=True, metavar="SEEDS", help="seeds, e.g. 0-31, 0,3,5 or 0-3,8"
    )
    s.add_argument(
        "--set",
        action="extend",
        nargs="+",
        metavar="TAG=V1,V2",
        help="a tag's values to sweep (commas between values), e.g. --set eta=0.25,0.5,1.0 "
        "Randomness=0.9; several tags: their cartesian product",
    )
    s.add_argument("--trials", type=_positive, metavar="N", help="training trials (MAXBABBLE)")
    s.add_argument(
        "--test-trials",
        type=_positive,
        default=100,
        metavar="M",
        help="test trials per point (default 100)",
    )
    s.add_argument(
        "--out", type=Path, metavar="DIR", help="the sweep's folder (default runs/<name>-sweep)"
    )
    s.add_argument(
        "--backend",
        choices=BACKENDS,
        default="joblib",
        help="joblib: local processes (default); dask, ray: a cluster",
    )
    s.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help="join a running cluster (dask: tcp://host:8786; ray: auto, host:6379 or "
        "ray://host:10001); default: start a local one",
    )
    s.add_argument(
        "--jobs",
        type=_positive,
        metavar="N",
        help="local worker processes (default one per core)",
    )
    s.add_argument(
        "--profile",
        choices=PROFILES,
        help="the model's profile (D17) for every point (a sweep of one over the tag profile)",
    )
    s.add_argument("--quiet", action="store_true", help="no line per point")
    s.set_defaults(func=_cmd_sweep)
    return s


def main(argv: list[str] | None = None) -> int:
    """``ilgm sweep`` alone: ``main(["se1a", "--seeds", "0-3"])``."""
    parser = argparse.ArgumentParser(prog="ilgm")
    add_subparser(parser.add_subparsers(dest="command", required=True, metavar="COMMAND"))
    args = parser.parse_args(["sweep", *(sys.argv[1:] if argv is None else argv)])
    from ilgm.signals import stop_on_signals

    with stop_on_signals():
        return int(args.func(args))


if __name__ == "__main__":
    sys.exit(main())
