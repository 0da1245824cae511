"""Start-up: `ilgm --help` and every subcommand's --help answer fast, because the parser
imports none of numpy, numba, scipy, matplotlib; `ilgm list` and `ilgm config show`; the
compile announced before it starts."""

from __future__ import annotations

import io
import subprocess
import sys
import time

import pytest

from ilgm import warmup
from ilgm.cli import build_parser, main

COMMANDS = [
    "run", "resume", "test", "list", "summary", "diagnose", "show", "config", "reproduce", "demo",
    "sweep", "ablate", "ceiling", "bench", "physics", "view", "baselines", "provenance",
]  # fmt: skip
# docs/benchmarks.md states the measured figure (about 0.3 s); the margin is for a loaded CI
# machine.
LIMIT_S = 1.5


def _wall(args: list[str]) -> float:
    t0 = time.perf_counter()
    subprocess.run([sys.executable, "-m", "ilgm.cli", *args], check=True, capture_output=True)
    return time.perf_counter() - t0


def test_parser_imports_nothing_heavy():
    code = (
        "import sys, ilgm.cli; ilgm.cli.build_parser();"
        "print(' '.join(m for m in ('numpy', 'numba', 'scipy', 'matplotlib', 'pyarrow', 'plotly',"
        " 'gymnasium', 'torch', 'stable_baselines3', 'cma')"
        " if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], check=True, capture_output=True, text=True)
    assert out.stdout.strip() == ""


def test_help_is_fast():
    _wall(["--help"])  # the first start reads the files from disk
    best = min(_wall(["--help"]) for _ in range(3))
    assert best < LIMIT_S, f"ilgm --help took {best:.2f} s"


@pytest.mark.parametrize("command", COMMANDS)
def test_every_help_is_fast(command):
    assert _wall([command, "--help"]) < LIMIT_S


def test_every_command_is_registered():
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    assert set(COMMANDS) == set(sub.choices)


def test_list_shows_files_and_paths(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "se1a.res:" in out and "resources" in out and "ilgm config show" in out


def test_config_show_prints_the_shipped_file(capsys, tmp_path):
    from ilgm.config import load_config, shipped_path

    assert main(["config", "show", "se1a"]) == 0
    text = capsys.readouterr().out
    assert shipped_path("se1a").read_text(encoding="utf-8") in text
    copy = tmp_path / "my.res"
    copy.write_text(text, encoding="utf-8")
    assert load_config(copy) == load_config("se1a")  # a copy runs as the original
    assert main(["config", "show", "se2b"]) == 0
    assert "--set table=above" in capsys.readouterr().out
    assert main(["config", "show", "nope"]) == 2
    assert "no shipped file 'nope'" in capsys.readouterr().err


def test_compile_is_announced_when_the_cache_is_cold(monkeypatch):
    monkeypatch.setattr(warmup, "_WARMED", False)
    monkeypatch.setattr(warmup, "kernels_cached", lambda: False)
    monkeypatch.setattr(warmup, "_warm_trials", lambda: time.sleep(0.05))
    stream = io.StringIO()
    seconds = warmup.compile_kernels(stream=stream)
    text = stream.getvalue()
    assert text.startswith("compiling the kernels once")
    assert "not counted as training time" in text and seconds >= 0.05


def test_compile_is_quiet_when_cached(monkeypatch):
    monkeypatch.setattr(warmup, "_WARMED", False)
    monkeypatch.setattr(warmup, "kernels_cached", lambda: True)
    monkeypatch.setattr(warmup, "_warm_trials", lambda: None)
    stream = io.StringIO()
    warmup.compile_kernels(stream=stream)
    assert stream.getvalue() == ""


def test_cached_after_a_warm_up():
    warmup.compile_kernels(quiet=True)
    assert warmup.kernels_cached()


def test_show_views_match_the_renderer():
    from ilgm.viz.show import VIEWS

    assert set(VIEWS) == {"front", "side", "top", "grip"}  # the CLI's list (no import there)
