"""``ilgm reproduce``: every experiment of the paper with its budgets, every claim measured by a
rule written in advance, the figures, and a report.

>>> from ilgm.reproduce import reproduce, QUICK
>>> result = reproduce("reproduction", budget=QUICK, only="se1a,se4")   # doctest: +SKIP
>>> result.report                                                      # doctest: +SKIP
PosixPath('reproduction/report.html')

See docs/reproduction.md for each claim's rule and why.
"""

from ilgm.reproduce.claims import RECORD_KEYS, Claim, aggregate, t_interval
from ilgm.reproduce.pipeline import (
    COMPARISONS,
    EXPERIMENTS,
    ReproduceError,
    Reproduction,
    parse_only,
    reproduce,
)
from ilgm.reproduce.specs import FULL, QUICK, TINY, Budget, RunSpec, TestSpec

__all__ = [
    "COMPARISONS",
    "EXPERIMENTS",
    "FULL",
    "QUICK",
    "RECORD_KEYS",
    "TINY",
    "Budget",
    "Claim",
    "ReproduceError",
    "Reproduction",
    "RunSpec",
    "TestSpec",
    "aggregate",
    "parse_only",
    "reproduce",
    "t_interval",
]
