"""Issue 24: no source file over 600 lines (a file per concept; split by concept when one grows)."""

from __future__ import annotations

from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "ilgm"
LIMIT = 600


def test_no_source_file_over_600_lines():
    long = {
        f.relative_to(SRC).as_posix(): n
        for f in SRC.rglob("*.py")
        if (n := len(f.read_text(encoding="utf-8").splitlines())) > LIMIT
    }
    assert not long, f"split by concept: {long}"
