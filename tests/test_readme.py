"""The README's Python blocks run, in a fresh folder, with the declared dependencies only: each
block's imports are the package's own or in pyproject's dependencies (pandas is not one)."""

from __future__ import annotations

import ast
import re
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
# distribution name -> import name, where they differ
IMPORT_NAME = {"pillow": "PIL", "pyarrow": "pyarrow", "threadpoolctl": "threadpoolctl"}


def _blocks() -> list[str]:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    return re.findall(r"^```python\n(.*?)^```", text, flags=re.S | re.M)


def _declared() -> set[str]:
    deps = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]
    names = {re.split(r"[<>=\[ ;]", d, maxsplit=1)[0].lower() for d in deps}
    return {IMPORT_NAME.get(n, n) for n in names} | {"ilgm"}


def test_readme_has_python_blocks():
    assert len(_blocks()) >= 2


@pytest.mark.parametrize("k", range(len(_blocks())))
def test_readme_block_imports_only_declared_dependencies(k):
    stdlib = set(sys.stdlib_module_names)
    tree = ast.parse(_blocks()[k])
    for node in ast.walk(tree):
        names = []
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.module:
            names = [node.module]
        for name in names:
            top = name.split(".")[0]
            assert top in stdlib or top in _declared(), f"block {k} imports {name}"


def test_readme_blocks_run(tmp_path):
    # One process, the blocks in order (a later block may use what an earlier one made), in
    # an empty folder: what they write lands there.
    code = "\n\n".join(_blocks())
    res = subprocess.run(
        [sys.executable, "-c", code], cwd=tmp_path, capture_output=True, text=True, timeout=600
    )
    assert res.returncode == 0, res.stderr[-3000:]


def _table_script(*args: str) -> str:
    res = subprocess.run(
        [sys.executable, str(ROOT / "studies" / "readme_table" / "readme_table.py"), *args],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert res.returncode == 0, res.stderr
    return res.stdout.strip()


def test_the_headline_table_is_the_committed_records():
    """Issue 24: the README's first screen shows the reproductions as they are on main."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start, end = "<!-- headline: ", "<!-- /headline -->"
    block = text[text.index(start) : text.index(end)].split("\n", 1)[1].strip()
    assert block == _table_script("--headline")
    assert text[: text.index(end)].count("\n") < 80  # on the first screen
    assert text.count("\n") <= 220


def test_the_full_claims_table_is_the_committed_records():
    text = (ROOT / "docs" / "results" / "README.md").read_text(encoding="utf-8")
    assert _table_script() in text


def test_the_first_screen_speaks_to_a_newcomer(readme=None):
    """Issue 30, item 3: one meaning of "holds" (a claim is "reproduced", a grasp "held"), no
    internal names before their explanation, each profile named in a plain phrase."""
    text = readme if readme is not None else (ROOT / "README.md").read_text(encoding="utf-8")
    first = text[: text.index("## Quick start")]
    assert "**holds**" not in first and "does not hold" not in first
    for internal in ("memoriser", "oracle", "every honest profile", "D17)"):
        assert internal not in first.split("decision 17 of the design")[0], internal
    for profile in ("`paper`, the", "`original`, the", "`mujoco`, the"):
        assert profile in first, profile
