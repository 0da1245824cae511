"""The house's layers (issue 24): the import contract in pyproject.toml holds for this checkout
(`lint-imports`, lazy imports inside functions included), and it fails on a planted
back-import, so a passing run means something."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("importlinter")

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src"

# `lint-imports`, run by this interpreter (as the venv's script runs it)
LINT = "import sys; from importlinter.cli import lint_imports_command as c; sys.exit(c())"


def _lint(cwd: Path, src: Path) -> subprocess.CompletedProcess:
    """`lint-imports` in ``cwd`` (its pyproject.toml), analysing the package under ``src``: put
    first on the path, so that it is that copy, not an installed one, that is read."""
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join([str(src), os.environ.get("PYTHONPATH", "")]),
    }
    check = subprocess.run(
        [sys.executable, "-c", "import ilgm; print(ilgm.__file__)"],
        cwd=cwd, env=env, capture_output=True, text=True, check=True,
    )  # fmt: skip
    assert Path(check.stdout.strip()).is_relative_to(src), check.stdout
    return subprocess.run(
        [sys.executable, "-c", LINT, "--no-cache"],
        cwd=cwd, env=env, capture_output=True, text=True, timeout=300,
    )  # fmt: skip


def test_the_layers_hold():
    r = _lint(ROOT, SRC)
    assert r.returncode == 0, r.stdout + r.stderr
    assert "1 kept, 0 broken" in r.stdout


def test_the_contract_fails_on_a_planted_back_import(tmp_path):
    src = tmp_path / "src"
    shutil.copytree(SRC / "ilgm", src / "ilgm", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    body = src / "ilgm" / "body" / "kinematics.py"
    # the bottom layers reaching for the CLI, one lazily (inside a function) as a cycle would
    body.write_text(body.read_text() + "\n\ndef _planted():\n    from ilgm.cli import main\n")
    r = _lint(tmp_path, src)
    assert r.returncode != 0, r.stdout
    assert "BROKEN" in r.stdout
    assert "ilgm.body.kinematics -> ilgm.cli" in r.stdout, r.stdout
