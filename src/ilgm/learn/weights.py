"""The LG module's weights: the five matrices' names, their initial values (uniform,
normalised over columns or, as the original simulator, over rows) and the arithmetic that
uses them: the compiled kernels, or the plain reference they are tested against."""

from __future__ import annotations

import numpy as np

from . import reference

__all__ = ["BACKENDS", "INITIAL_NORMALISATIONS", "INITIAL_WEIGHT", "WEIGHT_NAMES"]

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
