"""Argument types shared by the command-line parsers (`ilgm ...` and its subcommands): each
reads its text and applies the bound of ``ilgm.bounds`` there, where the value enters."""

from __future__ import annotations

import argparse

from ilgm import bounds


def _int(text: str) -> int:
    try:
        return int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a whole number") from None


def positive_int(text: str) -> int:
    """A whole number >= 1, or an argparse error naming the value."""
    n = _int(text)
    if n < 1:
        raise argparse.ArgumentTypeError(f"{n} must be at least 1")
    return n


def nonnegative_int(text: str) -> int:
    """A whole number >= 0 (an index: trial N, 0-based)."""
    n = _int(text)
    if n < 0:
        raise argparse.ArgumentTypeError(f"{n} must not be negative")
    return n


def seed(text: str) -> int:
    """A seed within the generator's range (``bounds.SEED_MAX``)."""
    n = _int(text)
    if not 0 <= n <= bounds.SEED_MAX:
        raise argparse.ArgumentTypeError(
            f"{n} is outside the seeds' range 0 to 2**63 - 1 ({bounds.SEED_MAX})"
        )
    return n


def positive_float(text: str) -> float:
    """A finite number > 0 (a duration in seconds)."""
    try:
        return bounds.positive(text, "the value")
    except bounds.BoundError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a positive number") from None
