"""`ilgm baselines`: every learner trained for a tiny budget, the table's columns and values,
the repertoire's measures on known inputs, resuming from the results file."""

from __future__ import annotations

import csv
import json
import math

import pytest

from ilgm.baselines.names import LEARNERS
from ilgm.baselines.repertoire import approach_spread, class_entropy, repertoire
from ilgm.baselines.runner import Task, paper_budget, run_task
from ilgm.baselines.sb3 import ppo_rollout
from ilgm.baselines.table import COLUMNS, curves, summary_rows
from ilgm.cli import main

TINY = dict(trials=24, checkpoints=2, test_trials=6)


@pytest.fixture(scope="module")
def tiny_run(tmp_path_factory):
    """Every learner, two seeds, 24 trials on SE3 (three conditions), through the command."""
    out = tmp_path_factory.mktemp("baselines")
    args = ["baselines", "se3", "--seeds", "2", "--trials", "24", "--checkpoints", "2",
            "--test-trials", "6", "--out", str(out)]  # fmt: skip
    assert main(args) == 0
    return out


def test_every_learner_trains_and_the_table_has_its_columns(tiny_run):
    with (tiny_run / "table.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert tuple(rows[0]) == COLUMNS
    assert [r["learner"] for r in rows] == list(LEARNERS)
    for r in rows:
        assert r["seeds"] == "2" and r["trials"] == "24"
        assert 0.0 <= float(r["final_success"]) <= 1.0
        lo, hi = float(r["ci_low"]), float(r["ci_high"])
        assert 0.0 <= lo <= float(r["final_success"]) <= hi <= 1.0
    tasks = {r["learner"]: r["task_profile"] for r in rows}
    assert tasks["ilgm-original"] == "original" and tasks["ppo"] == "paper"
    records = json.loads((tiny_run / "results.json").read_text())
    assert len(records) == 2 * len(LEARNERS)
    for rec in records:
        # the budget spent exactly: 0, 12, 24 trials at the tests
        assert [c[0] for c in rec["curve"]] == [0, 12, 24], rec["learner"]
        assert all(c[2] == 6 for c in rec["curve"])
    assert (tiny_run / "curves.png").stat().st_size > 1000
    assert "| SE3 | paper | cmaes | 2 x 24 |" in (tiny_run / "table.md").read_text()


def test_the_outputs_name_the_code_that_made_them(tiny_run):
    """Issue 24: results.json, the tables and the figure recorded in provenance.json."""
    from ilgm import provenance

    states = {s.path.name: s.state for s in provenance.check([tiny_run])}
    for name in ("results.json", "table.csv", "table.md", "curves.png"):
        assert states[name] == "current", name


def test_a_results_file_resumes(tiny_run, capsys):
    before = (tiny_run / "results.json").read_text()
    args = ["baselines", "se3", "--seeds", "2", "--trials", "24", "--checkpoints", "2",
            "--test-trials", "6", "--learners", "random,cmaes", "--out", str(tiny_run)]  # fmt: skip
    assert main(args) == 0
    assert "(4 done before)" in capsys.readouterr().out
    assert (tiny_run / "results.json").read_text() == before


def test_same_seed_same_record():
    a = run_task(Task("se2a", "cmaes", 3, **TINY))
    b = run_task(Task("se2a", "cmaes", 3, **TINY))
    a.pop("wall_s"), b.pop("wall_s")
    assert a == b


def test_learner_names_are_checked(capsys):
    with pytest.raises(SystemExit):
        main(["baselines", "se2a", "--learners", "random,dqn"])
    assert "unknown learner 'dqn'" in capsys.readouterr().err
    with pytest.raises(ValueError, match="unknown learner 'dqn'"):
        run_task(Task("se2a", "dqn", 0, **TINY))


def test_paper_budgets_are_maxbabble():
    assert paper_budget("se2a") == 45000 and paper_budget("se3") == 20000
    assert paper_budget("se1b") == paper_budget("se4") == 10000


def test_ppo_rollout_divides_the_chunk():
    assert ppo_rollout(1000) == (250, 50)
    assert ppo_rollout(4500) == (250, 50)
    n, b = ppo_rollout(12)
    assert 12 % n == 0 and n % b == 0


def test_repertoire_measures():
    assert class_entropy(["power"] * 4) == 0.0
    assert class_entropy(["power", "precision"]) == pytest.approx(1.0)
    assert math.isnan(class_entropy([]))
    assert approach_spread([(30.0, 10.0)] * 3) == pytest.approx(0.0, abs=1e-6)
    # two directions 90 degrees apart: each 45 from their mean
    assert approach_spread([(0.0, 0.0), (90.0, 0.0)]) == pytest.approx(45.0)
    r = repertoire(
        ["power", "precision", "precision"],
        [("index", "thumb"), ("index", "thumb"), ("index", "middle", "thumb")],
        [(0.0, 0.0)] * 3,
    )
    assert (r.successes, r.classes, r.digit_sets) == (3, 2, 2)
    with pytest.raises(ValueError, match="one class, digit set and approach per success"):
        repertoire(["power"], [], [])


def test_pooled_success_and_band():
    def rec(seed, k):
        return {"experiment": "se2a", "profile": "paper", "learner": "x", "seed": seed,
                "trials": 10, "curve": [[0, 0, 10], [10, k, 10]],
                "final": {"successes": k, "trials": 10, "classes": ["power"] * k,
                          "digits": [["thumb"]] * k, "approach": [[0.0, 0.0]] * k},
                "wall_s": 1.0}  # fmt: skip

    records = [rec(0, 2), rec(1, 4), rec(2, 6)]
    (row,) = summary_rows(records)
    assert row["final_success"] == pytest.approx(0.4)
    assert row["ci_low"] < 0.4 < row["ci_high"]
    assert row["classes"] == 1.0 and row["class_entropy_bits"] == 0.0
    c = curves(records)[("se2a", "paper", "x")]
    assert list(c["success"]) == [0.0, pytest.approx(0.4)]


def test_the_report_reads_a_copied_output_folder(tiny_run, tmp_path):
    """OUT/baselines/<name>/ (results.json, curves.png): the reproduction report's section."""
    import shutil

    from ilgm.baselines.report import html_table, load_for_report

    shutil.copytree(tiny_run, tmp_path / "baselines" / "se3")
    (tmp_path / "baselines" / "broken").mkdir()
    (tmp_path / "baselines" / "broken" / "results.json").write_text("{not json")
    (found,) = load_for_report(tmp_path)
    assert found["name"] == "se3" and found["figure"] == "baselines/se3/curves.png"
    table = html_table(found["rows"])
    assert table.count("<tr>") == 1 + len(LEARNERS) and "<td>ilgm-original</td>" in table
