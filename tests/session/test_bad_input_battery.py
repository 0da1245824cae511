"""Every damaged file, foreign file, OS error and extreme value a hostile user can give
(issue 10, defects 6, 7, 9): exit status 2, one line naming what is wrong, which file or
value, and what to do; no traceback; nothing half-written (the folder byte for byte as it
was, or no folder at all). Before issue 10, 24 of the issue's 135 inputs ended in a
traceback; these are those and their kin."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from session_helpers import SE3_SMALL, assert_same_weights, weights_of

from ilgm import session
from ilgm.cli import main
from ilgm.config import load_config
from ilgm.motor import MotorPlan

N = 60


def _cfg():
    return load_config("se3b", {**SE3_SMALL, "MAXBABBLE": N, "seed": 2})


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    root = tmp_path_factory.mktemp("battery")
    complete, half = root / "complete", root / "half"
    session.train(_cfg(), complete, progress=False, checkpoint_every=20)
    session.train(_cfg(), half, progress=False, checkpoint_every=20, until=40)
    return complete, half


def _state(folder: Path) -> dict[str, bytes]:
    if not folder.exists():
        return {}
    return {
        p.relative_to(folder).as_posix(): p.read_bytes()
        for p in sorted(folder.rglob("*"))
        if p.is_file()
    }


def _one_line_error(argv, capsys, words=()):
    rc = main([str(a) for a in argv])
    err = capsys.readouterr().err.strip()
    assert rc == 2, (rc, err)
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err and err.startswith(f"ilgm {argv[0]}: error: ")
    for w in words:
        assert w in err, (w, err)
    return err


def _truncate(p: Path) -> None:
    p.write_bytes(p.read_bytes()[: max(1, p.stat().st_size // 2)])


def _zero(p: Path) -> None:
    p.write_bytes(b"")


def _flip(p: Path) -> None:
    b = bytearray(p.read_bytes())
    b[len(b) // 2] ^= 0xFF
    p.write_bytes(bytes(b))


def _flip_data(p: Path) -> None:
    """A byte flipped inside each column's data pages (the middle of a Parquet file is its
    footer's statistics, which no reader checks)."""
    rg = pq.ParquetFile(p).metadata.row_group(0)
    b = bytearray(p.read_bytes())
    for i in range(rg.num_columns):
        c = rg.column(i)
        b[c.data_page_offset + c.total_compressed_size // 2] ^= 0xFF
    p.write_bytes(bytes(b))


def _foreign_part(p: Path) -> None:
    pq.write_table(pa.table({"x": list(range(20))}), p)


DAMAGE = {"truncated": _truncate, "empty": _zero, "bit-flipped": _flip}


@pytest.mark.parametrize("how", sorted(DAMAGE))
@pytest.mark.parametrize("command", ["resume", "summary", "test"])
def test_damaged_checkpoint(folders, tmp_path, capsys, how, command):
    src = folders[1]
    out = tmp_path / "run"
    shutil.copytree(src, out)
    DAMAGE[how](out / "checkpoint.npz")
    before = _state(out)
    argv = [command, out] + (["--weights", "checkpoint.npz"] if command == "test" else [])
    err = _one_line_error(argv, capsys, ["checkpoint.npz", "damaged"])
    assert "--from-snapshot" in err
    assert _state(out) == before


@pytest.mark.parametrize("how", sorted(DAMAGE))
def test_damaged_final_weights(folders, tmp_path, capsys, how):
    out = tmp_path / "run"
    shutil.copytree(folders[0], out)
    DAMAGE[how](out / "weights.npz")
    before = _state(out)
    _one_line_error(["summary", out], capsys, ["weights.npz", "damaged", "ilgm resume"])
    _one_line_error(["test", out, "--trials", "2"], capsys, ["weights.npz"])
    assert _state(out) == before
    # And resume writes them again, from the checkpoint.
    assert main(["resume", str(out), "--quiet"]) == 0
    assert_same_weights(weights_of(out), weights_of(folders[0]))


@pytest.mark.parametrize("how", ["truncated", "empty", "bit-flipped", "foreign"])
@pytest.mark.parametrize("command", ["resume", "summary"])
def test_damaged_or_foreign_log_part(folders, tmp_path, capsys, how, command):
    out = tmp_path / "run"
    shutil.copytree(folders[1], out)
    part = out / "log" / "train-00000020-00000040.parquet"
    {**DAMAGE, "bit-flipped": _flip_data, "foreign": _foreign_part}[how](part)
    before = _state(out)
    err = _one_line_error(
        [command, out, "--quiet"] if command == "resume" else [command, out],
        capsys,
        ["train-00000020-00000040.parquet"],
    )
    assert "damaged" in err or "not a trial log" in err
    assert _state(out) == before  # resume made no trial


def test_from_snapshot_recovers_a_damaged_checkpoint_and_log_tail(folders, tmp_path, capsys):
    """The way out the messages name: the last snapshot the log covers, the same run."""
    out = tmp_path / "run"
    shutil.copytree(folders[1], out)  # 40 of 60 trials; snapshots every 30 (weightSave)
    _flip(out / "checkpoint.npz")
    _truncate(out / "log" / "train-00000020-00000040.parquet")
    # The log is intact to trial 20 only: no snapshot at or before it but none (30 > 20).
    err = _one_line_error(["resume", out, "--from-snapshot", "--quiet"], capsys, ["no snapshot"])
    assert "ilgm run --force" in err
    shutil.rmtree(out)
    shutil.copytree(folders[1], out)
    _flip(out / "checkpoint.npz")
    assert main(["resume", str(out), "--from-snapshot", "--quiet"]) == 0
    assert session.read_trial_log(out).equals(session.read_trial_log(folders[0]))
    assert_same_weights(weights_of(out), weights_of(folders[0]))


@pytest.mark.parametrize(
    "text",
    ['["a", "list"]', "{not json", b"\xff\xfe\x00\x01"],
    ids=["list", "not-json", "binary"],
)
@pytest.mark.parametrize("command", ["resume", "summary"])
def test_damaged_run_json(folders, tmp_path, capsys, text, command):
    out = tmp_path / "run"
    shutil.copytree(folders[1], out)
    p = out / "run.json"
    p.write_bytes(text if isinstance(text, bytes) else text.encode())
    before = _state(out)
    _one_line_error([command, out], capsys, ["run.json"])
    assert _state(out) == before


def test_damaged_config_toml(folders, tmp_path, capsys):
    out = tmp_path / "run"
    shutil.copytree(folders[1], out)
    (out / "config.toml").write_bytes(b"\xff\x00garbage = = =")
    before = _state(out)
    _one_line_error(["resume", out], capsys, ["config.toml"])
    _one_line_error(["summary", out], capsys, ["config.toml"])
    assert _state(out) == before


RES = {
    "non-utf8": (b"MAXBABBLE 10\n\xff\xfe bad\n", ["not UTF-8", ":2"]),
    "binary": (bytes(range(256)), ["binary"]),
    "equals-first": (b"= 5\n", ["does not begin with a tag", ":1"]),
    "empty": (b"", ["sets no tag"]),
    "comments-only": (b"# nothing\n// here\n", ["sets no tag"]),
}


@pytest.mark.parametrize("case", sorted(RES))
def test_bad_resource_files(tmp_path, capsys, case):
    data, words = RES[case]
    f = tmp_path / f"{case}.res"
    f.write_bytes(data)
    out = tmp_path / "out"
    _one_line_error(["run", f, "--out", out, "--quiet"], capsys, [f.name, *words])
    assert not out.exists()


def test_fifo_resource_file_does_not_hang(tmp_path):
    fifo = tmp_path / "pipe.res"
    os.mkfifo(fifo)
    p = subprocess.run(
        [sys.executable, "-m", "ilgm.cli", "run", str(fifo), "--out", str(tmp_path / "o")],
        capture_output=True,
        text=True,
        timeout=300,  # a hang is forever; a loaded machine can take a minute to start Python
    )
    assert p.returncode == 2 and "not a regular file" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1


EXTREME = {
    "trials 2**64": ["--trials", str(2**64)],
    "eta 1e300": ["--set", "eta=1e300"],
    "objectSize 1e300": ["--set", "objectSize=1e300"],
    "objectLocRAD 1e300": ["--set", "objectLocRAD=1e300"],
    "H 100x100": ["--set", "hand_locMER_code_len=100", "hand_locPAR_code_len=100"],
    "H 3000x3000": ["--set", "hand_locMER_code_len=3000", "hand_locPAR_code_len=3000"],
    "R 20x20x20": [
        "--set",
        "hand_rotBANK_code_len=20",
        "hand_rotPITCH_code_len=20",
        "hand_rotHEADING_code_len=20",
    ],
    "3000 tilts": ["--set", "objectTILT=" + " ".join(["45"] * 3000)],
    "palmThreshold 1e308": ["--set", "palmThreshold=1e308"],
}


@pytest.mark.parametrize("case", sorted(EXTREME))
def test_extreme_values_are_refused_before_anything_runs(tmp_path, capsys, case):
    out = tmp_path / "out"
    exp = "se3b" if "tilts" in case or case.startswith("R ") else "se1b"
    _one_line_error(["run", exp, "--out", out, "--quiet", *EXTREME[case]], capsys)
    assert not out.exists()


def test_sweep_grid_bound(tmp_path, capsys):
    from ilgm.sweep.cli import main as sweep_main

    out = tmp_path / "s"
    assert sweep_main(["se1a", "--seeds", "0-100000000", "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "more than 100000 seeds" in err and len(err.splitlines()) == 1
    assert not out.exists()


def _os_cases(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    cases = {"under a file": a_file / "run", "in /proc": Path("/proc/ilgm-test/run")}
    if os.geteuid() != 0:  # root writes into read-only folders
        ro = tmp_path / "ro"
        ro.mkdir()
        ro.chmod(0o500)
        cases["read-only"] = ro / "run"
    return cases


def test_os_errors_on_out_are_one_line(tmp_path, capsys):
    for name, out in _os_cases(tmp_path).items():
        err = _one_line_error(["run", "se2", "--trials", "5", "--out", out, "--quiet"], capsys)
        assert "choose another --out" in err or str(out.parent) in err, (name, err)
        assert not out.exists()


def test_test_refuses_an_unfinished_run(folders, capsys):
    """Defect 9: `ilgm test` on an unfinished run no longer uses its checkpoint silently."""
    _one_line_error(["test", folders[1], "--trials", "2"], capsys, ["not complete", "--weights"])
    assert (
        main(
            [
                "test",
                str(folders[1]),
                "--trials",
                "2",
                "--weights",
                "checkpoint.npz",
                "--name",
                "ckpt",
                "--quiet",
            ]
        )
        == 0
    )


def test_summary_into_a_closed_pipe(folders):
    """Defect 9: `ilgm summary RUN | head -1` ends quietly, not in BrokenPipeError."""
    p = subprocess.run(
        f"{sys.executable} -m ilgm.cli summary {folders[0]} | head -c 10",
        shell=True,
        capture_output=True,
        text=True,
    )
    assert "BrokenPipe" not in p.stderr and "Traceback" not in p.stderr, p.stderr


def test_motor_plan_copies_freezes_and_refuses():
    """Defect 9 and 7: MotorPlan keeps copies, refuses v=True and radii past its bound."""
    h = [0.0, 10.0, 300.0]
    r = np.array([-90.0, 0.0, 0.0])
    plan = MotorPlan(0.5, h, r)
    h[0] = float("nan")
    r[:] = np.nan
    assert plan.h == (0.0, 10.0, 300.0) and plan.r == (-90.0, 0.0, 0.0)
    assert all(type(x) is float for x in (*plan.h, *plan.r))
    with pytest.raises(ValueError, match="must be a number"):
        MotorPlan(True, (0.0, 0.0, 100.0))
    with pytest.raises(ValueError, match="radius"):
        MotorPlan(0.5, (0.0, 0.0, 1e300))
    with pytest.raises(AttributeError):
        plan.v = 0.1  # type: ignore[misc]


def test_load_config_takes_numpy_scalars():
    cfg = load_config("se1b", {"MAXBABBLE": np.int64(100), "Randomness": np.float32(0.5)})
    assert cfg.MAXBABBLE == 100 and type(cfg.MAXBABBLE) is int
    with pytest.raises(ValueError):
        load_config("se1b", {"Randomness": np.bool_(True)})


def test_foreign_part_is_not_read_as_failed_trials(folders, tmp_path):
    out = tmp_path / "run"
    shutil.copytree(folders[0], out)
    _foreign_part(out / "log" / "train-00000040-00000060.parquet")
    with pytest.raises(session.SessionError, match="not a trial log"):
        session.read_trial_log(out)


def test_battery_leaves_json_readable(folders):
    # The fixtures themselves were never touched by the battery.
    assert json.loads((folders[0] / "run.json").read_text())["status"] == "complete"
