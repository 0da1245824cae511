"""The LG module's weights: the five matrices' names, their initial values (uniform,
normalised over columns or, as the original simulator, over rows) and the arithmetic that
uses them: the compiled kernels, or the plain reference they are tested against."""

from __future__ import annotations

import os
from collections.abc import Mapping

import numpy as np

from . import reference

__all__ = ["BACKENDS", "INITIAL_NORMALISATIONS", "INITIAL_WEIGHT", "WEIGHT_NAMES", "WeightState"]

# Initial weight before row normalisation (original simulator, DESIGN "Facts").
INITIAL_WEIGHT: float = 0.1

WEIGHT_NAMES: tuple[str, ...] = ("W_AV", "W_AH", "W_VR", "W_HR", "W_AR")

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


class WeightState:
    """The weights as a learner's state: copies by name, their replacement, an .npz file. A
    base of ``Learner``, which holds the matrices as attributes named as WEIGHT_NAMES (None
    where a layer is absent) and forgets its last plan when they are replaced."""

    def _forget_plan(self) -> None:
        raise NotImplementedError

    def get_state(self) -> dict[str, np.ndarray]:
        """Copies of the weight matrices by name (W_VR, W_HR, W_AR only when R exists)."""
        return {
            name: getattr(self, name).copy()
            for name in WEIGHT_NAMES
            if getattr(self, name) is not None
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
