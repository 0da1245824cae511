"""A motor-parameter layer of the LG module: a mesh plus its precomputed code tables.

Steps 3 and 7 (eqs. 9, 14) overwrite a layer's output with the population code of the chosen
unit, and Step 8 (eq. 15) reads that code's population vector. Both depend only on the chosen
unit, so they are tabulated once per layer: the hot path is then two row lookups. A layer
above TABLE_UNITS units keeps only the population vectors (N x ndim) and computes a code when
asked for, so its memory grows linearly with its units.
"""

from __future__ import annotations

import numpy as np

from .mesh import Mesh

__all__ = ["Layer"]


# Layers of at most this many units keep their codes as an N x N table (8 MB at 1024); larger
# ones compute a code when asked for. Every shipped experiment's layers are below it.
TABLE_UNITS = 1024
BLOCK = 128  # rows of codes per product when the population vectors are tabulated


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
        # handed out as views. Kept as a table (a row lookup per Step 3 / 7) up to
        # TABLE_UNITS units; above, each code is computed when asked for (the same numbers:
        # a row of the table is exactly the unit's own code), so memory stays linear in the
        # units (issue 10).
        self.code_table: np.ndarray | None = None
        if self.size <= TABLE_UNITS:
            self.code_table = np.stack([self._own_code(u) for u in range(self.size)])
            self.code_table.flags.writeable = False
        # Row k: the population vector (eq. 15) of unit k's code, computed BLOCK rows at a
        # time (the same numbers as one product over the whole table: tests/learn).
        self.value_table = np.empty((self.size, mesh.ndim))
        for i in range(0, self.size, BLOCK):
            rows = range(i, min(i + BLOCK, self.size))
            codes = np.stack([self.code(u) for u in rows])
            self.value_table[i : i + len(rows)] = mesh.population_vectors(codes)
        self.value_table.flags.writeable = False
        self.uniform = np.full(self.size, 1.0 / self.size)
        self.uniform.flags.writeable = False

    def _own_code(self, unit: int) -> np.ndarray:
        if self.spread:
            return self.mesh.population_code(unit, self.sigma2)
        code = np.zeros(self.size)
        code[int(unit)] = 1.0
        return code

    def code(self, unit: int) -> np.ndarray:
        """Population code of ``unit`` (Step 3 / Step 7), read-only."""
        if self.code_table is not None:
            return self.code_table[unit]
        code = self._own_code(unit)
        code.flags.writeable = False
        return code

    def value(self, unit: int) -> np.ndarray:
        """Population vector of ``unit``'s code (Step 8), one value per dimension."""
        return self.value_table[unit]

    def __repr__(self) -> str:
        spread = "" if self.spread else ", spread=False"
        return f"Layer({self.mesh!r}, sigma2={self.sigma2}{spread})"
