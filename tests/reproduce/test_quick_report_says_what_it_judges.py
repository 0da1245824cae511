"""Issue 30, friction 5: the quick report's first screen says what a one-seed, tenth-budget
run can judge and what it cannot."""

from __future__ import annotations

from ilgm.reproduce.report import write_report
from ilgm.reproduce.specs import QUICK


def test_first_screen_says_what_a_quick_run_can_judge(tmp_path):
    report = write_report(
        tmp_path / "report.html", records=[], figures=[], meta={"seeds": [0]},
        experiments=[], budget=QUICK,
    )  # fmt: skip
    text = report.read_text(encoding="utf-8")
    at = text.index("What this run can judge")
    assert at < text.index("id='claims'")  # before the claims' table
    assert "one seed" in text[at:] and "--seeds 10" in text[at:]
