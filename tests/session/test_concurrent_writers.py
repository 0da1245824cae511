"""Concurrent writers (issue 25, class 4): two `ilgm run ... --out NEW` started at the same
instant give one run and one clear refusal, whichever wins; the folder is created by one of
them (an atomic mkdir) and never removed by the other (before: in 2 of 15 tries both failed
and no folder was left, one on "config.toml.<pid>.tmp: No such file or directory", the
other "in use by PID ?"). Two `reproduce --out X` at once: one reproduction, one refusal."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from ilgm import session


def _start_together(argvs: list[list[str]], delay: float = 4.0) -> list[subprocess.Popen]:
    """Processes that import everything, then wait for the same instant to run ``main``."""
    at = time.time() + delay
    script = textwrap.dedent(
        f"""
        import sys, time
        from ilgm.cli import main
        import ilgm.session, ilgm.reproduce
        while time.time() < {at!r}:
            pass
        sys.exit(main(sys.argv[1:]))
        """
    )
    return [
        subprocess.Popen(
            [sys.executable, "-c", script, *argv],
            stdout=subprocess.PIPE,
            stderr=subprocess.PIPE,
            text=True,
        )
        for argv in argvs
    ]


@pytest.mark.slow
def test_two_runs_into_one_new_folder(tmp_path: Path):
    for k in range(6):
        out = tmp_path / f"try{k}" / "run"
        argv = ["run", "se1a", "--trials", "30", "--out", str(out), "--quiet"]
        procs = _start_together([argv, argv])
        results = [(p.wait(timeout=300), p.stderr.read()) for p in procs]
        codes = sorted(rc for rc, _ in results)
        assert codes == [0, 2], results
        (refusal,) = [err.strip() for rc, err in results if rc == 2]
        assert len(refusal.splitlines()) == 1, refusal
        assert "in use by" in refusal or "already there" in refusal, refusal
        assert ".tmp" not in refusal and "No such file" not in refusal, refusal
        assert session.load_run(out).complete


@pytest.mark.slow
def test_two_reproductions_into_one_folder(tmp_path: Path):
    out = tmp_path / "rep"
    argv = ["reproduce", "--tiny", "--only", "se2a", "--out", str(out), "--jobs", "1"]
    procs = _start_together([argv, argv])
    results = [(p.wait(timeout=600), p.stderr.read()) for p in procs]
    assert sorted(rc for rc, _ in results) == [0, 2], results
    (refusal,) = [err.strip() for rc, err in results if rc == 2]
    assert "in use by" in refusal, refusal
    assert (out / "report.html").is_file()


def test_every_writing_command_takes_the_folders_lock(tmp_path: Path):
    """reproduce, sweep and ablate refuse a folder another writer holds (here: this process
    through a second open of the lock), before writing anything."""
    from ilgm.reproduce import TINY, reproduce
    from ilgm.reproduce.ablation import ablate
    from ilgm.session.run_folder import LOCK, RunLock
    from ilgm.sweep.runner import run_sweep

    calls = {
        "rep": lambda out: reproduce(out, budget=TINY, only="se2a", jobs=1, log=lambda s: None),
        "sweep": lambda out: run_sweep(
            "se1a", "0", {}, trials=30, test_trials=5, out=out, jobs=1, progress=False
        ),  # fmt: skip
        "abl": lambda out: ablate(
            out,
            only=["se4"],
            switches=["hpLearning"],
            budget=TINY,
            seeds=1,
            jobs=1,
            log=lambda s: None,
        ),  # fmt: skip
    }
    for name, call in calls.items():
        out = tmp_path / name
        out.mkdir()
        with RunLock(out), pytest.raises(session.SessionError, match="in use by PID"):
            call(out)
        assert sorted(p.name for p in out.iterdir()) == [LOCK], name


def test_test_and_physics_take_the_runs_lock(tmp_path: Path, capsys):
    """`ilgm test` and `ilgm physics` refuse a run another writer holds, in one line naming
    its PID, and write nothing (before: `physics` judged the test log and wrote its table
    beside it whoever else was writing the folder)."""
    pytest.importorskip("mujoco")
    from ilgm.cli import main
    from ilgm.config import load_config
    from ilgm.session.run_folder import RunLock

    run = tmp_path / "run"
    session.train(load_config("se1a", {"MAXBABBLE": 20, "seed": 3}), run, progress=False)
    session.test(run, 4, progress=False)
    before = {p: p.read_bytes() for p in (run / "tests").iterdir()}
    with RunLock(run):
        for argv in (["test", str(run), "--quiet"], ["physics", str(run), "--trials", "2"]):
            rc = main(argv)
            err = capsys.readouterr().err.strip()
            assert rc == 2 and len(err.splitlines()) == 1, err
            assert f"{run}: in use by PID" in err, err
    assert {p: p.read_bytes() for p in (run / "tests").iterdir()} == before
    assert main(["physics", str(run), "--trials", "2"]) == 0  # free again: it runs
    assert any(p.name.endswith(".physics.parquet") for p in (run / "tests").iterdir())
