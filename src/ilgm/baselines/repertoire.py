"""The grasp repertoire of a learner: what its successful test grasps are, beyond how many.

ILGM's claim is a "menu" of grasps (the paper, SE2a: "ILGM learned a 'menu' of precision
grips"; SE4: "ILGM learned a set of grasps"). Measured over the successful test trials:
the distinct grasp classes (D14) and digit sets among them, the Shannon entropy of the class
mix, and the spread of the approach directions (the Hand Position h of eq. 17).
"""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ilgm.motor.plan import hand_offset

__all__ = ["Repertoire", "approach_spread", "class_entropy", "repertoire"]


@dataclass(frozen=True)
class Repertoire:
    """``successes`` successful grasps; ``classes`` and ``digit_sets`` distinct among them;
    ``entropy`` of the class mix in bits (0: one class); ``spread`` the mean angle in degrees
    between an approach direction and their mean direction (0: one direction). nan where
    there is no success."""

    successes: int
    classes: int
    digit_sets: int
    entropy: float
    spread: float


def class_entropy(classes: Sequence[str]) -> float:
    """Shannon entropy (bits) of the mix of ``classes``; nan for none."""
    if not classes:
        return math.nan
    n = len(classes)
    h = -sum(k / n * math.log2(k / n) for k in Counter(classes).values())
    return h + 0.0  # -0.0 (one class) reads as 0


def approach_spread(approaches: Sequence[Sequence[float]]) -> float:
    """The mean angle (degrees) between each approach direction, given as (azimuth,
    elevation) in degrees, and the directions' mean (the normalised mean of their unit
    vectors, eq. 17); nan for none, 90 or more only for directions spread all round."""
    if len(approaches) == 0:
        return math.nan
    u = np.array([hand_offset(a, e, 1.0) for a, e in approaches])
    m = u.sum(axis=0)
    norm = float(np.linalg.norm(m))
    if norm < 1e-12:  # opposed directions: no mean direction
        return 90.0
    cos = np.clip(u @ (m / norm), -1.0, 1.0)
    return float(np.degrees(np.arccos(cos)).mean())


def repertoire(
    classes: Sequence[str],
    digit_sets: Sequence[Sequence[str]],
    approaches: Sequence[Sequence[float]],
) -> Repertoire:
    """The repertoire of successful grasps given by their classes, digit sets and approach
    directions (one entry each per success)."""
    if not len(classes) == len(digit_sets) == len(approaches):
        raise ValueError(
            f"one class, digit set and approach per success: got {len(classes)}, "
            f"{len(digit_sets)}, {len(approaches)}"
        )
    return Repertoire(
        successes=len(classes),
        classes=len(set(classes)),
        digit_sets=len({tuple(d) for d in digit_sets}),
        entropy=class_entropy(classes),
        spread=approach_spread(approaches),
    )
