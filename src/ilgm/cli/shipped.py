"""The commands about what ships with the package: the experiments (`ilgm list`), their
resource files (`ilgm config show NAME`) and the demo grasp (`ilgm demo`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ilgm.cli.common import EXIT_ERROR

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


def add_list(sub) -> None:
    li = sub.add_parser(
        "list",
        help="list the experiments",
        description="The shipped experiments and sub-experiments.",
    )
    li.set_defaults(func=_cmd_list)


def add_config(sub) -> None:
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


def add_demo(sub) -> None:
    d = sub.add_parser("demo", help="execute one hand-made grasp plan and render it to a PNG")
    d.add_argument("--out", type=Path, default=Path("ilgm-demo.png"), help="output PNG")
    d.set_defaults(func=_cmd_demo)
