"""Golden trials: 290 plans over every scene, recorded from main before the mechanics were
written once (tests/golden/record.py, cases.py), that the one compiled implementation must
match: the contact sets, successes and grasp classes exactly, E_min and rewards to 1e-6, the
final posture to 1e-6 rad.

Known differences, each explained in docs/decisions.md ("One trial, written once"): SE1a's
automatic palm orientation (eq. 23) was computed as acos of a cosine near 1, which turns the
last bit of rounding into 1e-8 rad; the old code matched its numpy twin only by emulating
BLAS's rounding. Now the angle comes from atan2, well-conditioned, and 11 of the 26 auto-palm
trials take a slightly different path (their contacts, successes and classes still match).
One cube trial ends 1.8e-6 rad away: a bisection midpoint within rounding of the touch band.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
from cases import PARAMS, cases, plan_from_record, summary  # noqa: E402

from ilgm.trial import run_trial  # noqa: E402

RECORDS = json.loads((HERE / "golden_trials.json").read_text())["records"]
# Continuous values may differ here (see the module docstring); discrete ones may not.
AUTO_PALM_PATH = {27, 30, 35, 36, 38, 41, 42, 44, 45, 48, 49}
BISECTION_EDGE = {73: 1e-5}


def _run(rec):
    scene, start, target, auto = CASES[rec["case"]]
    ev = run_trial(
        plan_from_record(rec),
        scene,
        reach_target=target,
        auto_palm=auto,
        params=PARAMS,
        start_arm_deg=start,
    )
    return summary(ev)


CASES = cases()


def test_golden_file_covers_every_scene():
    assert len(RECORDS) >= 280
    assert {r["case"] for r in RECORDS} == set(CASES)
    assert sum(r["success"] for r in RECORDS) >= 90
    assert all(RECORDS[i]["case"] == "sphere_front_auto_palm" for i in AUTO_PALM_PATH)


def test_golden_trials():
    wrong = []
    for i, rec in enumerate(RECORDS):
        got = _run(rec)
        for key in ("outcome", "contacts", "touching", "success", "grasp_class"):
            if got[key] != rec[key]:
                wrong.append((i, rec["case"], key, got[key], rec[key]))
        if i in AUTO_PALM_PATH:
            continue
        a, b = got["E_min"], rec["E_min"]
        if (a is None) != (b is None) or (a is not None and abs(a - b) > 1e-6):
            wrong.append((i, rec["case"], "E_min", a, b))
        if abs(got["reward"] - rec["reward"]) > 1e-6:
            wrong.append((i, rec["case"], "reward", got["reward"], rec["reward"]))
        dq = float(np.max(np.abs(np.array(got["q_final"]) - rec["q_final"])))
        if dq > BISECTION_EDGE.get(i, 1e-6):
            wrong.append((i, rec["case"], "q_final", dq))
    assert not wrong, wrong[:10]


_PLAIN_PYTHON = """
import json, sys
sys.path.insert(0, sys.argv[1])
from cases import PARAMS, cases, plan_from_record, summary
from ilgm.trial import run_trial
C = cases()
out = []
for rec in json.loads(sys.argv[2]):
    scene, start, target, auto = C[rec["case"]]
    ev = run_trial(plan_from_record(rec), scene, reach_target=target, auto_palm=auto,
                   params=PARAMS, start_arm_deg=start)
    out.append(summary(ev))
print(json.dumps(out))
"""


@pytest.mark.slow
def test_the_same_code_runs_as_plain_python():
    """NUMBA_DISABLE_JIT=1 runs the mechanics as plain Python (for debugging): the same
    trials to 1e-9."""
    picks = []
    for case in ("sphere", "cube_table_below_rest", "dowel45"):
        picks.append(next(r for r in RECORDS if r["case"] == case and r["success"]))
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    res = subprocess.run(
        [sys.executable, "-c", _PLAIN_PYTHON, str(HERE), json.dumps(picks)],
        env=env,
        capture_output=True,
        text=True,
        timeout=900,
        check=False,
    )
    assert res.returncode == 0, res.stderr[-2000:]
    plain = json.loads(res.stdout.strip().splitlines()[-1])
    for rec, p in zip(picks, plain, strict=True):
        jit = _run(rec)
        for key in ("outcome", "contacts", "touching", "success", "grasp_class"):
            assert p[key] == jit[key], key
        assert abs(p["E_min"] - jit["E_min"]) <= 1e-9
        assert abs(p["reward"] - jit["reward"]) <= 1e-9
        assert np.max(np.abs(np.array(p["q_final"]) - jit["q_final"])) <= 1e-9
