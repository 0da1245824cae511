"""`ilgm baselines`: its parser (numpy, gymnasium and torch are imported only when it runs).

    ilgm baselines EXPERIMENT [--learners L,...] [--seeds K] [--trials N] [--checkpoints K]
                   [--test-trials N] [--profile P] [--object TYPE] [--jobs N] [--out DIR]

Writes DIR/results.json (every task's record, rewritten after each task, so that a run
stopped part way resumes where it stopped: tasks already there are not run again),
DIR/table.csv, DIR/table.md and DIR/curves.png.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ilgm.argtypes import positive_int, seed
from ilgm.baselines.names import DEFAULT_LEARNERS, LEARNERS
from ilgm.experiments.environments import EXPERIMENTS

__all__ = ["add_subparser", "parse_learners"]

DEFAULT_SEEDS = 5
DEFAULT_CHECKPOINTS = 10
DEFAULT_TEST_TRIALS = 200


def parse_learners(text: str) -> list[str]:
    """A comma-separated list of learner names, each checked (argparse error naming it)."""
    names = [t.strip() for t in text.split(",") if t.strip()]
    bad = [n for n in names if n not in LEARNERS]
    if bad or not names:
        raise argparse.ArgumentTypeError(
            f"unknown learner {bad[0]!r}" if bad else "no learner given"
        ) from None
    return names


def _learners_help() -> str:
    return "; ".join(f"{k}: {v}" for k, v in LEARNERS.items())


def add_subparser(subparsers) -> None:
    """Register `ilgm baselines` on the CLI's subparsers."""
    from ilgm.config.profiles import PROFILES

    b = subparsers.add_parser(
        "baselines",
        help="ILGM against random plans, CMA-ES, PPO and SAC at equal trial budgets",
        description="Train each learner for the experiment's paper budget (MAXBABBLE) or "
        "--trials, with several seeds, testing after each of --checkpoints chunks; write "
        "the table (final success with 95% intervals, the grasp repertoire) and the "
        "learning curves. Learners: " + _learners_help(),
    )
    b.add_argument("experiment", choices=tuple(EXPERIMENTS), metavar="EXPERIMENT",
                   help=f"one of {', '.join(EXPERIMENTS)} (se3: affordance on)")  # fmt: skip
    b.add_argument("--learners", type=parse_learners, default=list(DEFAULT_LEARNERS),
                   help=f"comma-separated (default all: {','.join(DEFAULT_LEARNERS)})")  # fmt: skip
    b.add_argument("--seeds", type=positive_int, default=DEFAULT_SEEDS,
                   help=f"seeds 0..K-1 per learner (default {DEFAULT_SEEDS})")  # fmt: skip
    b.add_argument("--seed-start", type=seed, default=0, help="the first seed (default 0)")
    b.add_argument("--trials", type=positive_int,
                   help="training trials per seed (default: the paper's MAXBABBLE)")  # fmt: skip
    b.add_argument("--checkpoints", type=positive_int, default=DEFAULT_CHECKPOINTS,
                   help=f"tests during training (default {DEFAULT_CHECKPOINTS})")  # fmt: skip
    b.add_argument("--test-trials", type=positive_int, default=DEFAULT_TEST_TRIALS,
                   help="trials per test, the conditions in turn "
                   f"(default {DEFAULT_TEST_TRIALS})")  # fmt: skip
    b.add_argument("--profile", choices=PROFILES, default="paper",
                   help="the task's profile for random, cmaes, ppo, sac (default paper); the "
                   "ILGM learners meet their own profile's task")  # fmt: skip
    b.add_argument("--object", dest="object_type", choices=("sphere", "cube", "cylinder"),
                   help="SE1b's object (default the resource file's sphere)")  # fmt: skip
    b.add_argument("--jobs", type=positive_int, default=1,
                   help="tasks in parallel processes (joblib; default 1)")  # fmt: skip
    b.add_argument("--out", type=Path, help="output folder (default baselines/EXPERIMENT)")
    b.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from ilgm.baselines.command import run_command

    return run_command(args)
