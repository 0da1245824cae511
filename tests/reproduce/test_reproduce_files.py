"""The tiny-budget reproduction writes every file, and measurements.json has the schema."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest

from ilgm.reproduce import EXPERIMENTS, RECORD_KEYS
from ilgm.reproduce.pipeline import TOOL


def test_writes_the_files(tiny_reproduction: Path):
    out = tiny_reproduction
    for name in ("report.html", "measurements.json", "run.json"):
        assert (out / name).is_file(), name
    pngs = sorted((out / "figures").glob("*.png"))
    assert len(pngs) >= 15
    assert not [p.name for p in pngs if p.name.endswith("_failed.png")], "a figure failed"
    for p in pngs:
        assert p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n", p
    assert not list(out.rglob("*.tmp*")), "temporary files left behind"
    runs = sorted(p.name for p in (out / "runs").iterdir())
    assert runs == sorted(
        f"{k}-seed0"
        for k in (
            "se1a_front",
            "se1a_left",
            "se1b_sphere",
            "se1b_cube",
            "se1b_cylinder",
            "se2a",
            "se2b",
            "se3a",
            "se3b",
            "se4",
        )
    )
    for r in runs:
        assert (out / "runs" / r / "weights.npz").is_file()
        assert list((out / "runs" / r / "tests").glob("*.parquet"))


def test_report_references_existing_figures(tiny_reproduction: Path):
    html = (tiny_reproduction / "report.html").read_text(encoding="utf-8")
    srcs = re.findall(r"<img src='([^']+)'", html)
    assert len(srcs) >= 15
    for s in srcs:
        assert not s.startswith(("/", "http")), s  # relative, so the folder opens from disk
        assert (tiny_reproduction / s).is_file(), s
    for section in ("Claims: paper versus this run", "Where we differ and why", "Contents"):
        assert section in html
    assert "<q>Fig. 3a, b (SE1a)" in html  # the paper's captions are quoted


def test_measurements_schema(tiny_reproduction: Path):
    records = json.loads((tiny_reproduction / "measurements.json").read_text(encoding="utf-8"))
    assert isinstance(records, list) and records
    ids = [r["id"] for r in records]
    assert len(ids) == len(set(ids))
    for r in records:
        assert set(RECORD_KEYS) <= set(r), set(RECORD_KEYS) - set(r)
        for k in ("id", "experiment", "claim", "paper", "unit", "rule"):
            assert isinstance(r[k], str) and r[k], (r["id"], k)
        assert r["holds"] is None or isinstance(r["holds"], bool)
        assert r["measured"] is None or isinstance(r["measured"], int | float)
        assert isinstance(r["seeds"], list) and r["seeds"] == [0]
        if r["ci95"] is not None:  # one seed: an interval only with trials beneath the value
            lo, hi = r["ci95"]
            assert lo <= r["measured"] <= hi, r["id"]
            assert (
                "Wilson" in r["ci_method"]
                or "Newcombe" in r["ci_method"]
                or ("bootstrap" in r["ci_method"] and "seeds" not in r["ci_method"])
            ), r["id"]
        assert isinstance(r["details"], dict)
        if r["holds"] is None and r["measured"] is not None:
            assert r["rule"].startswith("Reported only") or r["note"]
    experiments = {r["experiment"] for r in records}
    assert {"SE1a", "SE1b", "SE2a", "SE2b", "SE3a", "SE3b", "SE4", "SE3a/SE3b"} <= experiments
    # Every claim of every experiment has its record.
    want = {c.id for e in EXPERIMENTS.values() for c in e.claims}
    assert want <= set(ids)


def test_run_json(tiny_reproduction: Path):
    meta = json.loads((tiny_reproduction / "run.json").read_text(encoding="utf-8"))
    assert meta["tool"] == TOOL and meta["status"] == "complete"
    assert meta["command"].startswith("ilgm reproduce")
    assert meta["seeds"] == [0]
    assert meta["budget"]["name"] == "tiny"
    assert meta["machine"]["cpu_count"] >= 1 and meta["machine"]["platform"]
    assert meta["versions"]["numpy"]
    assert meta["wall_s"] > 0
    assert all(o["ok"] for o in meta["outcomes"])
    assert {r["folder"] for r in meta["runs"]} == {o["folder"] for o in meta["outcomes"]}


def test_refuses_a_folder_it_did_not_write(tmp_path: Path, capsys):
    from ilgm.cli import main

    (tmp_path / "precious.txt").write_text("keep me")
    assert main(["reproduce", "--tiny", "--out", str(tmp_path), "--only", "se1a"]) == 2
    assert "was not written by" in capsys.readouterr().err
    assert (tmp_path / "precious.txt").read_text() == "keep me"


@pytest.mark.parametrize("bad", ["se5", "se1a,nope"])
def test_unknown_experiment(tmp_path: Path, capsys, bad: str):
    from ilgm.cli import main

    assert main(["reproduce", "--tiny", "--out", str(tmp_path / "o"), "--only", bad]) == 2
    assert "unknown experiment" in capsys.readouterr().err


def test_seeds_give_means_and_intervals(tmp_path: Path):
    from ilgm.reproduce import TINY, reproduce

    res = reproduce(tmp_path / "o", budget=TINY, seeds=2, only="se1a", jobs=2, log=lambda s: None)
    assert sorted(o.spec.folder for o in res.outcomes) == [
        "se1a_front-seed0",
        "se1a_front-seed1",
        "se1a_left-seed0",
        "se1a_left-seed1",
    ]
    rec = {r["id"]: r for r in res.records}["se1a.front.below"]
    assert rec["seeds"] == [0, 1] and len(rec["per_seed"]) == 2
    lo, hi = rec["ci95"]
    assert lo <= rec["measured"] <= hi
    assert rec["measured"] == pytest.approx(sum(rec["per_seed"]) / 2)
    assert "bootstrap over 2 seeds" in rec["ci_method"]
    assert rec["holds"] is None and "at least 5 seeds" in rec["note"]  # a mass: 5 to judge
    success = {r["id"]: r for r in res.records}["se1a.front.success"]
    assert "widened to the bootstrap over seeds" in success["ci_method"]
    # SE3's comparison is not recorded when neither SE3 run was asked for.
    assert not any(r["id"].startswith("se3") for r in res.records)


@pytest.mark.slow
def test_report_only_rebuilds(tiny_reproduction: Path, tmp_path: Path):
    import shutil

    from ilgm.reproduce.pipeline import rebuild

    copy = tmp_path / "copy"
    shutil.copytree(tiny_reproduction, copy)
    before = json.loads((copy / "measurements.json").read_text(encoding="utf-8"))
    res = rebuild(copy, log=lambda s: None)
    after = json.loads((copy / "measurements.json").read_text(encoding="utf-8"))
    assert before == after  # the same runs measure the same
    assert res.report.is_file() and len(res.figures) >= 15


def test_profile_and_switches_reach_every_run(tmp_path: Path):
    from ilgm import session
    from ilgm.reproduce import TINY, reproduce

    over = {"profile": "original", "hpLearning": "paper"}
    res = reproduce(tmp_path / "o", budget=TINY, only="se1a", jobs=1, overrides=over, log=print)
    meta = json.loads((tmp_path / "o" / "run.json").read_text(encoding="utf-8"))
    assert meta["overrides"] == over
    for o in res.outcomes:
        cfg = session.load_run(o.run_dir).config
        assert cfg.profile == "original" and cfg.switches_off_profile() == {"hpLearning": "spread"}
    from ilgm.config import ConfigError

    with pytest.raises(ConfigError, match="viaMiss"):
        reproduce(tmp_path / "bad", budget=TINY, only="se1a", overrides={"viaMiss": "x"})
    assert not (tmp_path / "bad").exists()


def test_a_reproduction_records_which_code_made_it(tiny_reproduction: Path):
    """Issue 24: run.json names the commit, and provenance.json every result file, all current."""
    from ilgm import provenance

    meta = json.loads((tiny_reproduction / "run.json").read_text(encoding="utf-8"))
    assert meta["source_sha256"] == provenance.source_digest()
    assert "commit" in meta
    statuses = provenance.check([tiny_reproduction])
    names = {s.path.relative_to(tiny_reproduction).as_posix() for s in statuses}
    assert {"report.html", "measurements.json", "run.json"} <= names
    assert any(n.startswith("figures/") for n in names)
    assert not any(n.startswith("runs/") for n in names)  # working state, not a result
    assert all(s.state == "current" for s in statuses), [s for s in statuses if not s.ok]


@pytest.mark.slow
def test_a_rebuild_records_only_what_it_wrote(tiny_reproduction: Path, tmp_path: Path):
    """A table copied into a reproduction (an ablation) is not recorded as made by this code."""
    import shutil

    from ilgm import provenance
    from ilgm.reproduce.pipeline import rebuild

    copy = tmp_path / "copy"
    shutil.copytree(tiny_reproduction, copy)
    (copy / "ablation").mkdir()
    (copy / "ablation" / "from-paper.json").write_text("{}")
    rebuild(copy, log=lambda s: None)
    states = {s.path.relative_to(copy).as_posix(): s.state for s in provenance.check([copy])}
    assert states["ablation/from-paper.json"] == "unrecorded"
    assert states["report.html"] == states["measurements.json"] == "current"
