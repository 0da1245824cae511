"""Issue 30, item 7: each script of the examples gallery runs and writes the figure that
docs/examples.md shows beside it (a PNG that opens)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))


def test_every_example_shown_in_the_page():
    page = (ROOT / "docs" / "examples.md").read_text(encoding="utf-8")
    assert EXAMPLES
    for script in EXAMPLES:
        assert f"examples/{script.name}" in page and f"examples/{script.stem}.png" in page
        committed = ROOT / "docs" / "examples" / f"{script.stem}.png"
        with Image.open(committed) as im:
            assert im.width >= 600


@pytest.mark.parametrize("script", EXAMPLES, ids=[s.stem for s in EXAMPLES])
def test_example_runs_and_writes_its_figure(script, tmp_path):
    res = subprocess.run(
        [sys.executable, str(script), str(tmp_path)],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    with Image.open(tmp_path / f"{script.stem}.png") as im:
        im.verify()
