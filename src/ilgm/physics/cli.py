"""`ilgm physics` and `ilgm view`: the parser imports nothing heavy (tests/test_cli_startup.py);
the work's modules load when the command runs."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _no_mujoco(command: str, e: ImportError) -> int:
    print(
        f"ilgm {command}: error: MuJoCo is not installed ({e}); pip install 'ilgm[physics]'",
        file=sys.stderr,
    )
    return 2


def _physics(args: argparse.Namespace) -> int:
    from ilgm.physics.run import physics_run

    try:
        s = physics_run(args.run_dir, args.test, lift=args.lift, limit=args.trials)
    except ImportError as e:
        if not (e.name or "").startswith("mujoco"):
            raise
        return _no_mujoco("physics", e)
    a = s.agreement
    print(
        f"{s.test}: {s.trials} test trials ({s.simulated} with contacts simulated) in "
        f"{s.wall_s:.1f} s ({s.cpu_s:.1f} s of CPU)"
    )
    share = "n/a" if not s.successes else f"{100 * s.held_share_of_successes:.1f}%"
    print(f"criterion successes held in physics: {s.held_successes} of {s.successes} ({share})")
    print("               held  dropped")
    print(f"  success   {a[(True, True)]:>6}  {a[(True, False)]:>7}")
    print(f"  failure   {a[(False, True)]:>6}  {a[(False, False)]:>7}")
    print(f"table {s.path}")
    return 0


def _view(args: argparse.Namespace) -> int:
    from ilgm.physics.view import view

    try:
        out = view(args.run_dir, test=args.test, trial=args.trial, png=args.png)
    except ImportError as e:
        if not (e.name or "").startswith("mujoco"):
            raise
        return _no_mujoco("view", e)
    except ValueError as e:
        print(f"ilgm view: error: {e}", file=sys.stderr)
        return 2
    for line in out:
        print(line)
    return 0


def add_subparsers(subparsers) -> None:
    """Register `ilgm physics` and `ilgm view` on the CLI's subparsers."""
    from ilgm.argtypes import nonnegative_int, positive_int

    p = subparsers.add_parser(
        "physics",
        help="the lift test in MuJoCo over a run's test trials (held or dropped)",
        description="Execute each test trial of a run again, set the hand to its final "
        "posture in MuJoCo with the object free, squeeze, turn gravity on: held or dropped "
        "(docs/decisions.md, 'The lift test'). Writes RUN/tests/NAME.physics.parquet beside "
        "the test log and prints the criterion-against-physics table. Needs the physics extra "
        "(pip install ilgm[physics]).",
    )
    p.add_argument("run_dir", type=Path, metavar="RUN")
    p.add_argument(
        "--test", metavar="NAME", help="the test log NAME (default: the latest complete one)"
    )
    p.add_argument("--trials", type=positive_int, metavar="N", help="only the first N trials")
    p.add_argument(
        "--lift",
        action="store_true",
        help="the stricter variant too: after the hold the wrist rises 5 cm and shakes",
    )
    p.set_defaults(func=_physics)

    v = subparsers.add_parser(
        "view",
        help="a trial in MuJoCo's viewer (or, headless, a rendered PNG)",
        description="Open a logged trial in MuJoCo's interactive viewer, replaying its "
        "movement; with --png FILE render its final posture to an image instead (MuJoCo's "
        "offscreen renderer with EGL, or OSMesa with MUJOCO_GL=osmesa; without GL, the "
        "matplotlib rendering, and says so).",
    )
    v.add_argument("run_dir", type=Path, metavar="RUN")
    v.add_argument(
        "--trial", type=nonnegative_int, metavar="N", required=True, help="trial N (0-based)"
    )
    v.add_argument("--test", metavar="NAME", help="from the test log NAME, not training")
    v.add_argument("--png", type=Path, metavar="FILE", help="render to this PNG (headless)")
    v.set_defaults(func=_view)
