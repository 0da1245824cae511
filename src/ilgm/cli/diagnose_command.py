"""``ilgm diagnose RUN``: why a trained learner's distributions stay flat (issue 31, item 1).

The computation is ``ilgm.analysis.concentration``; this module is the command's parser and
what it prints.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from ilgm.argtypes import positive_float


def add_diagnose(sub) -> None:
    d = sub.add_parser(
        "diagnose",
        help="how concentrated a trained run's distributions are, and why",
        description="For a run folder: per layer (V, H, R), per input condition (SE4: per grid "
        "node) and per saved weight snapshot, the peak probability against uniform, the "
        "entropy, the mass on the units of plans that held (from the run's log) and the units "
        "at eq. 6's rectified zero, with the run's activation and the other one (eq. 7 or the "
        "softmax of footnote 1); the training budget per condition; the weights against one "
        "trial's step (eta_xy, rs_neg). A table on stdout, diagnose.json and diagnose.png in "
        "RUN/diagnose (or --out).",
    )
    d.add_argument("run_dir", type=Path, metavar="RUN")
    d.add_argument("--out", type=Path, metavar="DIR", help="folder for the JSON and the figure")
    d.add_argument(
        "--temperature",
        type=positive_float,
        metavar="T",
        help="the softmax's temperature for the comparison, in units of each layer's rate "
        "(default: the run's softmaxTemperature)",
    )
    d.add_argument("--no-figure", action="store_true", help="the table and the JSON only")
    d.set_defaults(func=_cmd_diagnose)


def _cmd_diagnose(args: argparse.Namespace) -> int:
    from ilgm.analysis.concentration import format_report, write_report

    report, paths = write_report(
        args.run_dir, args.out, temperature=args.temperature, figure=not args.no_figure
    )
    print(format_report(report))
    for path in paths.values():
        print(f"wrote {path}")
    return 0
