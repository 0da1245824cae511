"""Issue 24's newcomer frictions of the command line and the Python API (c, d, e, f, i): the
hint for a negative value after an option; a location beyond the arm's reach warned, the
reach named; `summary --plot` without a name; errors naming `force=True` from Python and
`--force` from the CLI; `ilgm run RUNFOLDER`'s default folder named from the run."""

from __future__ import annotations

import warnings
from pathlib import Path

import pytest

from ilgm import bounds, session
from ilgm.cli import main
from ilgm.config import load_config
from ilgm.session.run_folder import SessionError


@pytest.fixture(scope="module")
def se4_run(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("frictions") / "se4-seed1"
    session.train(load_config("se4", {"MAXBABBLE": 20, "seed": 1}), out, progress=False)
    return out


def test_negative_value_hint(se4_run, capsys):
    # c: `--object-at -200,-300,500` is read as an option; the error says how to write it
    with pytest.raises(SystemExit) as e:
        main(["test", str(se4_run), "--object-at", "-200,-300,500"])
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "expected one argument" in err and "--object-at=-200,-300,500" in err, err


def test_beyond_reach_warned_with_the_reach(se4_run, capsys):
    # d: accepted (a test of failure is allowed) but said, the reach named, on the CLI ...
    rc = main(["test", str(se4_run), "--object-at=5000,0,0", "--trials", "2", "--quiet"])
    assert rc == 0
    err = capsys.readouterr().err
    assert "warning" in err and f"reach of {bounds.ARM_REACH:g}" in err, err
    assert err.count("reach of") == 1  # once, not again as a Python warning
    # ... and from Python, as a warning; within reach, nothing
    with pytest.warns(bounds.ReachWarning, match="arm's reach of 1858"):
        session.test(se4_run, 2, object_at=[(5000.0, 0.0, 0.0)], name="far")
    with warnings.catch_warnings():
        warnings.simplefilter("error", bounds.ReachWarning)
        session.test(se4_run, 2, object_at=[(-200.0, -300.0, 500.0)], name="near")
    assert bounds.beyond_reach((-200.0, -300.0, 500.0)) is None


def test_summary_plot_default_file(se4_run, tmp_path, monkeypatch, capsys):
    # e: --plot alone writes a file named from the run into the current folder
    monkeypatch.chdir(tmp_path)
    assert main(["summary", str(se4_run), "--plot"]) == 0
    out = tmp_path / f"ilgm-summary-{se4_run.name}.png"
    assert out.is_file() and out.stat().st_size > 10_000
    assert f"wrote {out.name}" in capsys.readouterr().out


def test_force_named_as_the_caller_writes_it(se4_run, capsys):
    # f: from Python the argument (force=True), from the CLI the flag (--force)
    with pytest.raises(SessionError) as e:
        session.train("se4", se4_run, trials=20, seed=1, progress=False)
    assert "force=True" in str(e.value) and "--force" not in str(e.value), str(e.value)
    rc = main(["run", "se4", "--trials", "20", "--seed", "1", "--out", str(se4_run), "--quiet"])
    assert rc == 2
    err = capsys.readouterr().err
    assert "--force replaces it" in err and "force=True" not in err, err
    session.test(se4_run, 2, name="dup")
    with pytest.raises(SessionError, match=r"force=True"):
        session.test(se4_run, 2, name="dup")
    assert main(["test", str(se4_run), "--trials", "2", "--name", "dup", "--quiet"]) == 2
    assert "choose another --name" in capsys.readouterr().err


def test_run_of_a_run_folder_named_from_it(se4_run, tmp_path, monkeypatch, capsys):
    # i: `ilgm run RUNFOLDER` without --out: runs/<the run's name>-seed<S>, not config-seed<S>
    monkeypatch.chdir(tmp_path)
    assert main(["run", str(se4_run), "--trials", "5", "--quiet"]) == 0
    made = sorted(p.name for p in (tmp_path / "runs").iterdir())
    assert made == ["se4-seed1"], made
    # never the folder itself: beside it
    assert session.default_run_dir(str(se4_run / "config.toml"), 1, root=se4_run.parent) == (
        se4_run.parent / "se4-seed1-again"
    )
    assert session.default_run_dir("se1a", 0) == Path("runs/se1a-seed0")
