"""Sessions under the mujoco profile (successModel physics) and the hpUpdate switch (issue 23):
the same seed gives the same log, a stop and resume mid-reach equals straight through, and
hpUpdate = reach teaches H once per reach with the reach's largest reward."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.compute as pc
import pytest
from session_helpers import assert_same_weights, weights_of

pytest.importorskip("mujoco")

from ilgm import session  # noqa: E402
from ilgm.config import load_config  # noqa: E402
from ilgm.session.loop import TrainingLoop  # noqa: E402

SMALL = {"MAXREACH": 2, "MAXROTATE": 5, "MAXBABBLE": 60, "weightSave": 30}
# Appendix 3's learner (eq. 16's sum, eq. 7, sampled): the hpUpdate tests check eq. 16 itself,
# which the mujoco profile's own learner (issue 31) replaces by the mean of the rewards
APPENDIX_3 = {
    "layerActivation": "eq7",
    "rewardAggregate": "sum",
    "testChoice": "sample",
    "exploration": "table",
}


def _config(**extra):
    return load_config("se4", {"profile": "mujoco", **SMALL, "seed": 3, **extra})


def test_same_seed_same_log_under_physics(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    session.train(_config(), a, progress=False)
    session.train(_config(), b, progress=False)
    la, lb = session.read_trial_log(a), session.read_trial_log(b)
    assert la.equals(lb)
    assert_same_weights(weights_of(a), weights_of(b))
    # physics judged every trial: the columns are filled (held false when not simulated)
    assert la.column("held").null_count == 0
    # a success is a grip that is also lifted (physicsTest both)
    success, lifted = la.column("success"), la.column("lifted")
    assert pc.all(pc.or_(pc.invert(success), pc.and_(lifted, la.column("grip")))).as_py()


def _rows(loop, n):
    return [loop.step().row() for _ in range(n)]


@pytest.mark.parametrize("hp_update", ["attempt", "reach"])
def test_resumed_mid_reach_equals_straight(hp_update):
    cfg = _config(hpUpdate=hp_update)
    straight = TrainingLoop(cfg)
    rows = _rows(straight, 40)
    first = TrainingLoop(cfg)
    head = _rows(first, 17)  # 17 = 3 reaches of 5 and 2 attempts: mid-reach
    state = json.loads(json.dumps(first.state_dict()))
    weights = {k: v.copy() for k, v in first.learner.get_state().items()}
    resumed = TrainingLoop(cfg)
    resumed.load_state_dict(state, weights)
    tail = _rows(resumed, 23)
    assert head + tail == rows
    for k, v in straight.learner.get_state().items():
        assert np.array_equal(v, resumed.learner.get_state()[k]), k


def test_hp_update_reach_teaches_h_once_per_reach_with_the_largest_reward():
    cfg = _config(hpUpdate="reach", **APPENDIX_3)
    loop = TrainingLoop(cfg)
    learner = loop.learner
    assert learner.hand_position_update == "reach"
    for _reach in range(4):
        before = learner.W_AH.copy()
        rewards = []
        for k in range(cfg.MAXROTATE):
            rewards.append(loop.step().reward)
            if k < cfg.MAXROTATE - 1:  # within the reach H waits
                assert np.array_equal(learner.W_AH, before)
        change = np.multiply.outer(learner.eta_AH * max(rewards) * learner._h_code, learner._a)
        np.testing.assert_allclose(learner.W_AH - before, change, rtol=0, atol=1e-15)


def test_hp_update_attempt_is_eq16_per_attempt():
    """The default, per attempt, leaves runs as they were: every attempt changes W_AH."""
    loop = TrainingLoop(_config(**APPENDIX_3))
    assert loop.learner.hand_position_update == "attempt"
    before = loop.learner.W_AH.copy()
    rs = loop.step().reward
    change = np.multiply.outer(loop.learner.eta_AH * rs * loop.learner._h_code, loop.learner._a)
    np.testing.assert_allclose(loop.learner.W_AH - before, change, rtol=0, atol=1e-15)
