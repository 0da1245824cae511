"""What the `ilgm` commands share: their exit statuses, the parser class (its hint for a
negative value read as an option), the argument types and the profile option, and the compile
before a command's work. Light: none of numpy, numba, scipy or matplotlib (`ilgm --help`)."""

from __future__ import annotations

import argparse
import math
import re
import sys

from ilgm import bounds
from ilgm.argtypes import positive_int
from ilgm.config.profiles import PROFILES  # light: no numpy

EXIT_ERROR = 2
EXIT_INTERRUPTED = 130  # the shell's convention for SIGINT


def _compile_first(quiet: bool = False) -> None:
    """Compile the kernels before a command's own work, saying so when it takes long (a cold
    cache), so that no training time and no progress bar includes it."""
    from ilgm.warmup import compile_kernels

    compile_kernels(quiet=quiet)


# The commands on a run folder whose config may ask for MuJoCo (its trials are run again).
_ON_A_RUN = ("resume", "test", "show")


def _folder_needs_physics(folder) -> bool:
    """A run folder's config.toml says successModel = physics (read as text: light)."""
    import tomllib
    from pathlib import Path

    try:
        values = tomllib.loads((Path(folder) / "config.toml").read_text())
    except (OSError, ValueError, UnicodeDecodeError):
        return False  # the command itself says what is wrong with the folder
    return any(k.lower() == "successmodel" and v == "physics" for k, v in values.items())


def check_extras(args: argparse.Namespace) -> None:
    """Before a command's work: a profile, a ``--set`` or a run folder that needs MuJoCo
    without it installed raises MissingExtra (one line naming the extra; issue 30)."""
    from ilgm.config.extras import mujoco_installed, physics_asked, require_physics

    if mujoco_installed():
        return
    what = physics_asked(getattr(args, "profile", None), getattr(args, "set", None) or ())
    if what is None and args.command == "physics":
        what = "ilgm physics"
    if what is None and args.command == "show" and getattr(args, "mujoco", None):
        what = "ilgm show --mujoco"
    folder = getattr(args, "run_dir", None)
    if what is None and args.command in _ON_A_RUN and folder is not None:
        if _folder_needs_physics(folder):
            what = f"{folder} (successModel = physics)"
    if what is not None:
        require_physics(what)


def _pct(x: float) -> str:
    return "n/a" if math.isnan(x) else f"{100 * x:.1f}%"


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


def _close(word: str, candidates, quoted: bool = False) -> str:
    """ "; did you mean X?" for the candidate closest to a misspelt ``word``, or ""."""
    import difflib

    hit = difflib.get_close_matches(word, list(candidates), n=1, cutoff=0.6)
    if not hit:
        return ""
    return f"; did you mean '{hit[0]}'?" if quoted else f"; did you mean {hit[0]}?"


class _Parser(argparse.ArgumentParser):
    """argparse with the error first, on one line, and a suggestion where it can make one
    (issue 30): a misspelt option (`--trails`: did you mean --trials?) named by the command
    it was typed after, a misspelt choice (`--profile mujuco`: did you mean 'mujoco'?), and a
    hint where it reads a negative value as an option: `--object-at -200,-300,500` said only
    "expected one argument" (issue 24 c). Subparsers are of this class too (add_subparsers
    makes them of their parent's)."""

    def parse_args(self, args=None, namespace=None):  # type: ignore[override]
        ns, extras = self.parse_known_args(args, namespace)
        if extras:  # said by the (sub)command they were typed after, not the top level
            parser = self._innermost(ns)
            parser.error(parser._unrecognized(extras))
        return ns

    def _innermost(self, ns: argparse.Namespace) -> _Parser:
        for action in self._actions:
            if isinstance(action, argparse._SubParsersAction):
                sub = action.choices.get(getattr(ns, action.dest, None) or "")
                if isinstance(sub, _Parser):
                    return sub._innermost(ns)
        return self

    def _unrecognized(self, extras: list[str]) -> str:
        message = f"unrecognized arguments: {' '.join(extras)}"
        options = [o for o in self._option_string_actions if o.startswith("--")]
        for word in extras:
            if word.startswith("--"):
                hint = _close(word.split("=", 1)[0], options)
                if hint:
                    return message + hint
        return message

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
        m = re.match(r"argument (\S+): invalid choice: '([^']*)' \(choose from (.*)\)$", message)
        if m:
            message += _close(m.group(2), re.findall(r"'([^']*)'", m.group(3)), quoted=True)
        # the error first, on one line; the usage after it (not four lines before it)
        self.exit(2, f"{self.prog}: error: {message}\n{self.format_usage()}")


_ARGV: list[str] | None = None  # main's argv, for the parser's hint
