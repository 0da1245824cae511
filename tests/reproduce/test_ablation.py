"""`ilgm ablate` at a tiny budget: the variants, the table's columns, the files."""

from __future__ import annotations

import json

import pytest

from ilgm.cli import main
from ilgm.reproduce.ablation import KEY_CLAIMS, variants


def test_variants_turn_one_switch_each_to_the_other_profile():
    from ilgm.config.profiles import SWITCHES

    v = variants("original")
    assert v[0] == ("original", {"profile": "original"})
    differing = [s for s in SWITCHES if s.paper != s.original]
    assert len(v) == 1 + len(differing)
    for (label, overrides), s in zip(v[1:], differing, strict=True):
        assert label == f"{s.name}={s.paper}" and overrides == {
            "profile": "original",
            s.name: str(s.paper),
        }
    assert [label for label, _ in variants("paper", ["rewardForm"])] == [
        "paper",
        "rewardForm=linear",
    ]
    with pytest.raises(ValueError, match="unknown switch"):
        variants("original", ["noSuchSwitch"])


def test_ablate_tiny_writes_table_json_and_figure(tmp_path):
    out = tmp_path / "abl"
    rc = main(["ablate", "--tiny", "--seeds", "1", "--only", "se2a", "--switches", "rewardForm",
               "--out", str(out), "--jobs", "1"])  # fmt: skip
    assert rc == 0
    result = json.loads((out / "ablation.json").read_text())
    assert list(result["variants"]) == ["original", "rewardForm=exp"]
    assert result["claims"] == list(KEY_CLAIMS["se2a"])
    for rows in result["variants"].values():
        assert set(rows) == set(KEY_CLAIMS["se2a"])
        assert {"measured", "ci95", "holds", "paper"} <= set(next(iter(rows.values())))
    md = (out / "ablation.md").read_text()
    assert "| variant | se2a.success |" in md and "| rewardForm=exp |" in md
    assert (out / "ablation.png").stat().st_size > 1000
    assert (out / "rewardForm-exp" / "measurements.json").exists()
    from ilgm import provenance  # issue 24: the table and each variant name their code

    states = {s.path.relative_to(out).as_posix(): s.state for s in provenance.check([out])}
    assert states["ablation.json"] == states["ablation.md"] == "current"
    assert states["rewardForm-exp/measurements.json"] == "current"

    # The reproduction report shows an ablation copied into its folder (--report-only too).
    import shutil

    rep = out / "original"  # the base variant's reproduction folder
    (rep / "ablation").mkdir()
    shutil.copy(out / "ablation.json", rep / "ablation" / "from-original.json")
    shutil.copy(out / "ablation.png", rep / "ablation" / "from-original.png")
    assert main(["reproduce", "--report-only", "--out", str(rep)]) == 0
    html = (rep / "report.html").read_text()
    assert "id='ablation'" in html and "rewardForm=exp" in html
    assert "ablation/from-original.png" in html


def test_ablate_bad_input_is_a_clear_error(tmp_path, capsys):
    assert main(["ablate", "--tiny", "--only", "se9", "--out", str(tmp_path / "x")]) == 2
    assert "--only" in capsys.readouterr().err


def test_ablate_resume_reads_complete_variants_of_the_same_code(tmp_path, monkeypatch, capsys):
    out = tmp_path / "abl"
    argv = ["ablate", "--tiny", "--seeds", "1", "--only", "se2a", "--switches", "rewardForm",
            "--out", str(out), "--jobs", "1"]  # fmt: skip
    assert main(argv) == 0
    first = json.loads((out / "ablation.json").read_text())
    stamp = (out / "rewardForm-exp" / "run.json").stat().st_mtime_ns
    capsys.readouterr()
    assert main([*argv, "--resume"]) == 0
    log = capsys.readouterr().out
    assert log.count("(complete, same code and settings)") == 2
    assert (out / "rewardForm-exp" / "run.json").stat().st_mtime_ns == stamp  # not run again
    assert json.loads((out / "ablation.json").read_text())["variants"] == first["variants"]

    # Other code (another source digest), or other settings: run again.
    import ilgm.reproduce.pipeline as pipeline

    monkeypatch.setattr(pipeline, "source_digest", lambda: "other code")
    assert main([*argv, "--resume"]) == 0
    assert "same code" not in capsys.readouterr().out
    assert (out / "rewardForm-exp" / "run.json").stat().st_mtime_ns != stamp
    assert main([*argv[:3], "2", *argv[4:], "--resume"]) == 0  # --seeds 2
    assert "same code" not in capsys.readouterr().out


def test_from_mujoco_each_switch_goes_back_to_the_paper_and_the_learner_all_at_once(monkeypatch):
    import ilgm.config.profiles as profiles

    apart = {"successModel": "physics", "testChoice": "argmax", "rewardAggregate": "mean"}
    monkeypatch.setattr(profiles, "MUJOCO_SWITCHES", apart)
    v = dict(variants("mujoco"))
    assert v["mujoco"] == {"profile": "mujoco"}
    assert v["testChoice=sample"] == {"profile": "mujoco", "testChoice": "sample"}
    assert v["rewardAggregate=sum"] == {"profile": "mujoco", "rewardAggregate": "sum"}
    assert v["successModel=criterion"] == {"profile": "mujoco", "successModel": "criterion"}
    # Appendix 3's learner: every learner switch the profile sets apart, back at the paper's
    assert v["Appendix 3's learner"] == {
        "profile": "mujoco",
        "testChoice": "sample",
        "rewardAggregate": "sum",
    }
    assert len(v) == 5
