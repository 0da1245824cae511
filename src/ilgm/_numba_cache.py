"""Where numba keeps its compiled code for this package.

numba's on-disk cache keys a compiled function on the source file that defines it, not on
the files of the functions it calls: a kernel in one file calling a changed function of
another would load a stale copy. The mechanics are written as a function per concept, over
several files, so the cache lives in a folder named by a hash of all of the package's
compiled sources: any change to any of them compiles afresh.

The folder is handed to numba through ``NUMBA_CACHE_DIR`` before numba is imported, so that
``import ilgm`` (and every ``--help``) does not pay numba's import (about half a second).

Keyed to the code, not its path (issue 30): numba's own locators name a source folder's
cache by a hash of its path, so a second install of the same code (site-packages, then an
editable install, then another virtual environment) compiled again for a minute or two.
``ilgm._numba_locator.CodeKeyedLocator``, handed to numba through
``NUMBA_CACHE_LOCATOR_CLASSES``, names it ``<digest>/<part>`` and stamps it with the digest:
the same code compiles once a machine wherever it is installed. The digest covers numba's
version too (a cache numba would refuse is a cold one, and the compile says so).
"""

from __future__ import annotations

import hashlib
import os
import sys
from functools import lru_cache
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_COMPILED = ("body", "world", "motor", "stability", "learn")
# The folder this module chose, for child processes: they inherit NUMBA_CACHE_DIR already
# pointing at it and must not nest a second digest under it.
_CHOSEN = "ILGM_NUMBA_CACHE_CHOSEN"


# numba's variable naming the cache locators it tries first (read when numba is imported)
_LOCATORS = "NUMBA_CACHE_LOCATOR_CLASSES"
LOCATOR = "ilgm._numba_locator.CodeKeyedLocator"


def _numba_version() -> str:
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("numba")
    except PackageNotFoundError:
        return "?"


@lru_cache(maxsize=1)
def sources_digest() -> str:
    """A hash of the compiled parts' sources (names and bytes) and numba's version."""
    h = hashlib.sha256(_numba_version().encode())
    for part in _COMPILED:
        for f in sorted((_PACKAGE / part).glob("*.py")):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def cache_folder() -> Path:
    """The folder for these sources: under NUMBA_CACHE_DIR if the user set one, else under
    the user's cache folder."""
    given = os.environ.get("NUMBA_CACHE_DIR")
    if given and given == os.environ.get(_CHOSEN):
        return Path(given)
    base = given or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(Path.home(), ".cache"), "ilgm-numba"
    )
    return Path(base) / sources_digest()


def configure() -> Path | None:
    """Point numba's cache at ``cache_folder()`` (nothing when JIT is disabled)."""
    if os.environ.get("NUMBA_DISABLE_JIT", "0").strip() not in ("", "0"):
        return None
    folder = cache_folder()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None  # numba falls back to its own locations
    os.environ["NUMBA_CACHE_DIR"] = os.environ[_CHOSEN] = str(folder)
    given = [c for c in os.environ.get(_LOCATORS, "").split(",") if c.strip()]
    if LOCATOR not in given:  # ours first; any the user named after it
        os.environ[_LOCATORS] = ",".join([LOCATOR, *given])
    numba = sys.modules.get("numba")
    if numba is not None:  # imported before ilgm: its config has read the environment already
        numba.config.CACHE_DIR = str(folder)
        if hasattr(numba.config, "CACHE_LOCATOR_CLASSES"):
            numba.config.CACHE_LOCATOR_CLASSES = os.environ[_LOCATORS]
    return folder


def part_cache(package_dir: Path) -> Path | None:
    """The cache folder of one compiled part (``ilgm/motor``, ...) under CodeKeyedLocator,
    or None when the cache is not configured (JIT disabled, no writable folder)."""
    chosen = os.environ.get(_CHOSEN)
    if not chosen or os.environ.get("NUMBA_CACHE_DIR") != chosen:
        return None
    return Path(chosen) / package_dir.name


def is_compiled_source(py_file: str | os.PathLike[str]) -> Path | None:
    """``py_file``'s compiled part folder if it is one of this package's compiled sources."""
    try:
        path = Path(py_file).resolve()
    except (OSError, RuntimeError):
        return None
    part = path.parent
    if part.parent == _PACKAGE and part.name in _COMPILED and path.suffix == ".py":
        return part
    return None
