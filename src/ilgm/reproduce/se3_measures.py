"""SE3's measures of the executed test trials, per dowel orientation: stable successes and
Lockman grasps, the class of the error curves (constant or not), Lockman's score over the
reach, and the wrist's final posture (supinated or pronated)."""

from __future__ import annotations

import numpy as np

from ilgm.reproduce.base import share
from ilgm.reproduce.data import TestData
from ilgm.reproduce.runner import SCORE_T

TILTS = (0.0, 45.0, 90.0)
TILT_NAME = {0.0: "horizontal", 45.0: "diagonal", 90.0: "vertical"}
# The paper's SE3a counts of 10 (Results, SE3a): stable (our criterion), Lockman's criterion.
PAPER_STABLE = {0.0: 6, 45.0: 0, 90.0: 4}
PAPER_LOCKMAN = {0.0: 8, 45.0: 7, 90.0: 5}
SUPINATED_BELOW = -90.0  # final wrist bank (deg): below this the forearm is supinated
PRONATED_ABOVE = -45.0  # above this it is pronated (0 = palm down)
PER_ORIENTATION = 100
VERTICAL = 64


# -- measures -----------------------------------------------------------------------------------


def at_tilt(test: TestData, tilt: float) -> np.ndarray:
    return np.isclose(np.asarray(test["tilt"], dtype=float), tilt)


def counts_by_tilt(test: TestData) -> dict[float, tuple[int, int, int]]:
    """tilt -> (stable successes, Lockman grasps, trials)."""
    out = {}
    for t in TILTS:
        m = at_tilt(test, t)
        out[t] = (
            int(np.asarray(test["success"], dtype=bool)[m].sum()),
            int(np.asarray(test["lockman"], dtype=bool)[m].sum()),
            int(m.sum()),
        )
    return out


def constant_share_of_errors(test: TestData) -> tuple[float, int]:
    """Share of constant error curves among the trials that are not stable successes, and how
    many such trials there are."""
    bad = ~np.asarray(test["success"], dtype=bool)
    const = np.asarray(test["constant"], dtype=bool)[bad]
    return share(const.sum(), bad.sum()), int(bad.sum())


def scores(test: TestData) -> np.ndarray:
    """Lockman's score at SCORE_T of each test trial, shape (trials, len(SCORE_T))."""
    return np.asarray(test["score"], dtype=float).reshape(-1, len(SCORE_T))


def mean_scores(test: TestData) -> np.ndarray:
    """Mean Lockman score at SCORE_T over the test's trials."""
    s = scores(test)
    return s.mean(axis=0) if len(s) else np.full(len(SCORE_T), np.nan)


def wrist_posture_counts(test: TestData, tilt: float = 0.0) -> tuple[int, int]:
    """(supinated, pronated) successful grasps at ``tilt``, by the final wrist bank."""
    ok = np.asarray(test["success"], dtype=bool) & at_tilt(test, tilt)
    bank = np.asarray(test["wrist_bank_deg"], dtype=float)[ok]
    return int((bank < SUPINATED_BELOW).sum()), int((bank > PRONATED_ABOVE).sum())
