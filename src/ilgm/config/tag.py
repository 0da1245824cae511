"""One tag of a simulation config: its kind (int, float, choice, bool, floats), default,
range and provenance, and how a value written for it is read, checked and written back; with
the bounds (issue 10) that keep every value inside what the model can run."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ilgm import bounds
from ilgm.config.errors import Problem

NA = "N/A"  # the paper's marker for an absent layer or loop level

# Bounds with reasons (issue 10), checked before anything runs:
# - a layer's own memory is linear in its units (learn/layer.py tabulates codes only up to
#   1024 units), but the weights between two layers grow as the product of their units
#   (W_HR): at most MAX_LAYER_UNITS units a layer (2048 x 2048 weights: 32 MB; the paper's
#   largest layer has 1000);
# - lengths at most MAX_LENGTH units, about six times the arm's reach (upper arm 800 +
#   forearm 700 + hand, docs/body.md): farther is out of any grasp, and keeps the compiled
#   trial's arithmetic far from overflow;
# - trials at most MAX_TRIALS (a billion: days at thousands of trials a second), learning
#   rates and weights of the cost at most MAX_RATE (the paper's are below 1).
MAX_LAYER_UNITS = 2048
MAX_LENGTH = bounds.MAX_LENGTH  # one figure for the config and the API (ilgm.bounds)
MAX_TRIALS = 1_000_000_000
MAX_RATE = 1000.0
MAX_CONDITIONS = 1000  # objectTILT values (one input condition each)
_BOUNDS = {MAX_LAYER_UNITS, MAX_LENGTH, MAX_TRIALS, MAX_RATE, 1e6, bounds.SEED_MAX}

_TRUE = ("on", "true", "yes", "1")
_FALSE = ("off", "false", "no", "0")
_AUTO = "auto"


@dataclass(frozen=True)
class Tag:
    """One tag. ``kind`` is int | float | choice | bool | floats (a list of floats).
    ``na``: N/A allowed (stored as None). ``auto``: the default is computed from other tags
    (stored as None until resolved; "auto" in a file asks for it explicitly)."""

    name: str
    kind: str
    default: Any
    group: str
    doc: str
    # "paper": Appendix 3 names it and gives the default; "ours": the paper leaves it open;
    # "paper tag, our default": named by the paper, but no default example given.
    origin: str = "paper"
    na: bool = False
    auto: bool = False
    lo: float | None = None
    hi: float | None = None
    lo_open: bool = False  # lo excluded (> lo rather than >= lo)
    choices: tuple[str, ...] = ()
    # Accepted spellings -> the canonical value (as text): objectType's "dowel" -> cylinder, a
    # switch's "paper" / "original" -> its value in that profile.
    aliases: tuple[tuple[str, str], ...] = ()
    note: str = ""  # appended to a bad value's message (e.g. the aliases a switch accepts)

    # -- reading -------------------------------------------------------------------------

    def parse_tokens(self, tokens: list[str]) -> Any:
        """The value of this tag from the whitespace-separated words of a resource line."""
        if not tokens:
            raise Problem(self.name, f"{self.name} has no value")
        if self.kind == "floats":
            words = [w for t in tokens for w in t.strip("[]").split(",") if w]
            if len(words) == 1 and _is_na(words[0]):
                return self._none(words[0])
            if not words:
                raise Problem(self.name, f"{self.name} has no value")
            return tuple(self._float(w) for w in words)
        if len(tokens) > 1:
            raise Problem(
                self.name, f"{self.name} takes one value, got {len(tokens)}: {' '.join(tokens)}"
            )
        return self._parse_word(tokens[0])

    def coerce(self, value: Any) -> Any:
        """A Python value (from TOML, an override dict or the dataclass constructor) made into
        this tag's type; strings go through the resource-file reading."""
        if isinstance(value, str):
            return self.parse_tokens(value.split())
        if value is None:
            return self._none(NA)
        if self.kind == "bool":
            if isinstance(value, bool):
                return value
            raise Problem(self.name, f"{self.name} must be on or off, got {value!r}")
        if self.kind == "floats":
            if isinstance(value, int | float) and not isinstance(value, bool):
                value = (value,)
            if not isinstance(value, list | tuple) or not value:
                raise Problem(self.name, f"{self.name} must be a list of numbers, got {value!r}")
            return tuple(self._number(v, float) for v in value)
        if self.kind == "choice":
            raise Problem(self.name, f"{self.name} must be one of {self._choice_list()}")
        return self._number(value, int if self.kind == "int" else float)

    def check(self, value: Any) -> Any:
        """The value if it is inside this tag's range, else a Problem that names the range."""
        if value is None or self.kind in ("choice", "bool"):
            return value
        for v in value if self.kind == "floats" else (value,):
            low_bad = self.lo is not None and (v <= self.lo if self.lo_open else v < self.lo)
            high_bad = self.hi is not None and v > self.hi
            bounded = self.hi in _BOUNDS  # an upper bound for safety, not the tag's range
            if low_bad and bounded:
                op = ">" if self.lo_open else ">="
                raise Problem(self.name, f"{self.name} = {_fmt(v)} must be {op} {_fmt(self.lo)}")
            if high_bad and bounded:
                raise Problem(
                    self.name,
                    f"{self.name} = {_fmt(v)} is above its bound {_fmt(self.hi)} "
                    '(docs/resource-files.md, "Bounds")',
                )
            if low_bad or high_bad:
                raise Problem(self.name, f"{self.name} = {_fmt(v)} {self.range_text()}")
        return value

    def range_text(self) -> str:
        """'is outside [0, 1]', 'must be > 0', ... as the message after 'TAG = value'."""
        op = ">" if self.lo_open else ">="
        if self.lo is not None and self.hi is not None:
            left = "(" if self.lo_open else "["
            return f"is outside {left}{_fmt(self.lo)}, {_fmt(self.hi)}]"
        if self.lo is not None:
            return f"must be {op} {_fmt(self.lo)}"
        if self.hi is not None:
            return f"must be <= {_fmt(self.hi)}"
        return ""

    # -- writing -------------------------------------------------------------------------

    def format_res(self, value: Any) -> str:
        if value is None:
            return NA
        if self.kind == "bool":
            return "on" if value else "off"
        if self.kind == "floats":
            return " ".join(_fmt(v) for v in value)
        if self.kind == "float":
            return _fmt(value)
        return str(value)

    def format_toml(self, value: Any) -> str:
        if value is None:
            return f'"{NA}"'
        if self.kind == "bool":
            return "true" if value else "false"
        if self.kind == "choice":
            return f'"{value}"'  # choices are plain words: no escaping needed
        if self.kind == "floats":
            return "[" + ", ".join(repr(float(v)) for v in value) + "]"
        if self.kind == "float":
            return repr(float(value))  # repr round-trips a float exactly
        return str(int(value))

    # -- helpers -------------------------------------------------------------------------

    def _parse_word(self, word: str) -> Any:
        if _is_na(word):
            return self._none(word)
        if self.auto and word.lower() == _AUTO:
            return None
        low = word.lower()
        for alias, canonical in self.aliases:
            if low == alias:
                return canonical if self.kind == "choice" else self._parse_word(canonical)
        if self.kind == "choice":
            for c in self.choices:
                if low == c.lower():
                    return c
            raise Problem(
                self.name, f"{self.name} = {word} is not one of {self._choice_list()}{self.note}"
            )
        if self.kind == "bool":
            if word.lower() in _TRUE:
                return True
            if word.lower() in _FALSE:
                return False
            raise Problem(self.name, f"{self.name} = {word} must be on or off")
        if self.kind == "int":
            try:
                return int(word)
            except ValueError:
                return self._number(self._float(word), int)
        return self._float(word)

    def _float(self, word: str) -> float:
        try:
            v = float(word)
        except ValueError:
            raise Problem(self.name, f"{self.name} = {word} is not a number{self.note}") from None
        if not math.isfinite(v):
            raise Problem(self.name, f"{self.name} = {word} is not a finite number")
        return v

    def _number(self, value: Any, typ: type) -> Any:
        if isinstance(value, np.integer | np.floating):  # a numpy scalar: its Python value
            value = value.item()
        # bool is an int in Python; a true/false here is a mistake, not 1/0.
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise Problem(self.name, f"{self.name} must be a number, got {value!r}")
        if not math.isfinite(value):
            raise Problem(self.name, f"{self.name} = {value} is not a finite number")
        if typ is int:
            if isinstance(value, int):  # exact: float() of a large int rounds it
                return value
            if float(value) != int(value):
                raise Problem(self.name, f"{self.name} = {_fmt(value)} must be a whole number")
            return int(value)
        return float(value)

    def _none(self, word: str) -> None:
        if self.na or self.auto:
            return None
        raise Problem(self.name, f"{self.name} cannot be {word}")

    def _choice_list(self) -> str:
        return ", ".join(self.choices)


def _is_na(word: str) -> bool:
    return word.upper() == NA


def _fmt(v: float) -> str:
    """A number as short as it reads exactly: 150.0 -> '150', 0.85 -> '0.85'."""
    if isinstance(v, int):
        return str(v)
    if float(v).is_integer() and abs(v) < 1e15:
        return str(int(v))
    return repr(float(v))
