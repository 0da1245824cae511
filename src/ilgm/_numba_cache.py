"""Where numba keeps its compiled code for this package.

numba's on-disk cache keys a compiled function on the source file that defines it, not on
the files of the functions it calls: a kernel in one file calling a changed function of
another would load a stale copy. The mechanics are written as a function per concept, over
several files, so the cache lives in a folder named by a hash of all of the package's
compiled sources: any change to any of them compiles afresh.

The folder is handed to numba through ``NUMBA_CACHE_DIR`` before numba is imported, so that
``import ilgm`` (and every ``--help``) does not pay numba's import (about half a second).
"""

from __future__ import annotations

import hashlib
import os
import sys
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_COMPILED = ("body", "world", "motor", "stability", "learn")
# The folder this module chose, for child processes: they inherit NUMBA_CACHE_DIR already
# pointing at it and must not nest a second digest under it.
_CHOSEN = "ILGM_NUMBA_CACHE_CHOSEN"


def sources_digest() -> str:
    h = hashlib.sha256()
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
    numba = sys.modules.get("numba")
    if numba is not None:  # imported before ilgm: its config has read the environment already
        numba.config.CACHE_DIR = str(folder)
    return folder
