"""The `ilgm` command line.

    ilgm run EXPERIMENT_OR_RESFILE [--trials N] [--seed S] [--out DIR] [--profile P]
             [--set TAG=VALUE ...]
    ilgm resume DIR
    ilgm test DIR [--trials N] [--condition LABEL] [--object-at X,Y,Z ...]
    ilgm list
    ilgm summary DIR [--plot out.png]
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
import math
import re
import sys
import warnings
from pathlib import Path

from ilgm import bounds
from ilgm.argtypes import nonnegative_int, positive_float, positive_int, seed
from ilgm.config.profiles import PROFILES, profile_overrides  # light: no numpy

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130  # the shell's convention for SIGINT

# One line for each sub-experiment of ilgm.config.SUBEXPERIMENTS (from the loader's notes).
SUB_NOTES = {
    "se1a_front": "SE1a, the object elevated in front of the arm (Fig. 3a)",
    "se1a_left": "SE1a, the object at the lower left of the workspace (Fig. 3b)",
    "se2a": "SE2a, the small cube on the table",
    "se2b": "SE2b, the small cube under the table",
    "se3a": "SE3a, dowel, affordance off: every Affordance unit 1",
    "se3b": "SE3b, dowel, affordance on: the tilt as a population code",
}


def _cmd_demo(args: argparse.Namespace) -> int:
    from ilgm.motor import MotorPlan
    from ilgm.trial import EvaluationParams, run_trial
    from ilgm.viz.evaluation import evaluation_caption, render_evaluation
    from ilgm.world import Scene, Sphere

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    # A power grasp of the sphere, the palm against the thumb (found by a search over plans).
    plan = MotorPlan(0.8, (-96.9, 21.8, 453.1), (-136.2, -70.0, 54.8))
    ev = run_trial(
        plan,
        scene,
        reach_target="INDEX1",
        params=EvaluationParams(cost_threshold=0.75, neg_reinforcement=-0.1, palm_threshold=125.0),
    )
    out = render_evaluation(
        ev,
        scene,
        args.out,
        title="ILGM demo grasp: the sphere "
        "(dodecahedron), a power grasp; arrows: contact forces (eq. 4)",
    )
    print(f"wrote {out}")
    print(f"{ev.trial.outcome}: {', '.join(c.segment for c in ev.contacts) or 'no contacts'}")
    print(evaluation_caption(ev))
    return 0


def _compile_first(quiet: bool = False) -> None:
    """Compile the kernels before a command's own work, saying so when it takes long (a cold
    cache), so that no training time and no progress bar includes it."""
    from ilgm.warmup import compile_kernels

    compile_kernels(quiet=quiet)


def _pct(x: float) -> str:
    return "n/a" if math.isnan(x) else f"{100 * x:.1f}%"


def _report(summary) -> int:
    """Print a train/resume summary; the exit status for it."""
    s = summary
    if s.session_trials:
        print(
            f"{s.session_trials} trials in {s.elapsed_s:.1f} s ({s.trials_per_s:.0f} trials/s); "
            f"success {_pct(s.success_rate)} overall, {_pct(s.recent_success_rate)} over the "
            "last 200"
        )
    if s.status == "complete":
        print(f"complete: {s.trials_done} of {s.total} trials; weights {s.weights}")
        return 0
    where = f"at trial {s.trials_done} of {s.total}; checkpoint written"
    if s.status == "interrupted":
        print(f"interrupted {where}. Resume with: {s.resume_command}", file=sys.stderr)
        # The shell's convention, 128 + the signal: 130 for Ctrl-C, 143 for SIGTERM.
        return 128 + s.stop_signal if s.stop_signal else EXIT_INTERRUPTED
    print(f"stopped {where}. Resume with: {s.resume_command}")
    return 0


def _cmd_run(args: argparse.Namespace) -> int:
    from ilgm import session
    from ilgm.config import parse_set_options

    overrides = profile_overrides(args.profile, parse_set_options(args.set or [], source="--set"))
    folder = Path(args.experiment)
    if folder.is_dir() and (folder / "config.toml").is_file():
        # a run folder (one of a reproduction's, say): its resolved config runs as it ran
        args.experiment = str(folder / "config.toml")
        if not args.quiet:
            print(f"ilgm run: the config of run folder {folder}: {args.experiment}")
    sources = {"overrides": "--set", "trials": "--trials", "seed": "--seed"}
    given = dict(overrides=overrides, trials=args.trials, seed=args.seed, sources=sources)
    # Resolved first for the default folder's seed; train checks it all again.
    cfg = session.resolve_config(args.experiment, **given)
    out = args.out if args.out is not None else session.default_run_dir(args.experiment, cfg.seed)
    if not args.quiet:
        print(f"ilgm run {args.experiment}: seed {cfg.seed}, {cfg.MAXBABBLE} trials -> {out}")
    _compile_first(args.quiet)
    summary = session.train(
        args.experiment,
        out,
        **given,
        progress=not args.quiet,
        force=args.force,
        checkpoint_every=args.checkpoint_every,
        until=args.until,
    )
    return _report(summary)


def _cmd_resume(args: argparse.Namespace) -> int:
    from ilgm import session

    _compile_first(args.quiet)
    summary = session.resume(
        args.run_dir,
        progress=not args.quiet,
        until=args.until,
        checkpoint_every=args.checkpoint_every,
        from_snapshot=args.from_snapshot,
        accept_config=args.accept_config,
    )
    if summary.session_trials == 0 and summary.complete:
        if summary.rewritten is not None:  # damaged or another run's: not "already complete"
            print(
                f"{args.run_dir}: complete ({summary.trials_done} trials); "
                f"{summary.rewritten.name} written again from the checkpoint (it was missing, "
                "damaged or another run's)"
            )
            return 0
        print(f"{args.run_dir}: already complete ({summary.trials_done} trials)")
        return 0
    return _report(summary)


def _cmd_test(args: argparse.Namespace) -> int:
    from ilgm import session

    for p in args.object_at or ():
        note = bounds.beyond_reach(p, "--object-at")
        if note:  # said here, before the trials, as one line (not a Python warning)
            print(f"ilgm test: warning: {note}", file=sys.stderr)
    _compile_first(args.quiet)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", bounds.ReachWarning)
        result = session.test(
            args.run_dir,
            args.trials,
            args.condition,
            name=args.name,
            seed=args.seed,
            weights=args.weights,
            object_at=args.object_at,
            progress=not args.quiet,
        )
    print(f"{result.name}: {result.trials} test trials, success {_pct(result.success_rate)}")
    if result.locations:
        print(
            f"  {'location (x y z)':<34} {'PAR':>6} {'MER':>6} {'RAD':>6}  {'success':>7}  "
            f"{'95% CI':<13}  trials"
        )
        for r in result.locations:
            rate = "n/a" if r["success_rate"] is None else f"{r['success_rate']:.2f}"
            ci = "" if r["ci95_lo"] is None else f"{r['ci95_lo']:.2f}-{r['ci95_hi']:.2f}"
            print(
                f"  {r['location']:<34} {r['par']:>6.1f} {r['mer']:>6.1f} {r['rad']:>6.0f}  "
                f"{rate:>7}  {ci:<13}  {r['trials']}"
            )
        print(f"table {result.locations_path}")
    else:
        for label, (s, n) in result.per_condition.items():
            print(f"  {label:<20} {s:>5} of {n:<5} {_pct(s / n)}")
    print(f"log {result.log_path}")
    if not result.complete:
        print(
            f"ilgm test: stopped at trial {result.trials} of {args.trials}: the partial log "
            f"{result.log_path} kept, marked partial (summary marks it; physics takes it only "
            f"by name); `ilgm test {args.run_dir}` again makes a complete one",
            file=sys.stderr,
        )
        return EXIT_INTERRUPTED
    return 0


def _first_comment(path: Path) -> str:
    for line in path.read_text(encoding="utf-8").splitlines():
        if line.startswith("#"):
            return line.lstrip("#").strip()
    return ""


def _cmd_list(args: argparse.Namespace) -> int:
    from ilgm.config import SUBEXPERIMENTS, list_shipped, load_config, shipped_path

    print("experiments (ilgm run NAME; `ilgm config show NAME` prints the file to copy):")
    for name in list_shipped():
        trials = load_config(name).MAXBABBLE
        path = shipped_path(name)
        print(f"  {name:<11} {_first_comment(path)}  [{trials} trials]")
        print(f"  {'':<11} {path.name}: {path}")
    print("sub-experiments (a shipped file with a few tags set):")
    for name, (base, preset) in sorted(SUBEXPERIMENTS.items()):
        tags = ", ".join(
            f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in preset.items()
        )
        how = f"{base} with {tags}" if tags else f"= {base}"
        print(f"  {name:<11} {SUB_NOTES.get(name, base)}  [{how}]")
    return 0


def _cmd_summary(args: argparse.Namespace) -> int:
    from ilgm import session

    print(session.summarize(args.run_dir, blocks=args.blocks))
    if args.plot is not None:
        from ilgm.viz.learning import write_learning_figure

        plot = args.plot
        if plot == _DEFAULT_PLOT:  # --plot alone: a name from the run, as `ilgm show`'s
            plot = Path(f"ilgm-summary-{Path(args.run_dir).resolve().name}.png")
        print(f"wrote {write_learning_figure(args.run_dir, plot)}")
    return 0


def _cmd_show(args: argparse.Namespace) -> int:
    from ilgm.session.replay import replay

    if args.test is not None and args.trial is None and args.best is None:
        args.best = 1
    _compile_first()
    items = replay(args.run_dir, test=args.test, trial=args.trial, best=args.best)
    for it in items:
        if not it.matches_log:  # a changed model since the run: say so, show it anyway
            print(
                f"ilgm show: warning: {it.where} executed again differs from its log row "
                "(the mechanics changed since the run?)",
                file=sys.stderr,
            )
    first = items[0]
    stem = f"ilgm-show-{Path(args.run_dir).resolve().name}-{first.source}-{first.trial}"
    png = args.png
    if png is None and args.animate is None and args.html is None:
        png = Path(stem + ".png")
    views = [v.strip() for v in args.views.split(",") if v.strip()]
    known = ("front", "side", "top", "grip")  # ilgm.viz.show.VIEWS, without importing it
    bad = [v for v in views if v not in known]
    if bad or not views:
        print(
            f"ilgm show: error: --views: {', '.join(bad) or 'none given'} (known: "
            f"{', '.join(known)})",
            file=sys.stderr,
        )
        return EXIT_ERROR
    if png is not None:
        from ilgm.viz.show import write_still

        print(f"wrote {write_still(items, png, views=views)}")
    if args.animate is not None:
        from ilgm.viz.show import write_animation

        try:
            out = write_animation(
                first, args.animate, fps=args.fps, duration=args.duration, progress=True
            )
        except ValueError as e:
            print(f"ilgm show: error: {e}", file=sys.stderr)
            return EXIT_ERROR
        print(f"wrote {out}")
    if args.html is not None:
        from ilgm.viz.html3d import write_html

        print(f"wrote {write_html(first, args.html)}")
    from ilgm.viz.show import caption

    for it in items:
        print(caption(it))
    return 0


def _cmd_config(args: argparse.Namespace) -> int:
    from ilgm.config import SUBEXPERIMENTS, list_shipped, shipped_path

    name = args.name.lower().removesuffix(".res")
    base, preset = SUBEXPERIMENTS.get(name, (name, {}))
    if base not in list_shipped():
        known = ", ".join([*list_shipped(), *sorted(SUBEXPERIMENTS)])
        print(
            f"ilgm config: error: no shipped file {args.name!r} (known: {known})", file=sys.stderr
        )
        return EXIT_ERROR
    path = shipped_path(base)
    head = f"# {path}\n"
    if preset:  # a sub-experiment: the base file with a few tags set; say which
        sets = " ".join(
            f"{k}={v:g}" if isinstance(v, float) else f"{k}={v}" for k, v in preset.items()
        )
        head += f"# {name} is this file with: --set {sets}\n"
    sys.stdout.write(head + path.read_text(encoding="utf-8"))
    return 0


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


def _point(text: str) -> tuple[float, float, float]:
    """X,Y,Z (commas or spaces between) as three finite numbers."""
    words = text.replace(",", " ").split()
    try:
        xyz = tuple(float(w) for w in words)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not X,Y,Z (three numbers)") from None
    if len(xyz) != 3 or not all(math.isfinite(v) for v in xyz):
        raise argparse.ArgumentTypeError(f"'{text}' is not X,Y,Z (three finite numbers)")
    try:
        return bounds.object_center(xyz, "the point")
    except bounds.BoundError as e:
        raise argparse.ArgumentTypeError(str(e)) from None


def _add_profile(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--profile",
        choices=PROFILES,
        help="the model's profile (D17): paper (the equations as written, our decisions; the "
        "default), original (the 2002 simulator's choices), hybrid (paper's mechanics, the "
        "simulator's cost and learner: a diagnostic, its successes rest on pulling contacts, "
        "docs/results/hybrid) or mujoco (paper's mechanics, a success when the grasp holds "
        "in MuJoCo: needs the physics extra); each switch also alone with --set",
    )


def _fraction(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a number") from None
    if not 0 < x <= 1:
        raise argparse.ArgumentTypeError(f"{x} must be in (0, 1]")
    return x


_positive = positive_int


class _Parser(argparse.ArgumentParser):
    """argparse with a hint where it reads a negative value as an option: `--object-at
    -200,-300,500` said only "expected one argument" (issue 24 c). Subparsers are of this
    class too (add_subparsers makes them of their parent's)."""

    def error(self, message: str):  # type: ignore[override]
        m = re.match(r"argument (\S+): expected one argument", message)
        if m:
            option = m.group(1).split("/")[-1]
            words = sys.argv[1:] if _ARGV is None else _ARGV
            after = [b for a, b in zip(words, words[1:], strict=False) if a == option]
            value = next((v for v in after if v.startswith("-")), None)
            if value is not None:
                message += (
                    f" (a value that starts with '-' is read as an option: write {option}={value})"
                )
        super().error(message)


_ARGV: list[str] | None = None  # main's argv, for the parser's hint
_DEFAULT_PLOT = Path("\0default")  # `summary --plot` without a name (no file has this one)


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="ilgm",
        description="ILGM, the Infant Learning to Grasp Model (Oztop, Bradley & Arbib 2004)",
    )
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    r = sub.add_parser(
        "run",
        help="train: run a learning session into a run folder",
        description="Run a training session (the paper's Appendix 1 loop) into a run folder: "
        "config.toml, run.json, the trial log (log/*.parquet), weights and checkpoints.",
    )
    r.add_argument(
        "experiment",
        metavar="EXPERIMENT_OR_RESFILE",
        help="a shipped experiment (see `ilgm list`) or a .res/.toml file",
    )
    r.add_argument("--trials", type=int, metavar="N", help="trials in all (sets MAXBABBLE)")
    r.add_argument("--seed", type=seed, metavar="S", help="the run's seed (sets seed)")
    r.add_argument(
        "--out", type=Path, metavar="DIR", help="run folder (default runs/<name>-seed<S>)"
    )
    r.add_argument(
        "--set",
        action="extend",
        nargs="+",
        metavar="TAG=VALUE",
        help='override tags or switches, e.g. --set Randomness=0.9 "objectTILT=0 90" '
        "hpLearning=original",
    )
    _add_profile(r)
    r.add_argument("--quiet", action="store_true", help="no progress bar")
    r.add_argument("--force", action="store_true", help="replace an existing run folder")
    r.add_argument(
        "--checkpoint-every",
        type=_positive,
        metavar="K",
        help="trials between checkpoints (default weightSave)",
    )
    r.add_argument(
        "--until",
        type=int,
        metavar="N",
        help="stop (checkpointed) after N trials; `ilgm resume` goes on",
    )
    r.set_defaults(func=_cmd_run)

    s = sub.add_parser(
        "resume",
        help="continue a run from its last checkpoint",
        description="Continue a run folder from its last checkpoint; the result "
        "is identical to a run made straight through.",
    )
    s.add_argument("run_dir", type=Path, metavar="DIR")
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    s.add_argument("--until", type=int, metavar="N", help="stop (checkpointed) after N trials")
    s.add_argument(
        "--checkpoint-every",
        type=_positive,
        metavar="K",
        help="trials between checkpoints (default: as the run began)",
    )
    s.add_argument(
        "--from-snapshot",
        action="store_true",
        help="restart from the last weight snapshot (weights/trial-N.npz) the log covers, "
        "not the checkpoint (for a damaged checkpoint or log); the same run from there on",
    )
    s.add_argument(
        "--accept-config",
        action="store_true",
        help="go on with a config.toml edited since the run began (the changes are recorded "
        "in run.json); without it such a folder is refused, the changes named",
    )
    s.set_defaults(func=_cmd_resume)

    t = sub.add_parser(
        "test",
        help="test a trained run (no learning)",
        description="Test a run's learned weights: trials in testing mode "
        "(plans from the learned distributions alone, no learning), logged to "
        "DIR/tests/<name>.parquet.",
    )
    t.add_argument("run_dir", type=Path, metavar="DIR")
    t.add_argument(
        "--trials",
        type=_positive,
        default=100,
        metavar="N",
        help="test trials in all, cycled through the conditions or locations (default 100)",
    )
    t.add_argument(
        "--condition",
        action="append",
        metavar="LABEL",
        help="a condition's label, e.g. tilt=90 (repeatable; default: the training "
        "conditions, cycled)",
    )
    t.add_argument(
        "--object-at",
        action="append",
        type=_point,
        metavar="X,Y,Z",
        help="test with the object at this world point (repeatable; write "
        "--object-at=-600,-900,-100 when X is negative), its affordance coded as the run's "
        "experiment codes it (SE4: its direction from the shoulder); prints and writes "
        "DIR/tests/<name>-locations.csv (success per location, Wilson 95%% interval)",
    )
    t.add_argument("--seed", type=seed, metavar="S", help="test seed (default the run's)")
    t.add_argument("--name", metavar="NAME", help="log name (default test-NNN)")
    t.add_argument(
        "--weights",
        metavar="FILE",
        help="weights to test, e.g. weights/trial-00004500.npz (default final), or 'initial' "
        "for the untrained learner (plans drawn uniformly over its units)",
    )
    t.add_argument("--quiet", action="store_true", help="no progress bar")
    t.set_defaults(func=_cmd_test)

    li = sub.add_parser(
        "list",
        help="list the experiments",
        description="The shipped experiments and sub-experiments.",
    )
    li.set_defaults(func=_cmd_list)

    m = sub.add_parser(
        "summary",
        help="summarise a run folder",
        description="Trials done, success rate over time, weights and config.",
    )
    m.add_argument("run_dir", type=Path, metavar="DIR")
    m.add_argument(
        "--blocks",
        type=_positive,
        default=10,
        metavar="K",
        help="blocks of trials for the success rate (default 10)",
    )
    m.add_argument(
        "--plot",
        type=Path,
        nargs="?",
        const=_DEFAULT_PLOT,
        metavar="PNG",
        help="also draw the learning curves, the trained layers and the grasp classes to PNG "
        "(default ilgm-summary-<run>.png in the current folder)",
    )
    m.set_defaults(func=_cmd_summary)

    sh = sub.add_parser(
        "show",
        help="render a trial of a run: still, animation, interactive 3D page",
        description="Execute a logged trial again (deterministic: the same trial) and draw it: "
        "a PNG from named viewpoints (front, side, top, across the grip) with the contacts and "
        "their forces, E_min and its terms and the grasp class; the whole movement as a GIF or "
        "MP4; an interactive 3D page (rotate, zoom, a slider over the movement). Default: the "
        "best training trial, as a PNG in the current folder. Lengths in simulator units (su).",
    )
    sh.add_argument("run_dir", type=Path, metavar="DIR")
    pick = sh.add_mutually_exclusive_group()
    pick.add_argument(
        "--trial", type=nonnegative_int, metavar="N", help="trial N of the log (0-based)"
    )
    pick.add_argument(
        "--best",
        type=_positive,
        metavar="K",
        help="the K best trials with distinct plans (successes by E_min): one row each in the "
        "PNG; the animation and the page show the best",
    )
    sh.add_argument(
        "--test", metavar="NAME", help="from the test log NAME (tests/NAME.parquet), not training"
    )
    sh.add_argument("--png", type=Path, metavar="FILE", help="write the still here")
    sh.add_argument("--animate", type=Path, metavar="FILE", help="write the movement (.gif/.mp4)")
    sh.add_argument("--html", type=Path, metavar="FILE", help="write the interactive 3D page")
    sh.add_argument(
        "--views",
        default="front,side,top,grip",
        help="the still's viewpoints, of front, side, top, grip (default all four)",
    )
    sh.add_argument("--fps", type=_positive, default=12, help="animation frames a second")
    sh.add_argument(
        "--duration",
        type=positive_float,
        metavar="S",
        help="resample the animation to S seconds (default: a frame per MG step)",
    )
    sh.set_defaults(func=_cmd_show)

    cf = sub.add_parser(
        "config",
        help="print a shipped resource file (to copy and edit)",
        description="ilgm config show NAME: print the shipped resource file NAME (see "
        "`ilgm list`), to copy and edit: `ilgm config show se1a > my.res; ilgm run my.res`.",
    )
    cf_sub = cf.add_subparsers(dest="action", required=True, metavar="ACTION")
    cfs = cf_sub.add_parser("show", help="print a shipped resource file")
    cfs.add_argument("name", metavar="NAME")
    cfs.set_defaults(func=_cmd_config)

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

    d = sub.add_parser("demo", help="execute one hand-made grasp plan and render it to a PNG")
    d.add_argument("--out", type=Path, default=Path("ilgm-demo.png"), help="output PNG")
    d.set_defaults(func=_cmd_demo)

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
    global _ARGV
    _ARGV = None if argv is None else [str(a) for a in argv]
    args = build_parser().parse_args(argv)
    from ilgm.config import ConfigError
    from ilgm.naming import command_line
    from ilgm.session.run_folder import SessionError
    from ilgm.signals import exit_status, signal_name, stop_on_signals, stop_workers

    try:
        # SIGTERM and SIGHUP stop every command as Ctrl-C does (a loop checkpoints first)
        with stop_on_signals(), command_line():  # errors name the flags, not the arguments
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


if __name__ == "__main__":
    sys.exit(main())
