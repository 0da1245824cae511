"""The ceiling diagnostic's scope: the experiments it covers, the test whose success is each
one's "learned" column, and its default number of random plans. Apart from the computation
(``ilgm.reproduce.ceiling``) and its command (``.ceiling_cli``), which both read it, so that
neither imports the other and the CLI builds its help without numpy."""

from __future__ import annotations

__all__ = ["CEILING_EXPERIMENTS", "DEFAULT_PLANS", "MAIN_TEST"]

# The experiments (reproduce keys) and the config each loads.
CEILING_EXPERIMENTS: dict[str, str] = {
    "se1a": "se1a",
    "se1b": "se1b",
    "se2a": "se2a",
    "se2b": "se2b",
    "se3a": "se3a",
    "se3b": "se3b",
    "se4": "se4",
}
# The reproduction's test whose success is the "learned" column, by experiment ("test" else).
MAIN_TEST: dict[str, str] = {"se3a": "hundred", "se3b": "hundred", "se4": "untrained100"}
DEFAULT_PLANS = 200
