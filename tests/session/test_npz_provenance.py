"""Checkpoints, snapshots and final weights carry the run's identity (issue 25, class 2): a
run id and the config's digest, in the .npz's zip comment, checked on reading. Before, a
weights.npz or checkpoint.npz of another run of the same experiment (the same shapes) was
used silently: `test` tested it, `resume` went on from it or said "already complete"."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from session_helpers import assert_same_weights, se3_config, weights_of

from ilgm import session
from ilgm.cli import main
from ilgm.config import load_config
from ilgm.session.run_folder import load_checkpoint


def _other(trials: int):
    # the same experiment and seed, one value other: the same shapes, another run
    cfg = se3_config(trials)
    return load_config("se3b", {**cfg.to_dict(), "MAXROTATE": 4})


@pytest.fixture(scope="module")
def runs(tmp_path_factory) -> Path:
    root = tmp_path_factory.mktemp("npz")
    session.train(se3_config(40), root / "done", progress=False)
    session.train(_other(40), root / "other", progress=False)
    session.train(se3_config(60), root / "half", progress=False, until=30)
    session.train(_other(60), root / "otherhalf", progress=False, until=30)
    return root


def _one_line(capsys, rc: int) -> str:
    err = capsys.readouterr().err.strip()
    assert rc == 2 and len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert len(err) < 400, err
    return err


def test_every_npz_carries_the_run_identity(runs: Path):
    from ilgm.session.run_folder import npz_stamp

    meta = json.loads((runs / "done" / "run.json").read_text(encoding="utf-8"))
    want = {"run_id": meta["run_id"], "config_sha256": meta["config_sha256"]}
    files = [runs / "done" / "checkpoint.npz", runs / "done" / "weights.npz"]
    files += sorted((runs / "done" / "weights").glob("*.npz"))
    assert len(files) >= 3
    for p in files:
        assert npz_stamp(p) == want, p
    with np.load(files[1]) as f:  # the arrays read as before: np.load ignores the stamp
        assert sorted(f.files) == sorted(weights_of(runs / "done"))
    session.load_run(runs / "done").learner.load(files[1])  # Learner.load reads it


def test_final_weights_of_another_run_are_refused_and_rewritten(runs: Path, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "done", run)
    shutil.copy(runs / "other" / "weights.npz", run / "weights.npz")
    err = _one_line(capsys, main(["test", str(run), "--quiet"]))
    assert f"{run / 'weights.npz'}: not this run's final weights (another run" in err, err
    assert f"ilgm resume {run}" in err
    assert main(["resume", str(run), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "written again from the checkpoint" in out and "already complete" not in out, out
    _, ckpt = load_checkpoint(run / "checkpoint.npz")
    assert_same_weights(weights_of(run), ckpt)
    assert_same_weights(weights_of(run), weights_of(runs / "done"))
    assert main(["resume", str(run), "--quiet"]) == 0  # now this run's: left as it is
    assert "already complete" in capsys.readouterr().out


def test_a_checkpoint_of_another_run_is_refused_by_name(runs: Path, tmp_path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "half", run)
    shutil.copy(runs / "otherhalf" / "checkpoint.npz", run / "checkpoint.npz")
    before = {p: p.read_bytes() for p in run.rglob("*") if p.is_file()}
    for argv in (["resume", str(run), "--quiet"], ["summary", str(run)]):
        err = _one_line(capsys, main(argv))
        assert f"{run / 'checkpoint.npz'}: checkpoint of another run (made with config" in err
    assert {p: p.read_bytes() for p in run.rglob("*") if p.is_file()} == before


def test_weights_of_another_run_named_for_test_are_refused(runs: Path, capsys):
    other = sorted((runs / "other" / "weights").glob("*.npz"))[0]
    err = _one_line(capsys, main(["test", str(runs / "done"), "--weights", str(other), "--quiet"]))
    assert f"{other}: weights of another run" in err, err
