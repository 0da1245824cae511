"""Every compiled mechanics function compiles once: one type signature per function after
trials of both profiles (issue 9's cold start). A literal argument (a bare global such as
WHOLE_BODY, or a True/False flag) or a record field where an array is passed elsewhere makes
numba compile a function and all its callees a second time."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

_SCRIPT = """
import json, importlib, pkgutil
import numba
import ilgm
from ilgm.bench import _Loop
from ilgm.config import load_config
from ilgm.trial import run_trial

for name, profile in (("se2a", "paper"), ("se2a", "original"), ("se1b", "original")):
    cfg = load_config(name, overrides={"profile": profile})
    loop = _Loop(cfg, run_trial)
    for _ in range(40):
        loop.step()
many = {}
for part in ("body", "world", "motor", "stability"):
    pkg = importlib.import_module("ilgm." + part)
    for m in pkgutil.iter_modules(pkg.__path__):
        mod = importlib.import_module(f"ilgm.{part}.{m.name}")
        for k, v in vars(mod).items():
            mine = isinstance(v, numba.core.registry.CPUDispatcher) and (
                v.py_func.__module__ == mod.__name__
            )
            if mine and len(v.signatures) > 1:
                many[f"{mod.__name__}.{k}"] = [str(s)[:300] for s in v.signatures]
print(json.dumps(many))
"""


@pytest.mark.slow  # a cold compile: about 40 s
def test_mechanics_compile_once(tmp_path):
    # An empty numba cache: a function loaded from the cache does not compile its callees.
    env = dict(os.environ, NUMBA_CACHE_DIR=str(tmp_path / "numba"), OPENBLAS_NUM_THREADS="1")
    res = subprocess.run(
        [sys.executable, "-c", _SCRIPT], capture_output=True, text=True, check=False, env=env
    )
    assert res.returncode == 0, res.stderr[-2000:]
    many = json.loads(res.stdout.strip().splitlines()[-1])
    assert many == {}, many
