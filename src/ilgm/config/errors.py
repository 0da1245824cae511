"""The one exception of the config package: every bad file, value or override raises it."""

from __future__ import annotations


class ConfigError(ValueError):
    """A configuration problem, located: ``source`` (a file, or an override's source such as
    ``"override --set"``), ``line`` (1-based, or None when the source has no lines) and
    ``tag`` (the tag as written, or None). ``reason`` is the bare explanation, which always
    names the tag so that the message reads alone."""

    def __init__(
        self,
        reason: str,
        *,
        source: str | None = None,
        line: int | None = None,
        tag: str | None = None,
    ) -> None:
        self.reason = reason
        self.source = source
        self.line = line
        self.tag = tag
        super().__init__(self._message())

    def _message(self) -> str:
        # "file:line: reason", the shape compilers use, so editors can jump to the line.
        where = self.source or "<config>"
        if self.line is not None:
            where = f"{where}:{self.line}"
        return f"{where}: {self.reason}"


class Problem(Exception):
    """Internal: a validation failure not yet placed in a source. ``tags`` are the tags it
    concerns (the loader reports the place where the last of them was set)."""

    def __init__(self, tags: str | tuple[str, ...], reason: str) -> None:
        self.tags = (tags,) if isinstance(tags, str) else tuple(tags)
        self.reason = reason
        super().__init__(reason)


class MissingExtra(ConfigError):
    """A config (or an option) that needs an optional dependency which is not installed: MuJoCo
    for ``successModel = physics`` (the `mujoco` profile). Raised before any work starts, its
    message one line naming what asked for it and what to install (issue 30)."""

    def __init__(self, what: str, package: str, install: str) -> None:
        self.what = what
        self.package = package
        self.install = install
        super().__init__(f"{what} needs {package}, which is not installed: {install}")

    def _message(self) -> str:
        return self.reason
