"""The bounds on values that enter from outside (the command line, the Python API), checked
once where they enter, never in a trial (issue 25): seeds, counts, durations and object
locations. Pure Python, no heavy imports: the CLI's parsers use it before numpy loads.

Each check returns the value (normalised) or raises ``BoundError`` (a ``ValueError``) whose
one-line message names the argument, the value and the limit.
"""

from __future__ import annotations

import math
import operator
from typing import Any

# numpy's generators take any non-negative whole number, but a seed is recorded in run.json,
# the TOML config and the logs' int64 columns: 0 .. 2**63 - 1 is what every one holds.
SEED_MAX = 2**63 - 1

# The shoulder (body.arm_hand.SHOULDER) and the farthest any effector reaches from it: the
# chain's offsets summed for the longest Reach2Target point of either hand model
# (body.arm_hand.arm_reach_length; tests/test_bounds.py checks both figures against the body).
SHOULDER = (0.0, 0.0, -750.0)
ARM_REACH = 1858.0
# Lengths and object distances from the shoulder: at most this many units, about five times
# the arm's reach: farther is out of any grasp, and a trial's transport steps grow with the
# distance (1e7 units cost seconds and gigabytes, 1e308 overflows).
MAX_LENGTH = 10_000.0


class BoundError(ValueError):
    """A value out of its bounds; the message names the argument."""


class ReachWarning(UserWarning):
    """An object's centre within MAX_LENGTH but beyond the arm's reach: every trial there
    fails (issue 24 d: such a test reported 0 success and said nothing)."""


def _fmt(v: float) -> str:
    return f"{v:g}"


def whole(value: Any, name: str) -> int:
    """``value`` as a Python int (numpy integers included; bools, floats and text refused)."""
    if isinstance(value, bool):
        raise BoundError(f"{name} must be a whole number, got {value!r}")
    try:
        return operator.index(value)
    except TypeError:
        raise BoundError(f"{name} must be a whole number, got {value!r}") from None


def count(value: Any, name: str, minimum: int = 1) -> int:
    """A count (trials, jobs, seeds, plans): a whole number >= ``minimum``."""
    n = whole(value, name)
    if n < minimum:
        raise BoundError(f"{name} must be at least {minimum}, got {n}")
    return n


def seed(value: Any, name: str = "seed") -> int:
    """A seed: a whole number in 0 .. SEED_MAX."""
    s = whole(value, name)
    if not 0 <= s <= SEED_MAX:
        raise BoundError(f"{name} = {s} is outside the seeds' range 0 to 2**63 - 1 ({SEED_MAX})")
    return s


def positive(value: Any, name: str, maximum: float | None = None) -> float:
    """A finite number > 0 (a duration, a size), at most ``maximum`` when given."""
    if isinstance(value, bool):
        raise BoundError(f"{name} must be a number, got {value!r}")
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise BoundError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(x) or x <= 0:
        raise BoundError(f"{name} must be a positive number, got {value!r}")
    if maximum is not None and x > maximum:
        raise BoundError(f"{name} = {_fmt(x)} is above its bound {_fmt(maximum)}")
    return x


def object_center(center: Any, name: str = "object centre") -> tuple[float, float, float]:
    """An object's centre: three finite numbers within MAX_LENGTH of the shoulder."""
    try:
        xyz = tuple(float(v) for v in center)
    except (TypeError, ValueError):
        raise BoundError(f"{name} must be three numbers x, y, z, got {center!r}") from None
    if len(xyz) != 3 or not all(math.isfinite(v) for v in xyz):
        raise BoundError(f"{name} must be three finite numbers x, y, z, got {center!r}")
    # hypot of the differences: no overflow to inf on its way, so 1e308 gets its own number
    d = math.hypot(*(a - b for a, b in zip(xyz, SHOULDER, strict=True)))
    if not d <= MAX_LENGTH:
        where = ", ".join(_fmt(v) for v in xyz)
        raise BoundError(
            f"{name} ({where}) is {_fmt(d)} units from the shoulder, beyond the bound of "
            f"{_fmt(MAX_LENGTH)} (about five times the arm's reach of {_fmt(ARM_REACH)})"
        )
    return xyz  # type: ignore[return-value]


def beyond_reach(center: Any, name: str = "object centre") -> str | None:
    """A one-line note when ``center`` (three numbers, as checked by ``object_center``) lies
    beyond the arm's reach from the shoulder (ARM_REACH units), else None."""
    xyz = tuple(float(v) for v in center)
    d = math.hypot(*(a - b for a, b in zip(xyz, SHOULDER, strict=True)))
    if d <= ARM_REACH:
        return None
    where = ", ".join(_fmt(v) for v in xyz)
    shoulder = ", ".join(_fmt(v) for v in SHOULDER)
    return (
        f"{name} ({where}) is {d:.0f} units from the shoulder ({shoulder}), beyond the "
        f"arm's reach of {_fmt(ARM_REACH)}: no trial there can reach it"
    )
