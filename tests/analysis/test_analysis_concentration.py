"""`ilgm diagnose` (issue 31, item 1) on a small trained SE4 run: its numbers are the learner's
own distributions and the log's own counts, recomputed here; the measures by hand; a run with
the levers on trains the same from the same seed and is compared with eq. 7."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from ilgm.analysis.concentration import diagnose, layer_measures
from ilgm.cli import main
from ilgm.session import load_run, train
from ilgm.session.run_folder import read_trial_log

SMALL = {"weightSave": 100, "MAXREACH": 2, "MAXROTATE": 5}


@pytest.fixture(scope="module")
def se4_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("diag") / "se4"
    train("se4", out, trials=300, seed=3, overrides=SMALL, progress=False)
    return out


def test_layer_measures_by_hand():
    m = layer_measures(np.array([0.5, 0.25, 0.25]), held=np.array([0]))
    assert m["peak_x_n"] == pytest.approx(1.5)
    assert m["entropy_bits"] == pytest.approx(1.5)  # 0.5 x 1 + 2 x 0.25 x 2
    assert m["entropy_ratio"] == pytest.approx(1.5 / math.log2(3))
    assert m["held_mass"] == pytest.approx(0.5) and m["held_chance"] == pytest.approx(1 / 3)
    u = layer_measures(np.full(8, 1 / 8))
    assert (u["peak_x_n"], u["entropy_bits"], u["entropy_ratio"]) == pytest.approx((1, 3, 1))
    assert "held_mass" not in u


def test_diagnose_is_the_runs_own_distributions_and_log(se4_run):
    report = diagnose(se4_run)
    assert [s["trial"] for s in report["snapshots"]] == [0, 100, 200, 300]
    assert report["layers"] == ["V", "H", "R"] and report["sizes"]["H"] == 100
    log = read_trial_log(se4_run)
    cond = np.asarray(log.column("condition_index").to_numpy())
    ok = np.asarray(log.column("success").to_numpy(zero_copy_only=False), dtype=bool)
    h = np.asarray(log.column("h_index").to_numpy())
    run = load_run(se4_run)
    visited = [c for c in report["conditions"] if c["trials"]]
    assert len(visited) == len(set(cond.tolist())) >= 20  # 10 trials a location block
    for c in report["conditions"]:
        at = cond == c["index"]
        assert c["trials"] == int(at.sum()) and c["successes"] == int((at & ok).sum())
        assert c["distinct_tried"].get("H", 0) == len(set(h[at].tolist()))
        # The initial weights: every layer uniform.
        first = c["snapshots"][0]
        for layer in ("V", "H", "R"):
            assert first[layer]["peak_x_n"] == pytest.approx(1.0, abs=1e-9)
            assert first[layer]["entropy_ratio"] == pytest.approx(1.0, abs=1e-9)
    # The final snapshot is the learner's own distribution at the condition.
    held_somewhere = [c for c in visited if c["successes"]]
    assert held_somewhere, "a 300-trial SE4 run with no success: the check below needs one"
    c = held_somewhere[0]
    a = run.conditions[c["index"]].affordance
    p_h = run.learner.hand_position_distribution(a).flat
    final = c["snapshots"][-1]["H"]
    assert final["peak_x_n"] == pytest.approx(p_h.max() * 100, rel=1e-12)
    held = sorted(set(h[(cond == c["index"]) & ok].tolist()))
    assert final["held_mass"] == pytest.approx(p_h[held].sum(), rel=1e-12)
    assert final["held_chance"] == pytest.approx(len(held) / 100)
    p_r = run.learner.wrist_rotation_marginal(a).flat
    assert c["snapshots"][-1]["R"]["peak_x_n"] == pytest.approx(p_r.max() * p_r.size, rel=1e-12)
    # The weights against one trial's step: W_AH starts at 1 / sqrt(100), its rate eta / 5.
    cfg = run.config
    w = {x["matrix"]: x for x in report["snapshots"][-1]["weights"]}["W_AH"]
    assert w["start"] == pytest.approx(0.1) and w["rate"] == pytest.approx(cfg.eta / 5)
    assert w["failures_to_zero"] == pytest.approx(0.1 / (cfg.eta / 5 * -cfg.negReinforcement))
    assert w["max"] == pytest.approx(run.learner.W_AH.max())
    # Learning moved R off uniform at the conditions it trained on.
    assert max(c["snapshots"][-1]["R"]["peak_x_n"] for c in visited) > 1.5


def test_the_marginal_is_the_sum_over_pairs(se4_run):
    learner = load_run(se4_run).learner
    a = load_run(se4_run).conditions[55].affordance
    p_v = learner.virtual_finger_distribution(a).flat
    p_h = learner.hand_position_distribution(a).flat
    want = sum(
        p_v[v] * p_h[h] * learner.wrist_rotation_distribution(a, v, h).flat
        for v in range(p_v.size)
        for h in range(p_h.size)
    )
    np.testing.assert_allclose(learner.wrist_rotation_marginal(a).flat, want, rtol=1e-9)


def test_the_command_writes_its_table_json_and_figure(se4_run, tmp_path, capsys):
    assert main(["diagnose", str(se4_run), "--out", str(tmp_path / "d")]) == 0
    text = capsys.readouterr().out
    assert "compared with softmax at T = 1 x the layer's rate" in text
    assert "Final H peak x n per grid node" in text and "Budget: 100 conditions" in text
    assert "W_AH" in text and text.count("\n    300 ") == 3  # V, H, R at the last snapshot
    report = json.loads((tmp_path / "d" / "diagnose.json").read_text())
    assert report["learner"]["compared_with"] == "softmax"
    png = (tmp_path / "d" / "diagnose.png").read_bytes()
    assert png[:8] == b"\x89PNG\r\n\x1a\n" and len(png) > 20_000


def test_a_run_with_the_levers_same_seed_same_log_and_diagnosed(tmp_path):
    levers = {
        **SMALL,
        "layerActivation": "softmax",
        "softmaxTemperature": 0.5,
        "rewardAggregate": "mean",
        "Randomness": 0.5,
        "testChoice": "argmax",
    }
    a, b = tmp_path / "a", tmp_path / "b"
    for out in (a, b):
        train("se4", out, trials=200, seed=5, overrides=levers, progress=False)
    cols = ["h_index", "r_index", "v_index", "rs", "h_probability", "r_probability"]
    assert read_trial_log(a).select(cols).equals(read_trial_log(b).select(cols))
    assert "N_AH" in load_run(a).learner.get_state()
    report = diagnose(a)
    assert report["learner"]["layerActivation"] == "softmax"
    assert report["learner"]["compared_with"] == "eq7"
    assert [s["trial"] for s in report["snapshots"]] == [0, 100, 200]


def test_a_run_from_before_the_levers_reads_unchanged(se4_run):
    # run.json of a run that began before issue 31 lacks the new tags; at their defaults they
    # are what it did, so the folder still reads (and a changed value is still a change).
    from ilgm.session.run_setup import config_changes

    run = load_run(se4_run)
    began = {k: v for k, v in run.meta["config"].items() if k not in NEW_TAGS}
    assert config_changes({"config": began}, run.config) == []
    soft = run.config.with_overrides({"layerActivation": "softmax"})
    assert config_changes({"config": began}, soft) == ["layerActivation N/A -> softmax"]


NEW_TAGS = ("softmaxTemperature", "layerActivation", "rewardAggregate")
