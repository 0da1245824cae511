"""Finding and loading configs: a path, a shipped experiment's name, overrides on top."""

from __future__ import annotations

import difflib
import stat
from collections.abc import Iterable, Mapping
from importlib import resources
from os import PathLike
from pathlib import Path
from typing import Any

from ilgm.config.errors import ConfigError
from ilgm.config.formats import merge, parse_overrides, parse_res, parse_toml
from ilgm.config.model import SimulationConfig, build

# Sub-experiments that share a shipped file and differ in a few tags (the experiment layer
# may apply these itself; they are here so that a name alone reproduces each session).
# SE1a's two object locations are ours (the paper shows them only in Fig. 3).
SUBEXPERIMENTS: dict[str, tuple[str, dict[str, Any]]] = {
    "se1a_front": ("se1a", {}),  # se1a.res holds the front location
    "se1a_left": ("se1a", {"objectLocPAR": -45.0, "objectLocMER": -35.0, "objectLocRAD": 1100.0}),
    "se2a": ("se2", {"table": "below"}),  # the cube on the table
    "se2b": ("se2", {"table": "above"}),  # the cube under the table
    "se3a": ("se3", {"affordance": "tilt_off"}),  # affordance off: every A unit 1
    "se3b": ("se3", {"affordance": "tilt"}),  # affordance on: the tilt as a population code
}


def list_shipped() -> list[str]:
    """Names of the shipped resource files (``se1a``, ...), for ``load_config``."""
    folder = resources.files("ilgm").joinpath("resources")
    return sorted(p.name[:-4] for p in folder.iterdir() if p.name.endswith(".res"))


def shipped_path(name: str) -> Path:
    """The path of a shipped resource file by name (``"se1a"`` or ``"se1a.res"``)."""
    stem = name.lower().removesuffix(".res")
    if stem not in list_shipped():
        raise ConfigError(_unknown_name(name), source=name)
    return Path(str(resources.files("ilgm").joinpath("resources", stem + ".res")))


def load_config(
    path_or_name: str | PathLike[str],
    overrides: Mapping[str, Any] | None = None,
    *,
    override_source: str = "override",
) -> SimulationConfig:
    """Load a config: a path to a ``.res`` (the paper's format) or ``.toml`` file, or the
    name of a shipped file (``list_shipped()``) or sub-experiment (``SUBEXPERIMENTS``).
    ``overrides`` (tag -> value, a value given as a Python value or as resource-file text)
    apply last, checked by the same rules; their errors name ``override_source``.
    Reads only: nothing is written."""
    path, preset = _locate(path_or_name)
    source = str(path)
    text = _read(path)
    entries = parse_toml(text, source) if path.suffix == ".toml" else parse_res(text, source)
    if not entries:
        raise ConfigError(
            "sets no tag (an empty resource file); write at least one TAG value line, or "
            "start from a shipped experiment (`ilgm list`)",
            source=source,
        )
    if preset:
        entries = merge(entries, parse_overrides(preset, f"sub-experiment {path_or_name}"))
    if overrides:
        entries = merge(entries, parse_overrides(overrides, override_source))
    return build(entries, source)


def parse_set_options(items: Iterable[str], source: str = "override --set") -> dict[str, str]:
    """``["Randomness=0.9", "objectTILT=0 45 90"]`` (a CLI's ``--set`` values) as a dict for
    ``load_config``'s overrides. The values stay text, read later like a resource file."""
    out: dict[str, str] = {}
    for item in items:
        tag, sep, value = item.partition("=")
        if not sep or not tag.strip():
            raise ConfigError(f"'{item}' is not TAG=VALUE", source=source, tag=tag.strip() or None)
        if tag.strip() in out:
            raise ConfigError(f"tag '{tag.strip()}' given twice", source=source, tag=tag.strip())
        out[tag.strip()] = value.strip()
    return out


def _locate(path_or_name: str | PathLike[str]) -> tuple[Path, dict[str, Any]]:
    p = Path(path_or_name)
    if p.is_file() or not isinstance(path_or_name, str):
        return p, {}
    stem = path_or_name.lower().removesuffix(".res")
    if stem in list_shipped():
        return shipped_path(stem), {}
    if stem in SUBEXPERIMENTS:
        base, preset = SUBEXPERIMENTS[stem]
        return shipped_path(base), preset
    if p.suffix or "/" in path_or_name or "\\" in path_or_name:
        return p, {}  # a path that does not exist: let the read report it
    raise ConfigError(_unknown_name(path_or_name), source=path_or_name)


def _unknown_name(name: str) -> str:
    known = list_shipped() + sorted(SUBEXPERIMENTS)
    near = difflib.get_close_matches(name.lower(), known, n=1)
    hint = f"; did you mean '{near[0]}'?" if near else ""
    return f"no such config file or shipped config '{name}' (shipped: {', '.join(known)}){hint}"


MAX_CONFIG_BYTES = 1 << 20  # a resource file is a few kB; a bigger one is not a config


def _read(path: Path) -> str:
    """The file's text: a regular file (a FIFO or a device would hang or never end) of at
    most MAX_CONFIG_BYTES, UTF-8 text; each failure a ConfigError naming the file (and the
    line of a byte that is not text)."""
    try:
        st = path.stat()
        if not stat.S_ISREG(st.st_mode):
            what = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
            raise ConfigError(
                f"is {what} (a FIFO, device or folder); give a .res or .toml file",
                source=str(path),
            )
        if st.st_size > MAX_CONFIG_BYTES:
            raise ConfigError(
                f"is {st.st_size} bytes, not a resource file (at most {MAX_CONFIG_BYTES})",
                source=str(path),
            )
        data = path.read_bytes()
    except OSError as e:
        raise ConfigError(f"cannot read: {e.strerror or e}", source=str(path)) from None
    if b"\0" in data:
        line = data[: data.index(b"\0")].count(b"\n") + 1
        raise ConfigError("is a binary file, not a resource file", source=str(path), line=line)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ConfigError(
            f"byte 0x{data[e.start]:02x} is not UTF-8 text; save the file as UTF-8",
            source=str(path),
            line=line,
        ) from None
