"""`ilgm reproduce --physics`: per experiment the share of criterion successes held in MuJoCo
and the 2x2 agreement over random contact trials, in physics.json and in the report."""

from __future__ import annotations

import json
import shutil

import pytest

from ilgm.reproduce.pipeline import rebuild


@pytest.mark.slow
def test_report_only_with_physics_adds_the_check(tiny_reproduction, tmp_path):
    out = tmp_path / "copy"
    shutil.copytree(tiny_reproduction, out)  # the shared fixture stays as it was
    said: list[str] = []
    rebuild(out, log=said.append, physics=3)
    assert not [s for s in said if "physics check failed" in s], said
    records = json.loads((out / "physics.json").read_text(encoding="utf-8"))
    meta = json.loads((out / "run.json").read_text(encoding="utf-8"))
    assert sorted(r["experiment"] for r in records) == sorted(meta["experiments"])
    for r in records:
        a = r["agreement"]
        assert r["random_contact_trials"] == sum(a.values()) == 3
        assert r["agree"]["k"] == a["success_held"] + a["failure_dropped"]
        h = r["held_of_successes"]
        assert 0 <= h["k"] <= h["n"]
    html = (out / "report.html").read_text(encoding="utf-8")
    assert "id='physics'" in html and "criterion successes held in physics" in html
    # a later rebuild without --physics keeps showing the check it finds
    rebuild(out, log=lambda s: None)
    assert "id='physics'" in (out / "report.html").read_text(encoding="utf-8")
