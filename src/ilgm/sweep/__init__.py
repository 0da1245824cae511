"""Sweeps over seeds and parameters (DESIGN, "Beyond one machine"), through an existing
engine: joblib's process pool locally, Dask or Ray for a cluster.

>>> from ilgm.sweep import run_sweep
>>> result = run_sweep("se1a", "0-31", {"eta": [0.25, 0.5, 1.0]},
...                    trials=2000, out="runs/se1a-eta")          # doctest: +SKIP
>>> result.table.to_pandas().groupby("eta").test_success.mean()  # doctest: +SKIP

Each point is a run folder (``OUT/eta=0.5/seed=3``); the sweep writes ``summary.parquet``,
``summary.csv`` and ``summary.png`` in ``OUT``, and run again skips the points already done.
"""

from ilgm._lazy import lazy_attributes

# The names load on first use (PEP 562), so that the CLI can import ilgm.sweep.cli's parser
# without scipy and matplotlib.
_WHERE = {
    "BACKENDS": "backends",
    "execute": "backends",
    "Point": "grid",
    "SweepError": "grid",
    "expand": "grid",
    "parse_grid": "grid",
    "parse_seeds": "grid",
    "plot_sweep": "plot",
    "t_interval": "plot",
    "MEASURES": "point",
    "PointTask": "point",
    "measures": "point",
    "run_point": "point",
    "SweepResult": "runner",
    "run_sweep": "runner",
    "sweep_table": "runner",
}

__all__ = sorted(_WHERE)
__getattr__ = lazy_attributes(__name__, _WHERE)
