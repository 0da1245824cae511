"""The run folder: its files, the loop's structure as logged (D8), validation before anything
is written, refusing to overwrite, testing mode."""

from __future__ import annotations

import json

import numpy as np
import pytest
from session_helpers import N_SE3, SE3_SMALL, assert_same_weights, se3_config, weights_of

from ilgm import session
from ilgm.config import ConfigError, SimulationConfig, load_config
from ilgm.session import LOG_SCHEMA, SessionError


def test_run_folder_contents(se3_straight):
    out = se3_straight
    names = {p.relative_to(out).as_posix() for p in out.rglob("*")}
    assert {"run.json", "config.toml", "checkpoint.npz", "weights.npz", "log", "weights"} <= names
    assert {f"weights/trial-{n:08d}.npz" for n in (30, 60, 90)} <= names
    # One log part per checkpoint interval (every 17 trials, and the end).
    parts = sorted(n for n in names if n.startswith("log/"))
    assert parts[0] == "log/train-00000000-00000017.parquet"
    assert parts[-1] == "log/train-00000085-00000090.parquet"
    assert len(parts) == 6

    cfg = SimulationConfig.from_toml(out / "config.toml")
    assert cfg == se3_config()
    meta = json.loads((out / "run.json").read_text())
    assert meta["seed"] == 11 and meta["status"] == "complete"
    assert meta["trials_done"] == N_SE3 and meta["total"] == N_SE3
    assert meta["conditions"] == ["tilt=0", "tilt=45", "tilt=90"]

    run = session.load_run(out)
    assert run.complete and run.weights_path == out / "weights.npz"
    assert_same_weights(run.learner.get_state(), weights_of(out))

    log = run.log
    assert log.schema.equals(LOG_SCHEMA)
    assert log.column("trial").to_pylist() == list(range(N_SE3))
    assert set(log.column("phase").to_pylist()) == {"train"}


def test_log_follows_the_loop(se3_straight):
    """MAXREACH 2 x MAXROTATE 5: a condition for 10 trials, a reach (one v*, h*) for 5, a new
    r* each trial; conditions drawn at random."""
    rows = session.read_trial_log(se3_straight).to_pylist()
    for i, r in enumerate(rows):
        assert (r["visit"], r["reach"], r["attempt"]) == (i // 10, (i // 5) % 2, i % 5)
        assert r["condition"] == f"tilt={r['tilt']:g}"
        first = rows[i - r["attempt"]]
        assert (r["v_index"], r["h_index"], r["condition"]) == (
            first["v_index"],
            first["h_index"],
            first["condition"],
        )
        assert r["r_index"] is not None
        assert (r["E_min"] is None) == (r["n_contacts"] < 2)
        assert r["success"] == (r["rs"] > 0)
        assert r["n_contacts"] == len([s for s in r["contact_segments"].split(";") if s])
    visits = [rows[i]["condition_index"] for i in range(0, N_SE3, 10)]
    assert len(set(visits)) > 1  # not stuck on one condition


def test_streams_are_spawned_children():
    g = session.make_streams(7, ("learner", "conditions", "test"))
    kids = np.random.SeedSequence(7).spawn(3)
    for name, kid in zip(("learner", "conditions", "test"), kids, strict=True):
        assert g[name].random() == np.random.Generator(np.random.PCG64(kid)).random()


BAD_RES = {
    "misspelt tag": "MAXBABBEL 100\n",
    "missing value": "MAXBABBLE\n",
    "negative layer size": "hand_locMER_code_len -3\n",
    "Randomness 1.5": "Randomness 1.5\n",
}


@pytest.mark.parametrize("case", sorted(BAD_RES))
def test_bad_resource_file_leaves_no_folder(tmp_path, case, capsys):
    from ilgm.cli import main

    base = load_config("se2").dumps_res()
    res = tmp_path / "bad.res"
    res.write_text(base + BAD_RES[case])
    out = tmp_path / "runs" / "bad"
    with pytest.raises(ConfigError):
        session.train(res, out, progress=False)
    assert not (tmp_path / "runs").exists()
    assert main(["run", str(res), "--out", str(out), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "bad.res:" in err and "Traceback" not in err
    assert not (tmp_path / "runs").exists()


def test_bad_overrides_leave_no_folder(tmp_path):
    out = tmp_path / "x"
    with pytest.raises(ConfigError, match="trials"):
        session.train("se2", out, trials=0, progress=False)
    with pytest.raises(ConfigError, match="Randomness"):
        session.train("se2", out, overrides={"Randomness": "2"}, progress=False)
    with pytest.raises(ConfigError):
        session.train("no_such_experiment", out, progress=False)
    assert not out.exists()


def test_failed_setup_removes_what_it_created(tmp_path, monkeypatch):
    import ilgm.session.training as training  # where train looks save_checkpoint up

    def broken(*a, **k):
        raise OSError("disk full")

    monkeypatch.setattr(training, "save_checkpoint", broken)
    out = tmp_path / "deep" / "run"
    # An OS error writing the folder is a one-line SessionError naming it (issue 10).
    with pytest.raises(SessionError, match="cannot write the run folder .disk full"):
        session.train("se2", out, trials=5, progress=False)
    assert not (tmp_path / "deep").exists()
    empty = tmp_path / "empty"
    empty.mkdir()
    with pytest.raises(SessionError, match="disk full"):
        session.train("se2", empty, trials=5, progress=False)
    assert empty.is_dir() and not any(empty.iterdir())


def test_refuses_to_overwrite(tmp_path):
    out = tmp_path / "run"
    session.train("se2", out, trials=5, progress=False)
    with pytest.raises(SessionError, match="resume"):
        session.train("se2", out, trials=5, progress=False)
    s = session.train("se2", out, trials=7, progress=False, force=True)
    assert s.trials_done == 7 and session.read_trial_log(out).num_rows == 7
    other = tmp_path / "notes"
    other.mkdir()
    (other / "mine.txt").write_text("keep me")
    with pytest.raises(SessionError, match="not a run folder"):
        session.train("se2", other, trials=5, progress=False, force=True)
    assert (other / "mine.txt").read_text() == "keep me"


def test_testing_mode_logs_phase_test_and_keeps_weights(se3_straight):
    before = (se3_straight / "weights.npz").read_bytes()
    run = session.load_run(se3_straight)
    w0 = run.learner.get_state()
    t = session.test(se3_straight, 12, name="t12")
    assert t.trials == 12 and t.complete
    log = session.read_test_log(se3_straight, "t12")
    assert log.schema.equals(LOG_SCHEMA)
    rows = log.to_pylist()
    assert {r["phase"] for r in rows} == {"test"}
    assert [r["condition"] for r in rows[:3]] == ["tilt=0", "tilt=45", "tilt=90"]  # cycled
    assert not any(r["h_explored"] or r["r_explored"] or r["v_explored"] for r in rows)
    assert (se3_straight / "weights.npz").read_bytes() == before
    assert_same_weights(session.load_run(se3_straight).learner.get_state(), w0)
    meta = json.loads((se3_straight / "tests" / "t12.json").read_text())
    assert meta["trials"] == 12 and meta["weights"] == "weights.npz"
    # The same seed repeats the test; a condition can be chosen by label.
    session.test(se3_straight, 12, name="t12b")
    assert session.read_test_log(se3_straight, "t12b").equals(log)
    v = session.test(se3_straight, 4, "tilt=90", name="vertical")
    assert set(session.read_test_log(se3_straight, "vertical").column("tilt").to_pylist()) == {90.0}
    assert v.per_condition.keys() == {"tilt=90"}
    with pytest.raises(SessionError, match="no condition"):
        session.test(se3_straight, 4, "tilt=30")


def test_unfinished_run_loads_its_checkpoint(tmp_path):
    out = tmp_path / "half"
    cfg = load_config("se3b", {**SE3_SMALL, "MAXBABBLE": 40, "seed": 1})
    session.train(cfg, out, progress=False, until=20)
    run = session.load_run(out)
    assert not run.complete and run.trials_done == 20
    assert run.weights_path.name == "checkpoint.npz"
    info = session.summarize(out)
    assert info.status == "stopped" and info.trials_done == 20
    assert sum(b - a for a, b, _ in info.blocks) == 20


def test_not_a_run_folder(tmp_path):
    with pytest.raises(SessionError, match="no such run folder"):
        session.resume(tmp_path / "nothing")
    with pytest.raises(SessionError, match="not a complete run folder"):
        session.load_run(tmp_path)
