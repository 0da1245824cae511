"""A run's config.toml edited after the run began (issue 25, class 2): before, `resume` went
on with the edited values ("complete", with another log and nothing recorded) and `summary`
said "stopped: 1500 of 1000" for a MAXBABBLE edited below the trials done. Now every reader
refuses it with the changes named, and `resume --accept-config` goes on with them, recorded
in run.json."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from session_helpers import se3_config

from ilgm import session
from ilgm.cli import main


@pytest.fixture(scope="module")
def half(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("edited") / "half"
    session.train(se3_config(60), out, progress=False, until=30)
    return out


def _edit(run: Path, old: str, new: str) -> None:
    path = run / "config.toml"
    text = path.read_text(encoding="utf-8")
    assert old in text
    path.write_text(text.replace(old, new), encoding="utf-8")


def test_an_edited_config_is_refused_by_every_reader(half: Path, tmp_path: Path, capsys):
    run = tmp_path / "run"
    shutil.copytree(half, run)
    _edit(run, "MAXROTATE = 5\n", "MAXROTATE = 3\n")
    _edit(run, "MAXBABBLE = 60\n", "MAXBABBLE = 20\n")
    before = {p: p.read_bytes() for p in run.rglob("*") if p.is_file()}
    for argv in (["resume", run, "--quiet"], ["summary", run], ["test", run, "--quiet"]):
        rc = main([str(a) for a in argv])
        err = capsys.readouterr().err.strip()
        assert rc == 2 and len(err.splitlines()) == 1, err
        assert "config.toml: edited since the run began" in err, err
        assert "MAXROTATE 5 -> 3" in err and "MAXBABBLE 60 -> 20" in err, err
        assert f"ilgm resume --accept-config {run}" in err, err
    assert {p: p.read_bytes() for p in run.rglob("*") if p.is_file()} == before


def test_accept_config_goes_on_and_records_it(half: Path, tmp_path: Path):
    run = tmp_path / "run"
    shutil.copytree(half, run)
    _edit(run, "MAXROTATE = 5\n", "MAXROTATE = 3\n")
    summary = session.resume(run, progress=False, accept_config=True)
    assert summary.complete
    meta = json.loads((run / "run.json").read_text(encoding="utf-8"))
    (acc,) = meta["config_accepted"]
    assert acc["trial"] == 30 and acc["changes"] == ["MAXROTATE 5 -> 3"]
    assert session.load_run(run).complete  # the accepted values are the run's now
    # its parts from before the edit carry the old config's digest: still this run's
    assert session.resume(run, progress=False).complete


def test_a_log_part_of_another_seed_is_refused(tmp_path: Path):
    """Before: resumed over (rc 0, 29 columns differing from a straight run)."""
    runs = {}
    for seed in (11, 12):
        runs[seed] = tmp_path / f"seed{seed}"
        session.train(
            se3_config(60, seed), runs[seed], progress=False, checkpoint_every=20, until=40
        )
    part = "train-00000000-00000020.parquet"
    shutil.copy(runs[12] / "log" / part, runs[11] / "log" / part)
    before = {p: p.read_bytes() for p in runs[11].rglob("*") if p.is_file()}
    with pytest.raises(session.SessionError, match=f"{part}: a log part of another run"):
        session.resume(runs[11], progress=False)
    assert {p: p.read_bytes() for p in runs[11].rglob("*") if p.is_file()} == before


def test_the_stamp_keeps_resumed_runs_identical_in_rows_and_config(tmp_path: Path):
    straight, resumed = tmp_path / "straight", tmp_path / "resumed"
    session.train(se3_config(60), straight, progress=False, checkpoint_every=20)
    session.train(se3_config(60), resumed, progress=False, checkpoint_every=20, until=20)
    session.resume(resumed, progress=False)
    parts = sorted(p.name for p in (straight / "log").iterdir())
    assert parts == sorted(p.name for p in (resumed / "log").iterdir()) and len(parts) == 3
    for name in parts:  # the same rows and the same config stamp; the run ids differ
        a, b = pq.read_table(straight / "log" / name), pq.read_table(resumed / "log" / name)
        assert a.equals(b)
        meta_a, meta_b = a.schema.metadata, b.schema.metadata
        assert meta_a[b"ilgm.config_sha256"] == meta_b[b"ilgm.config_sha256"]
        assert meta_a[b"ilgm.run_id"] != meta_b[b"ilgm.run_id"]


def test_a_comment_is_not_an_edit(half: Path, tmp_path: Path):
    run = tmp_path / "run"
    shutil.copytree(half, run)
    path = run / "config.toml"
    path.write_text("# a note of mine\n" + path.read_text(encoding="utf-8"), encoding="utf-8")
    assert session.resume(run, progress=False).complete
