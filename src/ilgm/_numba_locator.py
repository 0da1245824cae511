"""numba's cache locator for this package's kernels, keyed to their code (issue 30; see
``ilgm._numba_cache``). numba imports this module itself, when the first ``cache=True``
function is decorated, from ``NUMBA_CACHE_LOCATOR_CLASSES``, which ``ilgm._numba_cache``
sets: so numba is loaded already, and ``import ilgm`` never imports this module.

For one of the compiled parts' files (``ilgm/{body,world,motor,stability,learn}/*.py``) the
cache is ``<cache folder>/<part>`` (the folder named by the sources' digest, not by the
file's path) and the stamp is that digest (not the file's time or path): a copy of the same
code elsewhere loads it. Any other function (a user's own ``cache=True`` code) gets the
locator numba would have chosen.
"""

from __future__ import annotations

from numba.core import caching

from ilgm._numba_cache import is_compiled_source, part_cache, sources_digest


class CodeKeyedLocator(caching._CacheLocator):
    """A compiled part's kernels cached by the code's digest, wherever it is installed."""

    def __init__(self, py_func, py_file, cache_path) -> None:
        self._py_file = py_file
        self._lineno = py_func.__code__.co_firstlineno
        self._cache_path = str(cache_path)

    def get_cache_path(self) -> str:
        return self._cache_path

    def get_source_stamp(self):
        return sources_digest()

    def get_disambiguator(self) -> str:
        return str(self._lineno)

    @classmethod
    def from_function(cls, py_func, py_file):
        part = is_compiled_source(py_file)
        folder = part_cache(part) if part is not None else None
        if folder is not None:
            self = cls(py_func, py_file, folder)
            try:
                self.ensure_cache_path()
            except OSError:
                pass  # not writable: numba's own choice below
            else:
                return self
        for other in caching._CacheImpl._locator_classes:  # numba's defaults, in its order
            if other is not cls:
                found = other.from_function(py_func, py_file)
                if found is not None:
                    return found
        return None
