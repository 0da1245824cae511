"""A sweep's points: seeds x the cartesian product of swept tag values, and their folders.

``parse_seeds("0-3,8")`` and ``parse_grid(["eta=0.25,0.5", ...])`` read the CLI's forms;
``expand`` makes the points, each with a folder name (``Randomness=0.9/eta=0.5/seed=3``)
that encodes its parameters and is safe on any file system.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass

from ilgm import bounds
from ilgm.config import ConfigError
from ilgm.config.errors import Problem
from ilgm.config.schema import resolve_tag

__all__ = ["Point", "SweepError", "expand", "folder_value", "parse_grid", "parse_seeds"]

# Tags a sweep sets itself: the seed from --seeds, MAXBABBLE from --trials.
RESERVED = {"seed": "--seeds", "MAXBABBLE": "--trials"}
_SAFE = re.compile(r"[A-Za-z0-9._+-]")


class SweepError(ValueError):
    """A bad sweep request (seeds, grid, backend, output folder); the message says what to
    change. Config problems raise ``ilgm.config.ConfigError`` instead."""


# Points in one sweep at most (each is a run folder; 100,000 are days of work and a folder
# that listings choke on): checked before any list of them is built.
MAX_POINTS = 100_000


def parse_seeds(text: str | int | Iterable[int]) -> list[int]:
    """``"0-31"``, ``"0,3,5"``, ``"0-3,8"`` (or an int, or ints) as a list of seeds, in the
    order given; each seed at most once."""
    if isinstance(text, int):
        items: list[int] = [text]
    elif isinstance(text, str):
        items = []
        for part in text.split(","):
            part = part.strip()
            m = re.fullmatch(r"(\d+)(?:\s*-\s*(\d+))?", part)
            if not m:
                raise SweepError(
                    f"seeds {text!r}: {part!r} is not a seed or a range "
                    "(use e.g. 0-31, 0,3,5 or 0-3,8)"
                )
            lo = int(m.group(1))
            hi = int(m.group(2)) if m.group(2) is not None else lo
            if hi < lo:
                raise SweepError(f"seeds {text!r}: range {part!r} runs backwards")
            if len(items) + hi - lo + 1 > MAX_POINTS:  # before a list of them is made
                raise SweepError(
                    f"seeds {text!r}: more than {MAX_POINTS} seeds (each a run folder); "
                    "split the sweep"
                )
            items.extend(range(lo, hi + 1))
    else:
        items = [int(s) for s in text]
    if not items:
        raise SweepError("no seeds given")
    seen: set[int] = set()
    for s in items:
        try:
            bounds.seed(s, "seed")
        except bounds.BoundError as e:
            raise SweepError(str(e)) from None
        if s in seen:
            raise SweepError(f"seed {s} given twice")
        seen.add(s)
    return items


def _canonical(tag: str, source: str) -> str:
    try:
        name = resolve_tag(tag.strip())
    except Problem as p:
        raise ConfigError(p.reason, source=source, tag=tag.strip()) from None
    if name in RESERVED:
        raise ConfigError(
            f"{name} cannot be swept with --set; use {RESERVED[name]}", source=source, tag=name
        )
    return name


def check_grid(grid: Mapping[str, Sequence[object]], source: str = "--set") -> dict[str, list[str]]:
    """``grid`` with canonical tag names and its values as text (read like a resource file's,
    so that the folder names and run.json say what was asked); every list non-empty, no tag
    or value twice."""
    out: dict[str, list[str]] = {}
    for tag, values in grid.items():
        name = _canonical(str(tag), source)
        if name in out:
            raise ConfigError(f"tag '{name}' given twice", source=source, tag=name)
        if isinstance(values, str | bytes) or not isinstance(values, Sequence):
            values = [values]  # a single value: a sweep of one
        texts = [_text(v) for v in values]
        if not texts:
            raise ConfigError(f"{name} has no values to sweep", source=source, tag=name)
        for v in texts:
            if not v:
                raise ConfigError(f"{name} has an empty value", source=source, tag=name)
            if texts.count(v) > 1:
                raise ConfigError(f"{name}: value '{v}' given twice", source=source, tag=name)
        out[name] = texts
    return out


def _text(value: object) -> str:
    if isinstance(value, bool):
        return "on" if value else "off"
    if isinstance(value, tuple | list):
        return " ".join(_text(v) for v in value)
    return str(value).strip()


def parse_grid(items: Iterable[str], source: str = "--set") -> dict[str, list[str]]:
    """``["eta=0.25,0.5,1.0", "Randomness=0.9"]`` (the CLI's ``--set`` values) as a grid:
    tag -> values, commas separating values (a value may hold spaces: ``"objectTILT=0 90,45"``
    sweeps "0 90" and "45")."""
    raw: dict[str, list[str]] = {}
    for item in items:
        tag, sep, values = item.partition("=")
        if not sep or not tag.strip():
            raise ConfigError(f"'{item}' is not TAG=VALUE[,VALUE...]", source=source)
        name = _canonical(tag, source)
        if name in raw:
            raise ConfigError(f"tag '{name}' given twice", source=source, tag=name)
        raw[name] = [v.strip() for v in values.split(",")]
    return check_grid(raw, source)


def folder_value(text: str) -> str:
    """``text`` safe as part of a folder name on POSIX and Windows: characters other than
    letters, digits and ``._+-`` as %XX (UTF-8), so that distinct values stay distinct."""
    out = "".join(
        c if _SAFE.fullmatch(c) else "".join(f"%{b:02X}" for b in c.encode()) for c in text
    )
    if out.endswith("."):  # Windows drops a trailing dot
        out = out[:-1] + "%2E"
    return out


@dataclass(frozen=True)
class Point:
    """One point of a sweep: its swept values (tag -> text, in the grid's order) and seed."""

    params: tuple[tuple[str, str], ...]
    seed: int

    @property
    def overrides(self) -> dict[str, str]:
        return dict(self.params)

    @property
    def key(self) -> str:
        """The folder, relative to the sweep's: one level per tag, sorted by name (so the
        order of --set options does not move a point), then the seed."""
        parts = [f"{t}={folder_value(v)}" for t, v in sorted(self.params, key=_sort_key)]
        return "/".join([*parts, f"seed={self.seed}"])

    @property
    def label(self) -> str:
        return " ".join([*(f"{t}={v}" for t, v in self.params), f"seed={self.seed}"])


def _sort_key(item: tuple[str, str]) -> tuple[str, str]:
    return item[0].lower(), item[0]


def expand(seeds: Sequence[int], grid: Mapping[str, Sequence[str]]) -> list[Point]:
    """Every point, grid values outermost (in the order given) and seeds innermost."""
    tags = list(grid)
    n = len(seeds) * math.prod(len(grid[t]) for t in tags)
    if n > MAX_POINTS:
        raise SweepError(
            f"{n} points ({len(seeds)} seeds x "
            + " x ".join(f"{len(grid[t])} {t}" for t in tags)
            + f"): at most {MAX_POINTS} (each a run folder); split the sweep"
        )
    points = [
        Point(tuple(zip(tags, combo, strict=True)), seed)
        for combo in itertools.product(*(grid[t] for t in tags))
        for seed in seeds
    ]
    # Case-insensitive file systems (macOS, Windows) would merge folders differing in case.
    seen: dict[str, Point] = {}
    for p in points:
        k = p.key.lower()
        if k in seen:
            raise SweepError(f"points {seen[k].label!r} and {p.label!r} would share a folder")
        seen[k] = p
    return points


def typed_values(values: Sequence[str]) -> list[int] | list[float] | list[str]:
    """A tag's swept values as the table stores them: ints if all are whole numbers, floats
    if all are numbers, else the text (one type per column, so that plots can order them)."""
    for kind in (int, float):
        try:
            return [kind(v) for v in values]  # type: ignore[return-value]
        except ValueError:
            pass
    return list(values)
