"""Where numba keeps its compiled code for this package.

numba's on-disk cache keys a compiled function on the source file that defines it, not on
the files of the functions it calls: a kernel in one file calling a changed function of
another would load a stale copy. The mechanics are written as a function per concept, over
several files, so the cache lives in a folder named by a hash of all of the package's
compiled sources: any change to any of them compiles afresh.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

_PACKAGE = Path(__file__).resolve().parent
_COMPILED = ("body", "world", "motor", "stability", "learn")


def sources_digest() -> str:
    h = hashlib.sha256()
    for part in _COMPILED:
        for f in sorted((_PACKAGE / part).glob("*.py")):
            h.update(f.name.encode())
            h.update(f.read_bytes())
    return h.hexdigest()[:16]


def configure() -> Path | None:
    """Point numba's cache at a folder for these sources (under NUMBA_CACHE_DIR if the user
    set one, else under the user's cache folder). Nothing when JIT is disabled."""
    import numba

    if numba.config.DISABLE_JIT:
        return None
    base = os.environ.get("NUMBA_CACHE_DIR") or os.path.join(
        os.environ.get("XDG_CACHE_HOME") or os.path.join(Path.home(), ".cache"), "ilgm-numba"
    )
    folder = Path(base) / sources_digest()
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError:
        return None  # numba falls back to its own locations
    numba.config.CACHE_DIR = str(folder)
    return folder
