"""A sweep point whose log was truncated after its summary.json was written is not a point
done (issue 25, class 5: it was counted, from the intact summary): it is run again, and its
damage said by name, not tabled."""

from __future__ import annotations

from pathlib import Path

from ilgm.sweep.runner import run_sweep


def test_a_truncated_log_is_not_a_point_done(tmp_path: Path):
    out = tmp_path / "sweep"
    kw = dict(trials=60, test_trials=10, out=out, jobs=1, progress=False)
    first = run_sweep("se1a", "0-1", {}, **kw)
    assert len(first.table) == 2 and not first.failed
    (part,) = sorted((out / "seed=0" / "log").glob("*.parquet"))
    part.write_bytes(part.read_bytes()[:200])
    again = run_sweep("se1a", "0-1", {}, **kw)
    assert again.skipped == ["seed=1"]
    assert list(again.failed) == ["seed=0"]
    assert part.name in again.failed["seed=0"] and "damaged" in again.failed["seed=0"]
    assert len(again.table) == 1
