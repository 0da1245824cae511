"""Issue 30, frictions 7 and 8: a misspelt option or value answered on one line first, by the
command it was typed after, with a suggestion; an out-of-range option named as typed; and
progress outside a terminal (a plain line every few seconds on stderr)."""

from __future__ import annotations

import pytest

from ilgm import session
from ilgm.cli import main
from ilgm.session import ProgressBar


def _first_line(argv, capsys) -> str:
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err
    assert "Traceback" not in err
    return err.splitlines()[0]


def test_misspelt_option_suggested_by_its_command(capsys, tmp_path):
    line = _first_line(["run", "se1a", "--trails", "100", "--out", str(tmp_path / "r")], capsys)
    assert line.startswith("ilgm run: error: unrecognized arguments: --trails"), line
    assert "did you mean --trials?" in line, line
    assert not (tmp_path / "r").exists()
    line = _first_line(["test", "somewhere", "--trails=5"], capsys)
    assert line.startswith("ilgm test: error:") and "did you mean --trials?" in line, line


def test_misspelt_choice_error_first_with_suggestion(capsys):
    line = _first_line(["run", "se1a", "--profile", "mujuco"], capsys)
    assert line.startswith("ilgm run: error: argument --profile: invalid choice: 'mujuco'"), line
    assert "did you mean 'mujoco'?" in line, line
    line = _first_line(["rn", "se1a"], capsys)
    assert line.startswith("ilgm: error:") and "did you mean 'run'?" in line, line


@pytest.mark.parametrize("trials", [["--trials", "-5"], ["--trials=-5"], ["--trials", "0"]])
def test_trials_out_of_range_names_the_option(trials, tmp_path, capsys):
    assert main(["run", "se1a", *trials, "--out", str(tmp_path / "r")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("ilgm run: error: --trials: must be at least 1, got "), err
    assert "MAXBABBLE" not in err and err.count("\n") == 1, err
    assert not (tmp_path / "r").exists()


def test_progress_lines_without_a_terminal(tmp_path, capsys):
    # capsys's stderr is no terminal: the bar gives way to plain lines
    assert ProgressBar().lines is True
    bar = ProgressBar(desc="se1a", every_s=0.0)
    session.train("se1a", tmp_path / "a", trials=4, progress=False, callbacks=[bar])
    err = capsys.readouterr().err
    lines = [x for x in err.splitlines() if x.startswith("se1a: ")]
    assert lines[0].startswith("se1a: 1/4 trials (25%)"), err
    assert lines[-1].startswith("se1a: 4/4 trials (100%)"), err
    assert "trials/s" in lines[-1] and "\r" not in err
    # the default: every few seconds, silent for a run shorter than that
    quiet = ProgressBar(desc="se1a")
    assert 1.0 <= quiet.every_s <= 10.0
    session.train("se1a", tmp_path / "b", trials=2, progress=False, callbacks=[quiet])
    assert "se1a: " not in capsys.readouterr().err
