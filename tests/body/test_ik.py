import numpy as np
import pytest

from ilgm.body import effector_position, solve_ik, zero_posture
from ilgm.body.arm_hand import LOWER, UPPER


def test_ik_reaches_targets_spread_over_the_workspace():
    rng = np.random.default_rng(1)
    reached = 0
    for _ in range(25):
        # Targets made by forward kinematics of random arm postures are reachable by design.
        q = zero_posture()
        q[:4] = rng.uniform(LOWER[:4] * 0.6, UPPER[:4] * 0.6)
        target = effector_position(q, "INDEX1")
        res = solve_ik(zero_posture(), target, "INDEX1", max_steps=2000)
        assert np.all(res.q >= LOWER - 1e-12) and np.all(res.q <= UPPER + 1e-12)
        if res.reached:
            reached += 1
            assert res.residual < 3.0
            assert np.linalg.norm(effector_position(res.q, "INDEX1") - target) < 3.0
    assert reached >= 22  # JT can stall in a few far corners; nearly all must be reached


@pytest.mark.parametrize("code", ["INDEX0", "MIDDLE0", "INDEX2"])
def test_ik_reaches_points_in_front(code):
    for target in ([0, -400, 500], [200, -300, 400], [-200, -500, 300], [100, -100, 600]):
        res = solve_ik(zero_posture(), np.array(target, float), code)
        assert res.reached, (target, res)
        assert res.reason == "reached"


def test_ik_reports_a_target_beyond_the_arm():
    res = solve_ik(zero_posture(), np.array([0.0, -400.0, 3000.0]), "INDEX1")
    assert not res.reached
    assert res.reason.startswith("beyond reach")
    assert res.residual > 1000


def test_ik_rejects_bad_targets():
    with pytest.raises(ValueError, match="target"):
        solve_ik(zero_posture(), np.array([np.nan, 0, 0]))
    with pytest.raises(ValueError, match="Reach2Target"):
        solve_ik(zero_posture(), np.zeros(3), "PINKY1")
