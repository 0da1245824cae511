"""Results replaced, never emptied (issue 25, class 5): a rebuild of a finished reproduction
writes its figures, measurements and report into a staging folder and swaps them in when all
are written, so that one that fails or is interrupted leaves the previous complete result
byte for byte (before: figures/ was emptied first, and the old report pointed at nothing);
a damaged extras file is one line naming it, not a BadZipFile traceback."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from ilgm.cli import main
from ilgm.reproduce import pipeline, results  # results: where the report looks draw up


def _results(folder: Path) -> dict[str, bytes]:
    """The result files a report is made of (the runs and extras apart)."""
    names = ["measurements.json", "ceiling.json", "report.html", "run.json"]
    out = {n: (folder / n).read_bytes() for n in names}
    out.update({f"figures/{p.name}": p.read_bytes() for p in (folder / "figures").iterdir()})
    return out


@pytest.fixture
def copy(tiny_reproduction: Path, tmp_path: Path) -> Path:
    c = tmp_path / "copy"
    shutil.copytree(tiny_reproduction, c)
    return c


def _no_leftovers(folder: Path) -> None:
    # no staging folder nor figures moved aside; the lock file stays (run_folder.RunLock)
    assert not [p.name for p in folder.iterdir() if p.name.startswith(".") and p.name != ".lock"]


@pytest.mark.parametrize(
    "failure",
    [PermissionError(13, "Permission denied", "figures/fig3.png"), KeyboardInterrupt()],
    ids=["failing", "interrupted"],
)
def test_a_failed_rebuild_leaves_the_previous_result(copy: Path, monkeypatch, failure):
    before = _results(copy)
    assert len([k for k in before if k.startswith("figures/")]) >= 15

    def fail(*args, **kwargs):
        raise failure

    monkeypatch.setattr(results, "draw", fail)
    with pytest.raises(type(failure)):
        pipeline.rebuild(copy, log=lambda s: None)
    assert _results(copy) == before
    _no_leftovers(copy)


@pytest.mark.slow
def test_a_failed_report_write_leaves_the_previous_result(copy: Path, monkeypatch):
    """The last step failing (the report on a full disk): nothing of the new result is in."""
    import ilgm.reproduce.report as report

    before = _results(copy)

    def fail(path, **kwargs):
        Path(path).write_text("half a report", encoding="utf-8")
        raise OSError(28, "No space left on device", str(path))

    monkeypatch.setattr(report, "write_report", fail)
    with pytest.raises(OSError):
        pipeline.rebuild(copy, log=lambda s: None)
    assert _results(copy) == before
    _no_leftovers(copy)


@pytest.mark.slow
def test_a_complete_rebuild_replaces_the_result(copy: Path):
    before = _results(copy)
    (copy / "figures" / "stale.png").write_bytes(b"a figure no report names")
    pipeline.rebuild(copy, log=lambda s: None)
    after = _results(copy)
    assert "figures/stale.png" not in after  # figures/ is the new set, not a mix
    assert after["measurements.json"] == before["measurements.json"]
    _no_leftovers(copy)


def test_report_only_with_a_truncated_extras_file(copy: Path, capsys):
    npz = next(iter(sorted((copy / "extras").rglob("*.npz"))))
    npz.write_bytes(npz.read_bytes()[:100])
    before = _results(copy)
    rc = main(["reproduce", "--report-only", "--out", str(copy)])
    err = capsys.readouterr().err.strip()
    assert rc == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert str(npz) in err and "BadZipFile" in err and "previous report is kept" in err, err
    assert _results(copy) == before


def _runs(folder: Path) -> dict[str, bytes]:
    """Every file of the run folders and extras (the lock files apart)."""
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for sub in ("runs", "extras")
        for p in sorted((folder / sub).rglob("*"))
        if p.is_file() and p.name != ".lock"
    }


@pytest.mark.slow
def test_an_interrupted_rerun_leaves_the_previous_runs(copy: Path, monkeypatch):
    """A rerun into a finished reproduction trains its runs in a staging place, swapped in
    with the report: stopped after its runs (before: they were trained again in place, and
    run.json said "running", so `--report-only` refused the folder), the previous result is
    whole, its runs included, and `--report-only` rebuilds it."""
    from ilgm.reproduce import TINY, reproduce

    before, runs = _results(copy), _runs(copy)

    def stop(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(results, "draw", stop)
    with pytest.raises(KeyboardInterrupt):
        reproduce(copy, budget=TINY, only="se2a", jobs=1, log=lambda s: None)
    assert _results(copy) == before
    assert _runs(copy) == runs
    _no_leftovers(copy)
    monkeypatch.undo()
    assert main(["reproduce", "--report-only", "--out", str(copy)]) == 0


@pytest.mark.slow
def test_a_complete_rerun_replaces_the_runs(copy: Path):
    from ilgm.reproduce import TINY, reproduce

    before, runs = _results(copy), _runs(copy)
    reproduce(copy, budget=TINY, only="se2a", jobs=1, log=lambda s: None)
    after = _runs(copy)
    assert sorted(after) == sorted(runs)  # every run folder there, the kept ones too
    changed = {k for k in after if after[k] != runs[k]}
    assert changed and all("se2a" in k for k in changed), sorted(changed)[:5]
    assert all(after[k] == runs[k] for k in after if "se2a" not in k)  # the kept: as they were
    assert _results(copy)["measurements.json"] == before["measurements.json"]
    _no_leftovers(copy)
