"""Sweeps over seeds and parameters (DESIGN, "Beyond one machine"), through an existing
engine: joblib's process pool locally, Dask or Ray for a cluster.

>>> from ilgm.sweep import run_sweep
>>> result = run_sweep("se1a", "0-31", {"eta": [0.25, 0.5, 1.0]},
...                    trials=2000, out="runs/se1a-eta")          # doctest: +SKIP
>>> result.table.to_pandas().groupby("eta").test_success.mean()  # doctest: +SKIP

Each point is a run folder (``OUT/eta=0.5/seed=3``); the sweep writes ``summary.parquet``,
``summary.csv`` and ``summary.png`` in ``OUT``, and run again skips the points already done.
"""

from ilgm.sweep.backends import BACKENDS, execute
from ilgm.sweep.grid import Point, SweepError, expand, parse_grid, parse_seeds
from ilgm.sweep.plot import plot_sweep, t_interval
from ilgm.sweep.point import MEASURES, PointTask, measures, run_point
from ilgm.sweep.runner import SweepResult, run_sweep, sweep_table

__all__ = [
    "BACKENDS",
    "MEASURES",
    "Point",
    "PointTask",
    "SweepError",
    "SweepResult",
    "execute",
    "expand",
    "measures",
    "parse_grid",
    "parse_seeds",
    "plot_sweep",
    "run_point",
    "run_sweep",
    "sweep_table",
    "t_interval",
]
