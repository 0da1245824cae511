"""A motor-parameter layer of the LG module: a mesh plus its precomputed code tables.

Steps 3 and 7 (eqs. 9, 14) overwrite a layer's output with the population code of the chosen
unit, and Step 8 (eq. 15) reads that code's population vector. Both depend only on the chosen
unit, so they are tabulated once per layer: the hot path is then two row lookups.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh

__all__ = ["Layer"]


class Layer:
    """A layer of ``mesh.size`` units with population codes of variance ``sigma2``.

    ``spread=False``: the chosen unit's code is the unit alone (1 there, 0 elsewhere), the
    original simulator's Hand Position layer (``PopulationCode.setTombStone``; switch
    hpLearning); its population vector is then the unit's preferred value.
    """

    def __init__(self, mesh: Mesh, sigma2: float, *, spread: bool = True) -> None:
        self.mesh = mesh
        self.sigma2 = float(sigma2)
        self.size = mesh.size
        self.spread = bool(spread)
        # Row k: the population code of unit k (eq. 9 / 14), read-only because rows are
        # handed out as views.
        self.code_table = mesh.code_table(self.sigma2) if spread else np.eye(mesh.size)
        self.code_table.flags.writeable = False
        # Row k: the population vector (eq. 15) of row k of the code table.
        self.value_table = mesh.population_vectors(self.code_table)
        self.value_table.flags.writeable = False
        self.uniform = np.full(self.size, 1.0 / self.size)
        self.uniform.flags.writeable = False

    def code(self, unit: int) -> np.ndarray:
        """Population code of ``unit`` (Step 3 / Step 7), a read-only view."""
        return self.code_table[unit]

    def value(self, unit: int) -> np.ndarray:
        """Population vector of ``unit``'s code (Step 8), one value per dimension."""
        return self.value_table[unit]

    def __repr__(self) -> str:
        spread = "" if self.spread else ", spread=False"
        return f"Layer({self.mesh!r}, sigma2={self.sigma2}{spread})"
