"""Values out of range stopped where they enter (issue 25, class 1): object locations within
the arm's reach and a margin, seeds within the generator's range, counts and jobs >= 1,
durations > 0; from the command line (one argparse line naming the option and the limit)
and from the Python API (an error naming the argument), before any run is loaded or any
trial made. None of these needs a trained run: each must stop at the value itself."""

from __future__ import annotations

import time

import pytest

from ilgm import bounds
from ilgm.cli import build_parser

BIG = str(2**64 - 1)


def _argparse_error(argv, capsys) -> str:
    with pytest.raises(SystemExit) as e:
        build_parser().parse_args(argv)
    assert e.value.code == 2
    err = capsys.readouterr().err.strip()
    assert "Traceback" not in err
    # the error's line comes first, the usage after it (issue 30: the error before the usage)
    return err.splitlines()[0]


@pytest.mark.parametrize(
    ("argv", "words"),
    [
        (["test", "R", "--object-at=1e308,0,0"], ["--object-at", "10000", "reach", "1858"]),
        (["test", "R", "--object-at=1e7,0,0"], ["--object-at", "1e+07", "10000"]),
        (["test", "R", "--object-at=-600,-900,12000"], ["--object-at", "10000"]),
        (["ceiling", "se1a", "--seed", "-1"], ["--seed", "2**63 - 1"]),
        (["ceiling", "se1a", "--seed", BIG], ["--seed", BIG, str(bounds.SEED_MAX)]),
        (["run", "se1a", "--seed", BIG], ["--seed", str(bounds.SEED_MAX)]),
        (["test", "R", "--seed", "-1"], ["--seed", "2**63 - 1"]),
        (["baselines", "se1b", "--seed-start", "-1"], ["--seed-start", "2**63 - 1"]),
        (["bench", "--trials", "0"], ["--trials", "at least 1"]),
        (["show", "R", "--duration", "-1"], ["--duration", "positive"]),
        (["show", "R", "--trial", "-3"], ["--trial", "negative"]),
        (["ablate", "--jobs", "0"], ["--jobs", "at least 1"]),
        (["ablate", "--jobs", "-4"], ["--jobs", "at least 1"]),
        (["ablate", "--seeds", "0"], ["--seeds", "at least 1"]),
        (["ceiling", "se1a", "--plans", "0"], ["--plans", "at least 1"]),
        (["reproduce", "--physics", "0"], ["--physics", "at least 1"]),
        (["view", "R", "--trial", "-1"], ["--trial", "negative"]),
    ],
)
def test_cli_refuses_at_the_option(argv, words, capsys):
    line = _argparse_error(argv, capsys)
    assert line.startswith(f"ilgm {argv[0]}: error: argument "), line
    for w in words:
        assert w in line, (w, line)


def test_constants_are_the_bodys():
    from ilgm.body.arm_hand import HAND_MODELS, SHOULDER, arm_reach_length
    from ilgm.config.schema import MAX_LENGTH, REACH_TARGETS, TAGS

    reach = max(arm_reach_length(c, h) for c in REACH_TARGETS for h in HAND_MODELS)
    assert reach <= bounds.ARM_REACH < reach + 1
    assert tuple(SHOULDER) == bounds.SHOULDER
    assert MAX_LENGTH == bounds.MAX_LENGTH
    assert TAGS["seed"].hi == bounds.SEED_MAX


@pytest.mark.parametrize("center", [(1e308, 0, 0), (1e7, 0, 0), (0, -1e8, 0), (0, 0, 9300)])
def test_objects_refuse_a_centre_out_of_reach(center):
    from ilgm.world import Cube, Cylinder, Sphere

    for make in (lambda c: Sphere(132.0, c), lambda c: Cube(66.0, c), lambda c: Cylinder(center=c)):
        t0 = time.perf_counter()
        with pytest.raises(ValueError, match=r"centre .* units from the shoulder, beyond .*10000"):
            make(center)
        assert time.perf_counter() - t0 < 0.5


def test_objects_refuse_a_size_past_the_bound():
    from ilgm.world import Sphere

    with pytest.raises(ValueError, match="circumradius = 1e\\+07 is above its bound 10000"):
        Sphere(1e7, (0.0, -350.0, 450.0))
    Sphere(132.0, (0.0, -350.0, 450.0))  # the demo's: still fine


def test_run_trial_far_object_one_error_no_cost():
    """run_trial's scene cannot hold an object past the bound: the error comes at the
    Scene's object, before any trial (1e7 cost 2.9 s and 0.58 GB, 1e308 OverflowError)."""
    from ilgm.world import Scene, Sphere

    with pytest.raises(ValueError, match="Sphere: centre"):
        Scene(Sphere(132.0, (1e308, 0.0, 0.0)))


@pytest.mark.parametrize(
    ("kwargs", "words"),
    [
        ({"object_at": [(0, -350, 450), (1e308, 0, 0)]}, ["object_at[1]", "10000"]),
        ({"object_at": [(1e7, 0, 0)]}, ["object_at[0]", "reach"]),
        ({"seed": -1}, ["seed", "2**63 - 1"]),
        ({"seed": 2**64 - 1}, ["seed", str(bounds.SEED_MAX)]),
        ({"n": 0}, ["n (test trials)", "at least 1"]),
    ],
)
def test_session_test_names_the_argument(tmp_path, kwargs, words):
    """Checked before the run folder is read: a folder that is no run does not mask it."""
    from ilgm import session

    with pytest.raises(session.SessionError) as e:
        session.test(tmp_path, **kwargs)
    for w in words:
        assert w in str(e.value), (w, str(e.value))


def test_config_seed_above_the_limit_says_the_limit():
    from ilgm import session
    from ilgm.config import ConfigError

    with pytest.raises(ConfigError, match=f"above its bound {bounds.SEED_MAX}"):
        session.resolve_config("se1a", seed=2**64 - 1)
    assert session.resolve_config("se1a", seed=bounds.SEED_MAX).seed == bounds.SEED_MAX


def test_api_counts_and_seeds(tmp_path):
    from ilgm.bench import bench_scene
    from ilgm.reproduce import ReproduceError, reproduce
    from ilgm.reproduce.ablation import ablate
    from ilgm.reproduce.ceiling import ceiling
    from ilgm.sweep.grid import SweepError, parse_seeds
    from ilgm.viz.show import write_animation

    with pytest.raises(ValueError, match="seed"):
        ceiling("se1a", plans=5, seed=-1)
    with pytest.raises(ValueError, match="jobs must be at least 1, got 0"):
        ablate(tmp_path / "abl", jobs=0)
    with pytest.raises(ValueError, match="jobs must be at least 1, got -4"):
        ablate(tmp_path / "abl", jobs=-4)
    assert not (tmp_path / "abl").exists()  # refused before anything was written
    with pytest.raises(ReproduceError, match="--jobs must be at least 1, got 0"):
        reproduce(tmp_path / "rep", jobs=0)
    assert not (tmp_path / "rep").exists()
    with pytest.raises(ValueError, match="trials must be at least 1, got 0"):
        bench_scene("se1a", 0)
    with pytest.raises(SweepError, match=str(bounds.SEED_MAX)):
        parse_seeds(BIG)
    for bad in ({"duration": -1.0}, {"duration": 1e12}, {"fps": 0}, {"fps": 10**9}):
        with pytest.raises(ValueError, match="duration|fps"):
            write_animation(None, tmp_path / "a.gif", **bad)
