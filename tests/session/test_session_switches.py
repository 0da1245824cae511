"""The session's switches of the original profile (D17): e viaMiss (an attempt whose via point
is not reached is aborted, H alone punished, not counted) and g contactRepeats (a contact
attempt reinforced N times). The trial is a stub here, so the loop alone is tested, whatever
the mechanics; one short real run per profile at the end. Also ``ilgm test --object-at``."""

from __future__ import annotations

import csv
from dataclasses import dataclass, field

import numpy as np
import pytest

from ilgm import session
from ilgm.config import load_config
from ilgm.session import loop as loop_module
from ilgm.session.loop import MAX_VIA_ABORTS, VIA_MISS_FACTOR, TestLoop, TrainingLoop


@dataclass(frozen=True)
class _Trial:
    via_reached: bool
    outcome: str


@dataclass(frozen=True)
class _Evaluation:
    trial: _Trial
    reward: float
    success: bool
    grasp_class: str = "power"
    n_digits: int = 3
    lockman: bool = True
    contacts: tuple = ()


@dataclass
class _Stub:
    """A run_trial that answers from a script of (via_reached, outcome, reward) and records
    the learner's weights and the loop's reach counter before each attempt."""

    loop: TrainingLoop | None = None
    script: list = field(default_factory=list)
    before: list = field(default_factory=list)
    reaches: list = field(default_factory=list)
    codes: list = field(default_factory=list)
    calls: int = 0

    def __call__(self, plan, scene, **kw):
        via, outcome, rs = self.script[min(self.calls, len(self.script) - 1)]
        self.calls += 1
        if self.loop is not None:
            lr = self.loop.learner
            self.before.append(lr.get_state())
            self.reaches.append((self.loop.visit, self.loop.reach))
            self.codes.append((lr._a.copy(), lr._h_code.copy()))
        return _Evaluation(_Trial(via, outcome), rs, rs > 0)


def _loop(monkeypatch, overrides, script):
    cfg = load_config("se1b", {"MAXBABBLE": 200, "MAXROTATE": 3, **overrides})
    loop = TrainingLoop(cfg)
    stub = _Stub(loop, script)
    monkeypatch.setattr(loop_module, "run_trial", stub)
    return loop, stub


MISS = (False, "contact", 0.9)  # a via point missed (the movement went on to a good grasp)
GRASP = (True, "contact", 0.9)
NOTHING = (True, "no contact", -0.1)


def test_via_miss_aborts_punishes_h_alone_and_is_not_counted(monkeypatch):
    loop, stub = _loop(monkeypatch, {"viaMiss": "abort"}, [GRASP, MISS, GRASP, GRASP])
    rs_neg = loop.config.negReinforcement
    loop.step()  # attempt 1 of reach 1: counted
    record = loop.step()  # attempt 2 misses its via point: aborted; then a new reach
    assert loop.trial == 2 and loop.via_aborts == 1 and record.aborted_before == 1
    assert stub.calls == 3
    # The aborted attempt changed W_AH alone, by eta_AH * 10 rs_neg * H A^T.
    w1, w2 = stub.before[1], stub.before[2]
    for name in ("W_AV", "W_VR", "W_HR", "W_AR"):
        np.testing.assert_array_equal(w1[name], w2[name])
    a, h = stub.codes[1]
    expected = loop.learner.eta_AH * VIA_MISS_FACTOR * rs_neg * np.multiply.outer(h, a)
    np.testing.assert_allclose(w2["W_AH"] - w1["W_AH"], expected, rtol=1e-9, atol=1e-15)
    # It ended its reach: the next attempt began a new one.
    assert stub.reaches[2][1] == stub.reaches[1][1] + 1 or stub.reaches[2][0] > stub.reaches[1][0]


def test_via_miss_continue_is_the_paper(monkeypatch):
    loop, stub = _loop(monkeypatch, {}, [MISS])
    assert loop.config.viaMiss == "continue"
    loop.step()
    loop.step()
    assert loop.trial == 2 and loop.via_aborts == 0 and stub.calls == 2
    w1, w2 = stub.before[0], stub.before[1]
    assert not np.array_equal(w1["W_AV"], w2["W_AV"])  # learned from as any attempt


def test_via_miss_loop_always_ends(monkeypatch):
    loop, stub = _loop(monkeypatch, {"viaMiss": "abort"}, [MISS])
    record = loop.step()
    assert loop.via_aborts == MAX_VIA_ABORTS and record.aborted_before == MAX_VIA_ABORTS
    assert loop.trial == 1 and stub.calls == MAX_VIA_ABORTS + 1
    assert not record.evaluation.trial.via_reached  # the capped attempt counts as it is


def test_via_miss_state_round_trip(monkeypatch):
    loop, _ = _loop(monkeypatch, {"viaMiss": "abort"}, [MISS, GRASP, GRASP, MISS, GRASP])
    for _ in range(3):
        loop.step()
    state = loop.state_dict()
    assert state["via_aborts"] == loop.via_aborts == 2
    other, _ = _loop(monkeypatch, {"viaMiss": "abort"}, [GRASP])
    other.load_state_dict(state, loop.learner.get_state())
    assert other.via_aborts == 2 and other.contact_attempts == loop.contact_attempts


def test_test_loop_via_miss_is_a_failure(monkeypatch):
    cfg = load_config("se1b", {"viaMiss": "abort"})
    learner = loop_module.make_learner(cfg)
    conds = list(enumerate(loop_module.training_conditions(cfg)))
    monkeypatch.setattr(loop_module, "run_trial", _Stub(None, [MISS]))
    rec = TestLoop(cfg, learner, conds, 1, 0).step()
    assert not rec.success and rec.evaluation.reward == cfg.negReinforcement
    assert rec.evaluation.grasp_class == "none"
    paper = load_config("se1b")
    rec = TestLoop(paper, learner, conds, 1, 0).step()
    assert rec.success  # the paper profile evaluates what the movement did


def _update(stub, loop, k):
    return {n: stub.before[k + 1][n] - stub.before[k][n] for n in ("W_AV", "W_AH")}


@pytest.mark.parametrize("repeats", [30, 1])
def test_contact_repeats(monkeypatch, repeats):
    loop, stub = _loop(
        monkeypatch, {"contactRepeats": repeats}, [GRASP, GRASP, NOTHING, GRASP, GRASP]
    )
    rs = GRASP[2]
    codes = []
    for _ in range(4):
        loop.step()
        lr = loop.learner
        codes.append((lr._a.copy(), lr._v_code.copy(), lr._h_code.copy()))
    lr = loop.learner
    for k, times in ((0, 1), (1, repeats), (2, 1)):  # first contact once; no contact once
        a, v, h = codes[k]
        r = rs if k != 2 else NOTHING[2]
        d = _update(stub, loop, k)
        np.testing.assert_allclose(
            d["W_AV"], times * lr.eta_AV * r * np.multiply.outer(v, a), rtol=1e-9, atol=1e-15
        )
        np.testing.assert_allclose(
            d["W_AH"], times * lr.eta_AH * r * np.multiply.outer(h, a), rtol=1e-9, atol=1e-15
        )
    assert loop.contact_attempts == 3


# -- real runs --------------------------------------------------------------------------------


def test_original_profile_runs_and_paper_is_the_default(tmp_path):
    kw = dict(trials=12, seed=2, progress=False)
    a = session.train("se2a", tmp_path / "a", **kw)
    b = session.train("se2a", tmp_path / "b", overrides={"profile": "paper"}, **kw)
    o = session.train("se2a", tmp_path / "o", overrides={"profile": "original"}, **kw)
    assert a.complete and b.complete and o.complete
    la = session.load_run(a.run_dir).log.drop(["trial"]).to_pylist()
    lb = session.load_run(b.run_dir).log.drop(["trial"]).to_pylist()
    assert la == lb
    assert session.load_run(o.run_dir).config.profile == "original"


def test_object_at(tmp_path, capsys):
    from ilgm.cli import main
    from ilgm.experiments.conditions import affordance, object_center

    run = tmp_path / "se4"
    session.train("se4", run, trials=6, seed=1, progress=False)
    node = tuple(float(x) for x in object_center(15.0, -25.0, 1100.0))  # a grid node
    off = tuple(float(x) for x in object_center(12.0, -21.0, 1000.0))  # off the grid
    rc = main(
        [
            "test",
            str(run),
            "--quiet",
            "--trials",
            "4",
            "--name",
            "probe",
            # "=": a first value below 0 would read as an option
            "--object-at=" + ",".join(map(str, node)),
            "--object-at=" + " ".join(map(str, off)),
        ]
    )
    assert rc == 0
    out = capsys.readouterr().out
    assert "probe-locations.csv" in out and "PAR" in out
    rows = list(csv.DictReader((run / "tests" / "probe-locations.csv").open()))
    assert len(rows) == 2 and [int(r["trials"]) for r in rows] == [2, 2]
    assert float(rows[0]["par"]) == pytest.approx(15.0) and float(rows[0]["rad"]) == pytest.approx(
        1100.0
    )
    lo, hi = float(rows[0]["ci95_lo"]), float(rows[0]["ci95_hi"])
    assert 0.0 <= lo <= float(rows[0]["success_rate"]) <= hi <= 1.0
    log = session.load_run(run).test_log("probe")
    assert log.column("condition_index").to_pylist() == [-1] * 4
    # The affordance is the experiment's: at a node, the node's training code.
    cfg = session.load_run(run).config
    from ilgm.experiments.conditions import conditions_at

    (c_node,) = conditions_at(cfg, [node])
    np.testing.assert_allclose(
        c_node.affordance, affordance(cfg, location=(15.0, -25.0)), atol=1e-12
    )
    near = cfg.with_overrides({"se4Coding": "nearest"})
    (c_off,) = conditions_at(near, [off])
    np.testing.assert_array_equal(c_off.affordance, affordance(near, location=(15.0, -25.0)))
    with pytest.raises(SystemExit):
        main(["test", str(run), "--object-at", "1,2"])
