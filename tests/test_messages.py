"""Messages (issue 25, class 6): a file the user names that is a folder is said as such, by
its name, with nothing left behind (before: `ilgm demo --out DIR` failed on its own
temporary file and left it, a weights.npz made a folder gave "weights.npz.<pid>.tmp: Is a
directory"); the error for a checkpoint of another experiment is a readable line (before:
1,981 characters, SE4's 81 conditions listed)."""

from __future__ import annotations

import io
import shutil
from pathlib import Path

import numpy as np
import pytest

from ilgm import session
from ilgm.cli import main
from ilgm.config import load_config


def _one_line(capsys, rc: int, command: str) -> str:
    err = capsys.readouterr().err.strip()
    assert rc == 2, err
    assert len(err.splitlines()) == 1 and "Traceback" not in err, err
    assert err.startswith(f"ilgm {command}: error: "), err
    return err


def test_demo_into_a_folder(tmp_path: Path, capsys):
    folder = tmp_path / "pictures"
    folder.mkdir()
    err = _one_line(capsys, main(["demo", "--out", str(folder)]), "demo")
    assert f"{folder}: is a folder; give a file name" in err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pictures"]  # nothing left behind
    assert not list(folder.iterdir())


def test_figure_writers_refuse_a_folder_and_leave_nothing(tmp_path: Path):
    import matplotlib.pyplot as plt

    from ilgm.viz.figures import save_figure
    from ilgm.viz.show import write_animation

    folder = tmp_path / "f.png"
    folder.mkdir()
    with pytest.raises(IsADirectoryError, match="is a folder"):
        save_figure(plt.figure(), folder)
    with pytest.raises(IsADirectoryError, match="is a folder"):
        write_animation(None, tmp_path / "f.png")  # before any frame is drawn
    assert sorted(p.name for p in tmp_path.iterdir()) == ["f.png"]


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    root = tmp_path_factory.mktemp("messages")
    session.train(load_config("se1a", {"MAXBABBLE": 40, "seed": 1}), root / "done", progress=False)
    half = {"MAXBABBLE": 200, "seed": 1}
    session.train(load_config("se1a", half), root / "se1a", progress=False, until=20)
    session.train(load_config("se4", half), root / "se4", progress=False, until=20)
    se4 = load_config("se4", {"MAXBABBLE": 20, "seed": 1})
    session.train(se4, root / "se4done", progress=False)
    return root


def test_weights_made_a_folder(runs: Path, tmp_path: Path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "done", run)
    (run / "weights.npz").unlink()
    (run / "weights.npz").mkdir()
    err = _one_line(capsys, main(["resume", str(run), "--quiet"]), "resume")
    assert f"{run / 'weights.npz'}: is a folder where a file belongs" in err
    assert ".tmp" not in err
    assert not [p for p in run.iterdir() if ".tmp" in p.name]


def test_checkpoint_of_another_experiment(runs: Path, tmp_path: Path, capsys):
    run = tmp_path / "run"
    shutil.copytree(runs / "se1a", run)
    shutil.copy(runs / "se4" / "checkpoint.npz", run / "checkpoint.npz")
    err = _one_line(capsys, main(["resume", str(run), "--quiet"]), "resume")
    # refused by its stamp (another run's config) before its shapes are read
    assert "checkpoint.npz: checkpoint of another run (made with config" in err, err
    assert ("--from-snapshot" in err or "run --force" in err) and len(err) < 500, len(err)


def test_read_trial_log_names_what_is_wrong(runs: Path, tmp_path: Path):
    """Before: an empty table for a folder that does not exist, 0 rows for a column that
    does not (issue 25, class 2)."""
    with pytest.raises(session.SessionError, match="not a run folder"):
        session.read_trial_log(tmp_path / "nonexistent" / "run")
    with pytest.raises(session.SessionError, match=r"columns \['nope'\]: not in the trial log"):
        session.read_trial_log(runs / "done", columns=["nope"])
    assert session.read_trial_log(runs / "done", columns=["success"]).num_rows == 40


def test_weights_of_another_experiment_are_rewritten(runs: Path, tmp_path: Path, capsys):
    """Before: `test` called them damaged, `resume` said "already complete" and kept them."""
    run = tmp_path / "run"
    shutil.copytree(runs / "done", run)
    good = (run / "weights.npz").read_bytes()
    shutil.copy(runs / "se4done" / "weights.npz", run / "weights.npz")
    err = _one_line(capsys, main(["test", str(run), "--quiet"]), "test")
    assert "weights.npz: not this run's final weights" in err and "ilgm resume" in err, err
    assert main(["resume", str(run), "--quiet"]) == 0
    assert (run / "weights.npz").read_bytes() != (runs / "se4done" / "weights.npz").read_bytes()
    assert session.load_run(run).complete
    with np.load(run / "weights.npz") as a, np.load(io.BytesIO(good)) as b:
        assert sorted(a.files) == sorted(b.files)
        assert all(np.array_equal(a[k], b[k]) for k in a.files)  # from the checkpoint
