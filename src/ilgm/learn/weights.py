"""The LG module's weights: the five matrices' names, their initial values (uniform,
normalised over columns or, as the original simulator, over rows) and the arithmetic that
uses them: the compiled kernels, or the plain reference they are tested against."""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from ilgm.config.profiles import switch_choices

from . import reference

__all__ = [
    "BACKENDS",
    "COUNT_NAMES",
    "INITIAL_NORMALISATIONS",
    "INITIAL_WEIGHT",
    "PRIOR_COUNT",
    "REWARD_AGGREGATES",
    "WEIGHT_NAMES",
    "WeightState",
    "mean_update",
]

# Initial weight before row normalisation (original simulator, DESIGN "Facts").
INITIAL_WEIGHT: float = 0.1

WEIGHT_NAMES: tuple[str, ...] = ("W_AV", "W_AH", "W_VR", "W_HR", "W_AR")
# rewardAggregate = mean: each weight's accumulated credit (N_xy beside W_xy), part of the state.
COUNT_NAMES: tuple[str, ...] = ("N_AV", "N_AH", "N_VR", "N_HR", "N_AR")
REWARD_AGGREGATES = switch_choices("rewardAggregate")
# The initial weight counts as this many trials of reward 0 (rewardAggregate = mean): without
# it a unit's first trial would set even a far neighbour, credited exp(-delta / 2 sigma^2) of
# it, to that trial's whole reward; with it a weight credited c << 1 moves by c eta rs, as
# eq. 16's sum moves it.
PRIOR_COUNT: float = 1.0

BACKENDS = ("numba", "numpy")


def _backend(name: str):
    # "numba": compiled kernels; "numpy": the plain reference they are tested against.
    if name == "numba":
        from . import kernels

        return kernels
    if name == "numpy":
        return reference
    raise ValueError(f"backend must be one of {BACKENDS}, got {name!r}")


INITIAL_NORMALISATIONS = ("columns", "rows")


def _initial_weights(
    n_target: int, n_source: int, value: float, normalise_over: str = "columns"
) -> np.ndarray:
    """Uniform ``value`` scaled to unit L2 norm over each column (a source unit's outgoing
    weights: every entry 1/sqrt(n_target)), or over each row (a target unit's incoming
    weights: 1/sqrt(n_source), the original simulator's Motor.fixedWeight -> normalizeWeight2).

    The default is columns: with the paper's linear normalisation (eq. 7) the initial weights
    must be small against one reward for a few hundred trials to reshape a layer of hundreds of
    units (docs/decisions.md, "Learner", initial weights).
    """
    if normalise_over not in INITIAL_NORMALISATIONS:
        raise ValueError(
            f"initial normalisation must be one of {INITIAL_NORMALISATIONS}, got {normalise_over!r}"
        )
    w = np.full((n_target, n_source), float(value))
    axis = 0 if normalise_over == "columns" else 1
    # Column-major storage: the compiled kernels run down contiguous columns.
    return np.asfortranarray(w / np.linalg.norm(w, axis=axis, keepdims=True))


def mean_update(
    W: np.ndarray, W0: np.ndarray, N: np.ndarray, k: float, y: np.ndarray, x: np.ndarray
) -> None:
    """rewardAggregate = mean, in place: eq. 16's credit C = y x^T (target code times source
    code) is added to the counts N, and W moves by C / N of the way to W0 + k (k = eta rs):

        N += C;  W += (C / N) (W0 + k - W),

    the incremental weighted mean, so W - W0 = (sum_t C_t k_t) / (PRIOR_COUNT + sum_t C_t):
    eta times the credit-weighted mean reward of the trials the weight took part in (with the
    prior's one trial of reward 0), which tends to eta times the unit's expected reward
    instead of growing with how often it was tried (eq. 16's sum)."""
    C = np.multiply.outer(y, x)
    N += C
    W += (C / N) * (W0 + k - W)


class WeightState:
    """The weights as a learner's state: copies by name, their replacement, an .npz file. A
    base of ``Learner``, which holds the matrices as attributes named as WEIGHT_NAMES (None
    where a layer is absent) and forgets its last plan when they are replaced."""

    def _forget_plan(self) -> None:
        raise NotImplementedError

    def get_state(self) -> dict[str, np.ndarray]:
        """Copies of the weight matrices by name (W_VR, W_HR, W_AR only when R exists; with
        rewardAggregate mean, the credit counts N_xy too)."""
        return {
            name: getattr(self, name).copy()
            for name in WEIGHT_NAMES + COUNT_NAMES
            if getattr(self, name, None) is not None
        }

    def set_state(self, state: Mapping[str, np.ndarray]) -> None:
        """Replace the weights by copies of ``state`` (as from get_state); shapes must match.

        Forgets the last plan, so ``learn`` needs a new plan.
        """
        current = self.get_state()
        if set(state) != set(current):
            raise ValueError(f"state has weights {sorted(state)}, expected {sorted(current)}")
        new = {}
        for name, w in current.items():
            arr = np.array(state[name], dtype=float, order="F")
            if arr.shape != w.shape:
                raise ValueError(f"{name}: shape {arr.shape}, expected {w.shape}")
            new[name] = arr
        for name, arr in new.items():
            setattr(self, name, arr)
        self._forget_plan()

    def save(self, path: str | os.PathLike[str]) -> None:
        """Write the weights to an .npz file (one array per weight matrix)."""
        np.savez(path, **self.get_state())

    def load(self, path: str | os.PathLike[str]) -> None:
        """Read weights written by ``save`` into this learner (same layer sizes)."""
        with np.load(path) as f:
            self.set_state({k: f[k] for k in f.files})
