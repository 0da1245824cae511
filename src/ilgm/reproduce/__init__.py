"""``ilgm reproduce``: every experiment of the paper with its budgets, every claim measured by a
rule written in advance (``ilgm.reproduce.claims``: intervals that stay in range, verdicts
read from them), the figures, and a report.

>>> from ilgm.reproduce import reproduce, QUICK
>>> result = reproduce("reproduction", budget=QUICK, only="se1a,se4")   # doctest: +SKIP
>>> result.report                                                      # doctest: +SKIP
PosixPath('reproduction/report.html')

See docs/reproduction.md for each claim's rule and why.
"""

from ilgm._lazy import lazy_attributes

# The names load on first use (PEP 562), so that the CLI can import the subcommands' parsers
# (ilgm.reproduce.ablation, .ceiling_cli) without the pipeline's imports.
_WHERE = {
    "RECORD_KEYS": "claims",
    "Claim": "claims",
    "Prop": "claims",
    "aggregate": "claims",
    "COMPARISONS": "pipeline",
    "EXPERIMENTS": "pipeline",
    "ReproduceError": "pipeline",
    "Reproduction": "pipeline",
    "parse_only": "pipeline",
    "reproduce": "pipeline",
    "FULL": "specs",
    "QUICK": "specs",
    "TINY": "specs",
    "Budget": "specs",
    "RunSpec": "specs",
    "TestSpec": "specs",
}

__all__ = sorted(_WHERE)
__getattr__ = lazy_attributes(__name__, _WHERE)
