"""The session's commands: `ilgm run`, `resume` and `test` (a run folder trained and tested),
`summary` and `show` (what it holds, its trials drawn again). Each command's parser
(``add_<command>``) beside what it does (``_cmd_<command>``)."""

from __future__ import annotations

import argparse
import sys
import warnings
from pathlib import Path

from ilgm import bounds
from ilgm.argtypes import nonnegative_int, positive_float, seed
from ilgm.cli.common import (
    EXIT_ERROR,
    EXIT_INTERRUPTED,
    _add_profile,
    _compile_first,
    _pct,
    _point,
    _positive,
)
from ilgm.config.extras import config_needs_physics, require_physics
from ilgm.config.profiles import profile_overrides  # light: no numpy

_DEFAULT_PLOT = Path("\0default")  # `summary --plot` without a name (no file has this one)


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
    if config_needs_physics(cfg):  # a config file's profile, before the compile and the folder
        require_physics(f"{args.experiment} (successModel = physics)")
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


def _mujoco_beside(args: argparse.Namespace, items) -> list | None:
    """MuJoCo's rendering of each trial for the still's last column (issue 30): asked by
    --mujoco, the default under a physics success model, off by --no-mujoco. Where there is
    no headless OpenGL, a line says so and the still is drawn without it."""
    physics = getattr(items[0].evaluation, "physics", None) is not None
    if not (physics if args.mujoco is None else args.mujoco):
        return None
    from ilgm.config.extras import require_physics

    require_physics("ilgm show --mujoco")  # checked before the work too (check_extras)
    from ilgm.physics.view import mujoco_panels

    try:
        return mujoco_panels(items)
    except RuntimeError as e:
        print(f"ilgm show: {e}: the still without MuJoCo's panel", file=sys.stderr)
        return None


def _cmd_show(args: argparse.Namespace) -> int:
    from ilgm.session.replay import replay

    if args.test is not None and args.trial is None and args.best is None:
        args.best = 1
    _compile_first()
    # said as it starts (issue 30: a 15 s `show --best 3` printed nothing until done)
    what = f"the best {args.best} trials" if (args.best or 1) > 1 else "the trial"
    print(f"ilgm show: executing {what} again ...", file=sys.stderr, flush=True)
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

        print(f"ilgm show: drawing {png} ...", file=sys.stderr, flush=True)
        beside = _mujoco_beside(args, items)
        print(f"wrote {write_still(items, png, views=views, beside=beside)}")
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


def add_run(sub) -> None:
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


def add_resume(sub) -> None:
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


def add_test(sub) -> None:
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


def add_summary(sub) -> None:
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


def add_show(sub) -> None:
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
    sh.add_argument(
        "--mujoco",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="draw MuJoCo's rendering of the final posture beside the still's views (default: "
        "on when the run's success is MuJoCo's, successModel = physics)",
    )
    sh.add_argument("--fps", type=_positive, default=12, help="animation frames a second")
    sh.add_argument(
        "--duration",
        type=positive_float,
        metavar="S",
        help="resample the animation to S seconds (default: a frame per MG step)",
    )
    sh.set_defaults(func=_cmd_show)
