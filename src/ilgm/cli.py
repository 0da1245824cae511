"""The `ilgm` command line."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path


def _cmd_demo(args: argparse.Namespace) -> int:
    from ilgm.motor import MotorPlan, execute
    from ilgm.viz.render import render_trial
    from ilgm.world import Scene, Sphere

    scene = Scene(Sphere(132.0, (0.0, -350.0, 450.0)))
    # A grasp from the right side with the forearm supinated (thumb up).
    plan = MotorPlan(0.5, (90.0, 0.0, 250.0), (-90.0, 0.0, 0.0))
    trial = execute(plan, scene, reach_target="INDEX1")
    annotation = None
    try:
        from ilgm.trial import evaluate_trial

        ev = evaluate_trial(trial, scene)
        annotation = f"E_min = {ev.error.value:.3f}, rs = {ev.reward:.3f}"
    except ImportError:  # the stability module is optional for the demo
        pass
    out = render_trial(
        trial,
        scene,
        args.out,
        title="ILGM demo grasp: sphere, approach from the right, wrist supinated",
        annotation=annotation,
    )
    print(f"wrote {out}")
    print(f"{trial.outcome}: {', '.join(trial.contact_segments) or 'no contacts'}")
    if annotation:
        print(annotation)
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="ilgm",
        description="ILGM, the Infant Learning to Grasp Model (Oztop, Bradley & Arbib 2004)",
    )
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="execute one hand-made grasp plan and render it to a PNG")
    d.add_argument("--out", type=Path, default=Path("ilgm-demo.png"), help="output PNG")
    d.set_defaults(func=_cmd_demo)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    return int(args.func(args) or 0)


if __name__ == "__main__":
    sys.exit(main())
