"""Issue 30, friction 4: the kernels' cache is keyed to the code, not to its install path. Two
copies of the package in two folders (site-packages and an editable install, or two virtual
environments) share one compile: the second loads what the first compiled."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import ilgm

_PROBE = """
import numpy as np
from ilgm.learn import kernels as k
k._matvec(np.ones((3, 4)), np.ones(4))
s = k._matvec.stats
print(sum(s.cache_hits.values()), sum(s.cache_misses.values()))
"""


def _copy(dst: Path) -> Path:
    shutil.copytree(
        Path(ilgm.__file__).parent, dst / "ilgm", ignore=shutil.ignore_patterns("__pycache__")
    )
    return dst


def _probe(root: Path, cache: Path) -> tuple[int, int]:
    env = {
        k: v
        for k, v in os.environ.items()
        if not k.startswith(("NUMBA_CACHE", "ILGM_NUMBA")) and k != "PYTHONPATH"
    }
    env.update(PYTHONPATH=str(root), XDG_CACHE_HOME=str(cache), NUMBA_DISABLE_JIT="0")
    out = subprocess.run(
        [sys.executable, "-c", _PROBE],
        cwd=root,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
        check=True,
    ).stdout.split()
    return int(out[0]), int(out[1])


def test_a_second_install_loads_the_first_ones_compile(tmp_path):
    cache = tmp_path / "cache"
    first = _copy(tmp_path / "site-packages")
    assert _probe(first, cache) == (0, 1)  # compiled, and written to the cache
    second = _copy(tmp_path / "elsewhere" / "src")  # the same code, another path, newer files
    assert _probe(second, cache) == (1, 0)  # loaded: no compile
    # one folder per compiled part under the code's digest, none named by a path's hash
    (digest,) = [d for d in (cache / "ilgm-numba").iterdir()]
    assert (digest / "learn").is_dir()
    assert not any("_" in d.name for d in digest.iterdir()), list(digest.iterdir())


def test_changed_code_compiles_afresh(tmp_path):
    cache = tmp_path / "cache"
    first = _copy(tmp_path / "a")
    assert _probe(first, cache) == (0, 1)
    second = _copy(tmp_path / "b")
    kernels = second / "ilgm" / "learn" / "kernels.py"
    kernels.write_text(kernels.read_text() + "\n# changed\n")
    assert _probe(second, cache) == (0, 1)
