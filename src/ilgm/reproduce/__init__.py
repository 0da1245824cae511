"""``ilgm reproduce``: every experiment of the paper with its budgets, every claim measured by a
rule written in advance (``ilgm.reproduce.claims``: intervals that stay in range, verdicts
read from them), the figures, and a report.

>>> from ilgm.reproduce import reproduce, QUICK
>>> result = reproduce("reproduction", budget=QUICK, only="se1a,se4")   # doctest: +SKIP
>>> result.report                                                      # doctest: +SKIP
PosixPath('reproduction/report.html')

See docs/reproduction.md for each claim's rule and why.
"""

from ilgm.reproduce.claims import RECORD_KEYS, Claim, Prop, aggregate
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
    "Prop",
    "ReproduceError",
    "Reproduction",
    "RunSpec",
    "TestSpec",
    "aggregate",
    "parse_only",
    "reproduce",
]
