"""The CLI: run, resume, test, list, summary; --help; errors as one line and status 2."""

from __future__ import annotations

import pytest

from ilgm import session
from ilgm.cli import main


def test_run_summary_test_resume(tmp_path, capsys):
    out = tmp_path / "a"
    argv = [
        "run",
        "se3b",
        "--trials",
        "40",
        "--seed",
        "7",
        "--out",
        str(out),
        "--quiet",
        "--set",
        "MAXROTATE=5",
        "MAXREACH=2",
    ]
    assert main(argv) == 0
    text = capsys.readouterr().out
    assert "complete: 40 of 40 trials" in text
    cfg = session.load_run(out).config
    assert (cfg.MAXBABBLE, cfg.seed, cfg.MAXROTATE, cfg.MAXREACH) == (40, 7, 5, 2)
    assert session.read_trial_log(out).num_rows == 40

    assert main(["summary", str(out)]) == 0
    text = capsys.readouterr().out
    assert "40 of 40 trials" in text and "weights.npz" in text and "config.toml" in text
    assert text.count("%") >= 11  # overall and 10 blocks

    assert main(["test", str(out), "--trials", "6", "--condition", "tilt=90", "--quiet"]) == 0
    assert "test-001" in capsys.readouterr().out
    assert session.read_test_log(out, "test-001").num_rows == 6

    # The untrained learner (the random-plan baseline) by name, as the docs write it.
    assert main(["test", str(out), "--trials", "3", "--weights", "initial", "--quiet"]) == 0
    assert "test-002" in capsys.readouterr().out
    import json

    assert json.loads((out / "tests" / "test-002.json").read_text())["weights"] == "initial"

    assert main(["resume", str(out), "--quiet"]) == 0
    assert "already complete" in capsys.readouterr().out

    # Running into the same folder again is refused, with the way out named.
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert "ilgm resume" in err and "--force" in err and err.count("\n") == 1


def test_until_and_resume(tmp_path, capsys):
    out = tmp_path / "b"
    assert (
        main(
            [
                "run",
                "se2",
                "--trials",
                "30",
                "--out",
                str(out),
                "--quiet",
                "--until",
                "12",
                "--checkpoint-every",
                "5",
            ]
        )
        == 0
    )
    assert f"ilgm resume {out}" in capsys.readouterr().out
    assert main(["resume", str(out), "--quiet"]) == 0
    assert session.read_trial_log(out).num_rows == 30


def test_default_out_folder(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["run", "se2b", "--trials", "3", "--seed", "4", "--quiet"]) == 0
    assert (tmp_path / "runs" / "se2b-seed4" / "run.json").is_file()


def test_list(capsys):
    assert main(["list"]) == 0
    text = capsys.readouterr().out
    for name in ("se1a", "se1b", "se2", "se3", "se4", "se2a", "se3b", "se1a_left"):
        assert f"  {name} " in text


@pytest.mark.parametrize(
    "cmd", [[], ["run"], ["resume"], ["test"], ["list"], ["summary"], ["demo"]]
)
def test_help_exits_0(cmd, capsys):
    with pytest.raises(SystemExit) as e:
        main([*cmd, "--help"])
    assert e.value.code == 0
    assert "usage: ilgm" in capsys.readouterr().out


@pytest.mark.parametrize(
    "argv, words",
    [
        (["run", "se9"], "no such config"),
        (["run", "se2", "--set", "Randomnes=0.5"], "Randomnes"),
        (["run", "se2", "--set", "Randomness"], "TAG=VALUE"),
        (["run", "se2", "--trials", "-5"], "--trials"),
        (["resume", "/nonexistent/run"], "no such run folder"),
        (["summary", "/nonexistent/run"], "no such run folder"),
        (["test", "/nonexistent/run"], "no such run folder"),
    ],
)
def test_errors_are_one_line_status_2(argv, words, tmp_path, capsys):
    assert main([*argv, *(["--out", str(tmp_path / "x")] if argv[0] == "run" else [])]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1 and "Traceback" not in err
    assert not (tmp_path / "x").exists()
