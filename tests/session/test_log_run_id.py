"""Log parts and test logs carry the run id beside the config's digest (issue 25, class 2): a
part or a test log of another run with the very same config is refused by name, where the
digest alone could not tell them apart."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from session_helpers import se3_config

from ilgm import session
from ilgm.cli import main
from ilgm.session.log_files import log_parts
from ilgm.session.run_folder import SessionError, read_meta


@pytest.fixture(scope="module")
def twins(tmp_path_factory) -> Path:
    """Two runs of one config (the same digest, two run ids), stopped half way, then tested."""
    root = tmp_path_factory.mktemp("twins")
    for name in ("a", "b"):
        session.train(se3_config(60), root / name, progress=False, until=30)
        session.test(root / name, 3, weights="checkpoint.npz")
    return root


def test_every_part_and_test_log_names_its_run(twins: Path):
    from ilgm.session.log_files import run_id_of

    own = read_meta(twins / "a")["run_id"]
    parts = [p for _, _, p in log_parts(twins / "a")]
    tests = sorted((twins / "a" / "tests").glob("*.parquet"))
    assert parts and tests
    assert {run_id_of(p) for p in parts + tests} == {own}


def test_a_part_of_a_twin_run_is_refused_by_resume(twins: Path, tmp_path: Path, capsys):
    run = tmp_path / "a"
    shutil.copytree(twins / "a", run)
    (_, _, mine), (_, _, theirs) = next(iter(log_parts(run))), next(iter(log_parts(twins / "b")))
    shutil.copy(theirs, mine)
    assert main(["resume", str(run)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "a log part of another run" in err and mine.name in err


def test_a_test_log_of_a_twin_run_is_refused_on_reading(twins: Path, tmp_path: Path):
    run = tmp_path / "a"
    shutil.copytree(twins / "a", run)
    log = sorted((run / "tests").glob("*.parquet"))[0]
    shutil.copy(sorted((twins / "b" / "tests").glob("*.parquet"))[0], log)
    with pytest.raises(SessionError, match="a test log of another run"):
        session.read_test_log(run, log.stem)
    session.read_test_log(twins / "a", log.stem)  # its own reads
