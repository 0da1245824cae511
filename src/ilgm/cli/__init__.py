"""The `ilgm` command line.

    ilgm run EXPERIMENT_OR_RESFILE [--trials N] [--seed S] [--out DIR] [--profile P]
             [--set TAG=VALUE ...]
    ilgm resume DIR
    ilgm test DIR [--trials N] [--condition LABEL] [--object-at X,Y,Z ...]
    ilgm list
    ilgm summary DIR [--plot out.png]
    ilgm diagnose DIR [--out DIR] [--temperature T]
    ilgm show DIR [--trial N | --test NAME --trial N | --best K] [--png out.png]
             [--animate out.gif|out.mp4] [--html out.html]
    ilgm config show NAME
    ilgm physics RUN [--test NAME] [--trials N] [--lift]
    ilgm view RUN --trial N [--test NAME] [--png out.png]
    ilgm demo
    ilgm reproduce [--quick] [--seeds K] [--only se2a,se3b] [--out DIR] [--jobs N]
                   [--profile P] [--set TAG=VALUE ...]
    ilgm baselines EXPERIMENT [--learners L,...] [--seeds K] [--trials N] [--jobs N]

``--profile paper|original|hybrid|mujoco`` chooses the model's profile (DESIGN D17), ``--set``
a tag or a switch (``--set hpLearning=original``); see docs/resource-files.md.

A bad config or run folder prints one line to stderr and exits with status 2; Ctrl-C during a
run checkpoints at the current trial and exits with status 130, saying how to resume.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ilgm import bounds
from ilgm.cli import common as _common
from ilgm.cli.common import EXIT_ERROR, EXIT_INTERRUPTED, _Parser
from ilgm.cli.diagnose_command import add_diagnose
from ilgm.cli.reproduce_command import add_reproduce
from ilgm.cli.session_commands import (
    _report,
    add_resume,
    add_run,
    add_show,
    add_summary,
    add_test,
)
from ilgm.cli.shipped import SUB_NOTES, add_config, add_demo, add_list
from ilgm.config.profiles import PROFILES, profile_overrides  # light: no numpy

# The names importable from ilgm.cli before it was a package (the commands' modules hold them).
__all__ = [
    "EXIT_ERROR",
    "EXIT_INTERRUPTED",
    "PROFILES",
    "SUB_NOTES",
    "_report",
    "build_parser",
    "main",
    "profile_overrides",
    "stopped_line",
]


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="ilgm",
        description="ILGM, the Infant Learning to Grasp Model (Oztop, Bradley & Arbib 2004)",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    # The commands in the order `ilgm --help` lists them.
    add_run(sub)
    add_resume(sub)
    add_test(sub)
    add_list(sub)
    add_summary(sub)
    add_diagnose(sub)
    add_show(sub)
    add_config(sub)
    add_reproduce(sub)
    add_demo(sub)

    # Subcommands that live with their parts of the package.
    from ilgm.baselines.cli import add_subparser as add_baselines
    from ilgm.physics.cli import add_subparsers as add_physics
    from ilgm.provenance import add_subparser as add_provenance
    from ilgm.reproduce.ablation import add_subparser as add_ablate
    from ilgm.reproduce.ceiling_cli import add_subparser as add_ceiling
    from ilgm.sweep.cli import add_subparser as add_sweep

    add_sweep(sub)
    add_ablate(sub)
    add_ceiling(sub)
    add_physics(sub)
    add_baselines(sub)
    add_provenance(sub)
    try:
        from ilgm.bench import add_subparser as add_bench
    except ImportError:  # the bench arrives with the fast trial
        pass
    else:
        add_bench(sub)
    return p


def _typed(argv: list[str] | None) -> str:
    """The command as typed, to say how to run it again."""
    import shlex

    return "ilgm " + shlex.join(sys.argv[1:] if argv is None else [str(a) for a in argv])


def stopped_line(args: argparse.Namespace, typed: str) -> str:
    """What a command stopped by a signal kept, and how to go on (issue 25: one line)."""
    cmd = args.command
    out = getattr(args, "out", None)
    if cmd == "reproduce":
        if getattr(args, "report_only", False):
            return (
                f"{out}: the previous report, figures and measurements kept as they were; "
                f"`{typed}` again rebuilds them"
            )
        return (
            f"{out}: the previous report, figures, measurements and runs kept as they were; "
            f"`{typed}` again runs it (--only adds a part)"
        )
    if cmd == "sweep":
        return (
            f"the finished points kept in the sweep's folder; `{typed}` again goes on with the rest"
        )
    if cmd == "ablate":
        again = typed if getattr(args, "resume", False) else typed + " --resume"
        return f"the variants finished kept in {out}; `{again}` goes on with the rest"
    if cmd == "physics":
        return (
            f"nothing written (the lift-test tables in {args.run_dir}/tests as they were); "
            f"run `{typed}` again"
        )
    if cmd in ("run", "resume"):
        # outside the loop (which checkpoints and says so itself): loading, compiling
        folder = getattr(args, "run_dir", None) or out
        if folder is not None and (Path(folder) / "run.json").is_file():
            return f"{folder} as its last checkpoint left it; `ilgm resume {folder}` goes on"
    return f"nothing half-written; run `{typed}` again"


def main(argv: list[str] | None = None) -> int:
    # main's argv, for the parser's hint (_Parser.error)
    _common._ARGV = None if argv is None else [str(a) for a in argv]
    args = build_parser().parse_args(argv)
    from ilgm.config import ConfigError
    from ilgm.naming import command_line
    from ilgm.session.run_folder import SessionError
    from ilgm.signals import exit_status, signal_name, stop_on_signals, stop_workers

    try:
        # SIGTERM and SIGHUP stop every command as Ctrl-C does (a loop checkpoints first)
        with stop_on_signals(), command_line():  # errors name the flags, not the arguments
            _common.check_extras(args)  # MuJoCo asked for and missing: one line, no work
            return int(args.func(args) or 0)
    except KeyboardInterrupt as e:
        stop_workers()  # no orphaned pool workers (they checkpoint first, on SIGTERM)
        by = signal_name(getattr(e, "signum", 2))
        print(
            f"ilgm {args.command}: stopped by {by}: {stopped_line(args, _typed(argv))}",
            file=sys.stderr,
        )
        return exit_status(e)
    except (ConfigError, SessionError, bounds.BoundError) as e:
        print(f"ilgm {args.command}: error: {e}", file=sys.stderr)
        return EXIT_ERROR
    except BrokenPipeError:  # `ilgm summary RUN | head`: the reader has what it wanted
        _silence_stdout()
        return 0
    except OSError as e:  # a file or folder the user named: one line, never a traceback
        where = f"{e.filename}: " if e.filename is not None else ""
        print(f"ilgm {args.command}: error: {where}{e.strerror or e}", file=sys.stderr)
        return EXIT_ERROR


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that Python's flush at exit does not fail again."""
    import os

    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError):
        pass
