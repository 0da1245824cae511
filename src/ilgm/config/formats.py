"""Reading and writing the two file forms: the paper's resource format and TOML.

Both readers turn text into *entries* (tag -> value, where it was set) and never touch the
file system; building and checking the config from entries is ``model``'s job.

The resource format (Appendix 3): one ``TAG value`` per line, separated by spaces or tabs;
``N/A`` where a layer or loop level is absent; ``#`` or ``//`` starts a comment; blank lines
are ignored. To let a user paste the paper's tables in as printed, any parenthesised group
after the tag is ignored: the alias in ``costThreshold ($E_{threshold}$)\t0.75`` and the
equation number in ``MAXBABBLE\t10000\t(28)``. The LaTeX rendering of eqs. 24-27
(``$$\\begin{aligned} \\text{minTILT} & 0 \\\\ ...``) is read too, one tag per row.
"""

from __future__ import annotations

import itertools
import re
import tomllib
from collections.abc import Mapping
from typing import Any, NamedTuple

from ilgm.config.errors import ConfigError, Problem
from ilgm.config.rules import (
    AUTO_DEPENDS,
    auto_value,
    coerce_compound,
    parse_compound,
    resolve_auto,
)
from ilgm.config.schema import COMPOUND_TAGS, TAGS, TAGS_LIST, resolve_tag

_SEQ = itertools.count()  # orders entries across sources: the last one set is "latest"


class Entry(NamedTuple):
    value: Any
    source: str
    line: int | None
    seq: int


def entry(value: Any, source: str, line: int | None) -> Entry:
    return Entry(value, source, line, next(_SEQ))


# -- the resource format --------------------------------------------------------------------

_COMMENT = re.compile(r"#|//")
_TAG = re.compile(r"\s*([^\s(=]+)(.*)$", re.S)


def parse_res(text: str, source: str) -> dict[str, Entry]:
    """Entries of a resource file's text. Errors name ``source``, the line and the tag."""
    entries: dict[str, Entry] = {}
    for lineno, raw in enumerate(text.removeprefix("\ufeff").splitlines(), 1):
        line = _COMMENT.split(raw, maxsplit=1)[0]
        rows = _latex_rows(line) if "\\text{" in line else [line]
        for row in rows:
            if not row.strip():
                continue
            try:
                items = _parse_row(row)
            except Problem as p:
                raise ConfigError(p.reason, source=source, line=lineno, tag=p.tags[0]) from None
            _add(entries, items, source, lineno)
    return entries


def _parse_row(row: str) -> list[tuple[str, Any]]:
    m = _TAG.match(row)
    if m is None:  # "= 5", "(x)": no tag before the value
        raise Problem(
            row.strip()[:20], f"'{row.strip()[:40]}' does not begin with a tag (TAG value)"
        )
    written, rest = m.groups()
    rest = _drop_groups(rest, written).strip()
    if rest.startswith("="):  # tolerate "TAG = value"
        rest = rest[1:]
    tokens = rest.split()
    name = resolve_tag(written)
    if name in COMPOUND_TAGS:
        return parse_compound(name, tokens)
    tag = TAGS[name]
    return [(name, tag.check(tag.parse_tokens(tokens)))]


def _drop_groups(text: str, tag: str) -> str:
    """The text with every balanced (...) group replaced by a space."""
    out: list[str] = []
    depth = 0
    for ch in text:
        if ch == "(":
            depth += 1
        elif ch == ")":
            if depth == 0:
                raise Problem(tag, f"{tag}: unbalanced ')'")
            depth -= 1
            if depth == 0:
                out.append(" ")
        elif depth == 0:
            out.append(ch)
    if depth:
        raise Problem(tag, f"{tag}: unbalanced '('")
    return "".join(out)


def _latex_rows(line: str) -> list[str]:
    """Rows of an equation as the paper's text renders it, LaTeX stripped."""
    s = line.replace("$$", " ")
    s = re.sub(r"\\(?:begin|end)\{aligned\}", " ", s)
    s = re.sub(r"\\text\{([^}]*)\}", r"\1", s)
    s = s.replace("\\quad", " ").replace("&", " ").replace("\\_", "_")
    return s.split("\\\\")


def _add(entries: dict[str, Entry], items: list[tuple[str, Any]], source: str, line) -> None:
    for name, value in items:
        if name in entries:
            first = entries[name].line
            where = f" (first set on line {first})" if first is not None else ""
            raise ConfigError(f"duplicate tag '{name}'{where}", source=source, line=line, tag=name)
        entries[name] = entry(value, source, line)


def dumps_res(values: Mapping[str, Any], header: str = "") -> str:
    """A resource file with every tag, grouped, in the paper's ``TAG<tab>value`` form."""
    out = [f"# {h}".rstrip() for h in header.splitlines()]
    group = None
    for tag in TAGS_LIST:
        if tag.group != group:
            group = tag.group
            out += ["", f"# {group}"]
        out.append(f"{tag.name}\t{tag.format_res(values[tag.name])}")
    return "\n".join(out).lstrip("\n") + "\n"


# -- TOML -----------------------------------------------------------------------------------

_TOML_LINE = re.compile(r"line (\d+)")
_TOML_KEY = re.compile(r"""^\s*(["']?)([A-Za-z0-9_\-]+)\1\s*=""")


def parse_toml(text: str, source: str) -> dict[str, Entry]:
    """Entries of a TOML config: the same tags as keys, N/A as the string "N/A"."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        m = _TOML_LINE.search(str(e))
        reason = re.sub(r"\s*\(at [^)]*\)", "", str(e))
        raise ConfigError(
            f"not valid TOML: {reason}", source=source, line=int(m.group(1)) if m else None
        ) from None
    key_lines: dict[str, int] = {}
    for lineno, raw in enumerate(text.splitlines(), 1):
        m = _TOML_KEY.match(raw)
        if m:
            key_lines.setdefault(m.group(2), lineno)
    entries: dict[str, Entry] = {}
    for key, value in data.items():
        line = key_lines.get(key)
        try:
            items = _coerce_item(key, value)
        except Problem as p:
            raise ConfigError(p.reason, source=source, line=line, tag=p.tags[0]) from None
        _add(entries, items, source, line)
    return entries


def _coerce_item(key: str, value: Any) -> list[tuple[str, Any]]:
    name = resolve_tag(str(key))
    if name in COMPOUND_TAGS:
        return coerce_compound(name, value)
    if isinstance(value, dict):
        raise Problem(name, f"{name} must be a value, not a table")
    tag = TAGS[name]
    return [(name, tag.check(tag.coerce(value)))]


def dumps_toml(values: Mapping[str, Any], header: str = "") -> str:
    """A TOML config with every tag, grouped by comments (a flat table: no sections)."""
    out = [f"# {h}".rstrip() for h in header.splitlines()]
    group = None
    for tag in TAGS_LIST:
        if tag.group != group:
            group = tag.group
            out += ["", f"# {group}"]
        out.append(f"{tag.name} = {tag.format_toml(values[tag.name])}")
    return "\n".join(out).lstrip("\n") + "\n"


# -- overrides ------------------------------------------------------------------------------


def parse_overrides(overrides: Mapping[str, Any], source: str) -> dict[str, Entry]:
    """Entries of an override mapping: tag -> value, the value a Python value or a string
    read like a resource-file value ("N/A", "0.9", "0 45 90"). Errors name ``source``."""
    entries: dict[str, Entry] = {}
    for key, value in overrides.items():
        try:
            items = _coerce_item(key, value)
        except Problem as p:
            raise ConfigError(p.reason, source=source, tag=p.tags[0]) from None
        for name, v in items:
            if name in entries:
                raise ConfigError(f"tag '{name}' given twice", source=source, tag=name)
            entries[name] = entry(v, source, None)
    return entries


def merge(base: dict[str, Entry], new: dict[str, Entry]) -> dict[str, Entry]:
    """``base`` with ``new`` on top. An automatic tag (objectSize, autoPalm) whose value in
    ``base`` is what it would be automatically follows the tags it depends on when ``new``
    changes them: a saved sphere config overridden to a cube gets the cube's size."""
    merged = dict(base)
    values = full_values(base)
    resolve_auto(values)
    for auto_tag, deps in AUTO_DEPENDS.items():
        if auto_tag in merged and auto_tag not in new and any(d in new for d in deps):
            if merged[auto_tag].value in (None, auto_value(auto_tag, values)):
                del merged[auto_tag]
    merged.update(new)
    return merged


def full_values(entries: Mapping[str, Entry]) -> dict[str, Any]:
    """Every tag's value: from the entries, else its default (None for automatic tags)."""
    return {t.name: entries[t.name].value if t.name in entries else t.default for t in TAGS_LIST}
