"""Files the user names (a figure, an animation, a page): written under a temporary name
and renamed into place, so that a reader never sees half a file; refused at once when the
name is a folder, and the temporary file removed whatever fails (issue 25: `ilgm demo --out
DIR` failed on its own temporary file and left it behind)."""

from __future__ import annotations

import contextlib
import errno
import os
from collections.abc import Iterator
from pathlib import Path


def check_output(path: str | os.PathLike[str]) -> Path:
    """``path`` as a Path, or an error naming it when it is a folder (before any drawing)."""
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(
            errno.EISDIR, f"is a folder; give a file name (e.g. {path / 'out.png'})", str(path)
        )
    return path


@contextlib.contextmanager
def output_file(path: str | os.PathLike[str], suffix: str | None = None) -> Iterator[Path]:
    """A temporary name beside ``path`` (ending in ``suffix``, default the path's: the
    writers pick the format from it) to write to; renamed to ``path`` when the block ends."""
    path = check_output(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp{suffix or path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise
