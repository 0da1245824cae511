"""Which name an error message gives an argument: the Python API's (``force=True``) or the
command line's (``--force``), by who called (issue 24 f: the Python API said "--force
replaces it"). The CLI runs its commands inside ``command_line()``; a lower layer asks
``arg``. Pure Python, no imports of the package: every layer may use it."""

from __future__ import annotations

import contextvars
from collections.abc import Iterator
from contextlib import contextmanager

__all__ = ["arg", "command_line"]

_CLI: contextvars.ContextVar[bool] = contextvars.ContextVar("ilgm_command_line", default=False)


@contextmanager
def command_line() -> Iterator[None]:
    """Inside it, ``arg`` answers the command line's spelling."""
    token = _CLI.set(True)
    try:
        yield
    finally:
        _CLI.reset(token)


def arg(python: str, cli: str) -> str:
    """``cli`` when called from the command line, else ``python``."""
    return cli if _CLI.get() else python
