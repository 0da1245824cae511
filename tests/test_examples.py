"""Issue 30, item 7: each script of the examples gallery runs and writes the figure that
docs/examples.md shows beside it (a PNG that opens)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]
EXAMPLES = sorted((ROOT / "examples").glob("*.py"))
# An example that needs an extra (docs/examples.md says which) is skipped without it; the
# slower ones (MuJoCo's judge and renderer, a sweep's worker processes) behind the marker.
NEEDS = {"render_grasp_in_mujoco": ("mujoco",), "gym_env_with_baseline": ("gymnasium", "cma")}
SLOW = {"render_grasp_in_mujoco", "sweep_seeds_with_intervals"}


def _param(script: Path):
    missing = [m for m in NEEDS.get(script.stem, ()) if importlib.util.find_spec(m) is None]
    marks = [pytest.mark.slow] if script.stem in SLOW else []
    if missing:
        marks.append(pytest.mark.skip(reason=f"needs {', '.join(missing)}"))
    return pytest.param(script, id=script.stem, marks=marks)


def test_the_marks_name_examples():
    assert {*NEEDS, *SLOW} <= {s.stem for s in EXAMPLES}


def test_every_example_shown_in_the_page():
    page = (ROOT / "docs" / "examples.md").read_text(encoding="utf-8")
    assert EXAMPLES
    for script in EXAMPLES:
        assert f"examples/{script.name}" in page and f"examples/{script.stem}.png" in page
        committed = ROOT / "docs" / "examples" / f"{script.stem}.png"
        with Image.open(committed) as im:
            assert im.width >= 600


@pytest.mark.parametrize("script", [_param(s) for s in EXAMPLES])
def test_example_runs_and_writes_its_figure(script, tmp_path):
    res = subprocess.run(
        [sys.executable, str(script), str(tmp_path)],
        cwd=tmp_path, capture_output=True, text=True, timeout=300,
    )  # fmt: skip
    assert res.returncode == 0, res.stderr[-2000:]
    with Image.open(tmp_path / f"{script.stem}.png") as im:
        im.verify()
