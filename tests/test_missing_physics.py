"""Issue 30, friction 1: a profile, a --set or a run folder that needs MuJoCo without it
installed is one line naming the extra, before any trial runs, in every command and from
Python (MuJoCo's absence simulated: ``sys.modules["mujoco"] = None`` makes ``import mujoco``
fail and ``find_spec`` find nothing)."""

from __future__ import annotations

import sys

import pytest

from ilgm import session
from ilgm.cli import main
from ilgm.config import ConfigError, load_config
from ilgm.config.errors import MissingExtra
from ilgm.config.extras import mujoco_installed, physics_asked


@pytest.fixture
def no_mujoco(monkeypatch):
    for name in [m for m in sys.modules if m == "mujoco" or m.startswith("mujoco.")]:
        monkeypatch.delitem(sys.modules, name)
    monkeypatch.setitem(sys.modules, "mujoco", None)
    assert not mujoco_installed()


def _one_line(err: str) -> str:
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1, err
    line = lines[0]
    assert "MuJoCo" in line and "pip install" in line and "[physics]" in line, line
    assert "Traceback" not in err
    return line


@pytest.mark.parametrize(
    "argv",
    [
        ["run", "se1b", "--profile", "mujoco", "--trials", "10"],
        ["run", "se1b", "--set", "successModel=physics", "--trials", "10"],
        ["reproduce", "--quick", "--only", "se1a", "--profile", "mujoco"],
        ["sweep", "se1a", "--seeds", "0-1", "--set", "profile=paper,mujoco", "--trials", "5"],
        ["ceiling", "se4", "--profile", "mujoco", "--plans", "5"],
        ["baselines", "se1b", "--profile", "mujoco", "--trials", "5"],
        ["physics", "no-such-run"],
        ["show", "no-such-run", "--mujoco"],
    ],
)
def test_cli_says_what_to_install_before_any_work(argv, no_mujoco, tmp_path, capsys):
    if argv[0] in ("run", "reproduce", "sweep", "baselines"):
        argv = [*argv, "--out", str(tmp_path / "out")]
    rc = main(argv)
    cap = capsys.readouterr()
    assert rc == 2, cap
    line = _one_line(cap.err)
    assert line.startswith(f"ilgm {argv[0]}: error: "), line
    assert not (tmp_path / "out").exists()  # nothing written, no trial run
    assert "compiling" not in cap.out + cap.err


def test_run_folder_commands(no_mujoco, tmp_path, capsys):
    # resume, test, show on a folder whose config is the mujoco profile's
    folder = tmp_path / "run"
    folder.mkdir()
    (folder / "config.toml").write_text(load_config("se1a", {"profile": "mujoco"}).dumps_toml())
    for cmd in ("resume", "test", "show"):
        assert main([cmd, str(folder)]) == 2
        line = _one_line(capsys.readouterr().err)
        assert line.startswith(f"ilgm {cmd}: error: {folder}"), line


def test_python_session_and_gym(no_mujoco, tmp_path):
    out = tmp_path / "se1b"
    with pytest.raises(MissingExtra, match=r"pip install 'ilgm\[physics\]'") as e:
        session.train("se1b", out, overrides={"profile": "mujoco"}, trials=5, progress=False)
    assert isinstance(e.value, ConfigError) and "\n" not in str(e.value)
    assert not out.exists()
    from ilgm.gym.env import GraspEnv

    with pytest.raises(MissingExtra):
        GraspEnv("se1b", overrides={"profile": "mujoco"})


def test_the_criterion_needs_nothing(no_mujoco, tmp_path):
    # the default profile, and mujoco's switch set back, train without MuJoCo
    assert physics_asked("mujoco", ["successModel=criterion"]) is None
    assert physics_asked(None, {"successModel": "physics"}) == "--set successModel=physics"
    s = session.train("se1a", tmp_path / "a", trials=3, progress=False)
    assert s.complete
